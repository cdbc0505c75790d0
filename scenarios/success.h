#pragma once
/// @file
/// Ground truth of the three tasks: whether a rollout record is a success, why not, and what
/// was measured. The thresholds come from the task (TaskSpec::pour, ::shake, ::handover, read
/// from the `success:` block of the task file); README "Tasks" lists them.
///
/// - **Pour**, judged when the pour is over (FindPourJudgement): the first frame, while the
///   object is held, after the source's last change with no liquid in flight; status ok, or
///   a drop after that frame; in target ≥ min_in_target; on table + floor ≤ max_spilled
///   (fractions of the particles). Without such a frame, the final frame.
/// - **Shake**: status ok; not in the source at the end ≤ max_left_source; the largest in-hand
///   offset and rotation after the grasp closed ≤ max_in_hand_offset / max_in_hand_angle; the
///   object's oscillation amplitude along the axis (half its peak-to-peak range over the window)
///   ≥ min_amplitude_ratio · demo_amplitude.
/// - **Handover**: status ok; the final object origin within max_position_error of the
///   handover position; its z axis within max_tilt of vertical; over the last stable_window
///   seconds the object moves in the hand by at most max_window_offset / max_window_angle; the
///   receiver's part is at least min_clearance from the gripper's pads and palm at the end; not
///   in the source at the end ≤ max_left_source.
///
/// The receiver's part is the object's handover action region (ObjectSpec::action_region,
/// "handle" when there is one). When that is the whole body or bowl (no handle), the receiver
/// takes it from its base up to kReceiverGap below the handover G* (object.h), the band the
/// robot holds (the lower 60 % if the object has no handover G*). The gripper's boxes are rebuilt
/// from the gripper parameters and the final in-hand pose: the pads closed onto the object's
/// collision boxes (sampled at 1 mm), the palm behind them as physics::World builds it.
/// Distances are measured between 1 mm surface samples of the gripper's boxes and the part
/// (error below 1 mm).
///
/// Thread-safe: pure functions of their arguments.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"
#include "sagat/physics/world.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/rollout.h"
#include "sagat/scenarios/task.h"

namespace sagat::scenarios {

/// One checked criterion. Value type.
struct CriterionResult {
  std::string name;      ///< machine name, e.g. "spilled", "in_target", "status"
  double value = 0;      ///< what was measured (SI units or a fraction)
  double threshold = 0;  ///< the task's threshold (same units)
  bool at_most = true;   ///< passes when value ≤ threshold (else value ≥ threshold)
  bool passed = false;
  std::string unit;  ///< of value and threshold: "fraction", "m", "rad" or "" (status)
  std::string text;  ///< human-readable, e.g. "spilled 23 % > 10 %"
};

/// The ground-truth verdict on one rollout. Value type.
struct SuccessReport {
  TaskKind kind = TaskKind::kPour;
  bool success = false;
  std::vector<CriterionResult> criteria;  ///< every criterion checked, in a fixed order
  std::vector<std::string> reasons;       ///< the text of each failed criterion
  double judged_at = -1;                  ///< s: the frame a pour was judged on (−1: the end)

  /// The criterion called `name`, or nullptr. Nullable result.
  const CriterionResult* Find(const std::string& name) const;
};

/// When a pour is over: the frame it is judged on (see the file comment).
struct PourJudgement {
  size_t frame = 0;                 ///< index into RolloutRecord::frames
  double t = 0;                     ///< s
  bool dropped_after_pour = false;  ///< the object left the hand after that frame
};
/// @pre record.frames is not empty.
PourJudgement FindPourJudgement(const RolloutRecord& record);

/// Evaluates `record` against the thresholds of `task` (usually record.task).
/// A record without frames (nothing ran) fails: by its status when that is not kOk
/// ("status integrator_failed (why)"), else with the reason "no frames".
/// @param[in] object the object of the rollout (its parts give the handover receiver's part;
///   its collision boxes close the pads).
SuccessReport EvaluateSuccess(const RolloutRecord& record, const TaskSpec& task,
                              const ObjectModel& object);

/// The report as JSON: {"task", "success", "reasons": [...], "criteria": [{"name", "value",
/// "threshold", "at_most", "passed", "unit", "text"}]}.
std::string SuccessToJson(const SuccessReport& report);

/// Half the peak-to-peak range of the positions' projection on `axis` (unit) over the samples
/// with t in [t0, t1] (s); 0 if there are fewer than two.
double CalcOscillationAmplitude(const std::vector<double>& t,
                                const std::vector<Eigen::Vector3d>& p_W,
                                const Eigen::Vector3d& axis, double t0, double t1);

/// The same for a hand trajectory, with t0 and t1 relative to its start time (the
/// demonstration's amplitude).
double CalcOscillationAmplitude(const PoseTrajectory& trajectory, const Eigen::Vector3d& axis,
                                double t0, double t1);

/// The part a receiver takes in a handover, in the object frame (see the file comment).
/// Objects without a handover action region fall back to the lower 60 % of the bounding box
/// of their collision boxes.
ObjectPart CalcReceiverPart(const ObjectModel& object);

/// The gripper's palm and pads, in the world, for the hand at X_WE holding the object at X_WO:
/// the pads closed onto the object's collision boxes from `opening` (m; the grasp's width, or
/// the gripper's largest), the palm placed as physics::World places it.
physics::GripperGeometry CalcClosedGripper(const ObjectModel& object, const Pose& X_WE,
                                           const Pose& X_WO, const physics::GripperParams& gripper,
                                           double opening);

/// Smallest distance (m) between the surfaces of the gripper's three boxes and `part` (object
/// at X_WO); 0 if they touch or overlap.
double CalcClearance(const physics::GripperGeometry& gripper, const ObjectPart& part,
                     const Pose& X_WO);

}  // namespace sagat::scenarios
