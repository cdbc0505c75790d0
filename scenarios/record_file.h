#pragma once
/// @file
/// The rollout record's file: the writer (RecordToJson, WriteRecord) and the reader of one
/// frame (ReadRecordFrame, to draw it again with DrawRecordedFrame), with the format name they
/// share.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/rendering/camera.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/scenarios/rollout.h"

namespace sagat::scenarios {

/// The format name a record file carries in its "format" field.
inline constexpr const char* kRolloutFormat = "sagat.rollout/1";

/// The record as JSON text (format kRolloutFormat). With `include_timing` false the text is
/// reproducible bit for bit.
std::string RecordToJson(const RolloutRecord& record, bool include_timing = true);

/// Writes RecordToJson atomically. @throws InputError if the file cannot be written.
void WriteRecord(const std::string& path, const RolloutRecord& record);

/// One recorded frame and what is needed to rebuild its scene. Value type.
struct RecordedFrame {
  std::string object_file;  ///< the object the rollout ran (as recorded)
  std::string task_file;    ///< "" for the built-in pour
  double t = 0;             ///< s, the frame's time (the nearest to the one asked for)
  int index = 0;            ///< of the frame
  Pose X_WO = Pose::Identity();
  bool has_gripper = false;
  Pose X_WE = Pose::Identity();
  double opening = 0;  ///< m between the pads
  /// World positions of the particles at that frame; empty if the record has none
  /// (`sagat rollout --record-particles` stores them).
  std::vector<Eigen::Vector3d> particles;
  std::optional<rendering::Camera> camera;  ///< the rollout's camera, if it had one
  /// What that camera segmented as the action region (a record without the field: the opening).
  CameraRegion camera_region = CameraRegion::kOpening;
};

/// Reads the frame of a record nearest to time `t` (s since the world was built).
/// @throws InputError naming the file and the field for a file that is not a rollout record.
RecordedFrame ReadRecordFrame(const std::string& path, double t);

/// Draws a recorded frame as the rollout's camera saw it: the object and the task the record
/// names (LoadObject, LoadTaskSpec; the built-in pour for ""), the gripper at its recorded
/// opening and the recorded particles, seen by `camera` when given, else by the record's
/// camera, else by the task's, segmenting the record's region. Colour, labels and depth are in
/// view->frame() afterwards.
/// @param[in] view the calling thread's camera view. Not null.
/// @return the camera drawn with.
/// @throws InputError as LoadObject, LoadTaskSpec and the renderer.
rendering::Camera DrawRecordedFrame(const RecordedFrame& frame,
                                    const std::optional<rendering::Camera>& camera,
                                    rendering::CameraView* view);

}  // namespace sagat::scenarios
