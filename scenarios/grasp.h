#pragma once
/// @file
/// Grasp candidates: a gripper pose X_OG in the object frame (see physics::GripperParams for
/// the gripper frame: z approach, y closing axis), an opening width and a detector score.

#include <string>

#include "common/pose.h"

namespace sagat::scenarios {

/// One grasp candidate. Value type.
struct GraspCandidate {
  std::string id = "grasp";
  Pose X_OG = Pose::Identity();
  double width = 0;  ///< pad opening before closing (m); 0 means the gripper's largest
  double score = 0;  ///< the detector's quality score, if any
};

/// Reads one grasp from a YAML or JSON file with `position`, `orientation` (ROS order) and
/// optionally `id`, `width` and `score`.
/// @throws InputError naming the file, the field and the value.
GraspCandidate LoadGraspFile(const std::string& path);

}  // namespace sagat::scenarios
