#pragma once
/// @file
/// Grasp candidates: a gripper pose X_OG in the object frame (see physics::GripperParams for
/// the gripper frame: z approach, y closing axis), an opening width and a detector score.

#include <string>

#include "sagat/common/pose.h"
#include "sagat/physics/world.h"

namespace sagat::scenarios {

/// One grasp candidate. Value type.
struct GraspCandidate {
  std::string id = "grasp";
  Pose X_OG = Pose::Identity();
  double width = 0;  ///< pad opening before closing (m); 0 means the gripper's largest
  double score = 0;  ///< the detector's quality score, if any
};

/// The pads' opening before closing for a candidate's `width` (m): the width, or the gripper's
/// largest opening when it is 0.
double CalcOpening(double width, const physics::GripperParams& gripper);

/// Whether the gripper opens as wide as CalcOpening(width) (to 1e-9 m). A candidate that does
/// not fit is refused by the sampler (CandidateCheck::kTooWide) and is a kInvalidCandidate
/// record in the rollout.
bool FitsGripper(double width, const physics::GripperParams& gripper);

/// Reads one grasp from a YAML or JSON file with `position`, `orientation` (ROS order) and
/// optionally `id`, `width` and `score`.
/// @throws InputError naming the file, the field and the value.
GraspCandidate LoadGraspFile(const std::string& path);

}  // namespace sagat::scenarios
