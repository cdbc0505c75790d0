#pragma once
/// @file
/// Running a task from a grasp candidate with the task's DMP policy, and judging it: the
/// forward simulation of the method (the policy π_τ executed from g_p, with its ground truth).
///
///     X_WE(t)    = the task's motion from the candidate (PlanTaskMotion, task_motion.h): by
///                  default the demonstrated motion of the object's action region, executed
///                  through the grasp, X_WE(t) = X_WA(t) · X_AE; or (policy.frame: hand) the
///                  taught hand path from X_WO · X_OG to the hand goal
///     reach      = the task's arm (TaskSpec::arm_file) follows X_WE(t) within its joint
///                  limits (kinematics/reach.h), or the record is kUnreachable, unsimulated
///     record     = RunRollout(scene, object, task, grasp, X_WE(t), world frame)
///     success    = EvaluateSuccess(record, task, object)
///
/// Thread-safe: every call owns its integrator and its physics world; the object, the task and
/// the policy are only read.

#include <cstdint>
#include <string>

#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"
#include "sagat/dmp/dmp_policy.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/rollout.h"
#include "sagat/scenarios/success.h"
#include "sagat/scenarios/task.h"

namespace sagat::scenarios {

/// The task's policy: its demonstration (TaskPolicySpec::demo) fitted as a DMP of the task's
/// kind with its number of basis functions; in the object frame (FitObjectCentricPolicy) or
/// the hand's, as the task says.
/// @throws InputError naming the task file if it names no demonstration, or as
///   dmp::FitDmpFromCsv for a bad demonstration.
dmp::DmpPolicy FitTaskPolicy(const TaskSpec& task);

/// The candidate's hand pose at rest, X_WO · X_OG.
Pose CalcTaskStart(const TaskSpec& task, const GraspCandidate& grasp);

/// The hand goal of a hand-frame policy (TaskPolicySpec::goal in its goal frame) for a start
/// pose; also where the demonstrations' waypoints end (sagat demo).
Pose CalcTaskGoal(const TaskSpec& task, const Pose& X_WE_start);

/// Everything one task run produced. Value type. Its status is the record's: kIntegratorFailed
/// (the policy's integration failed, the message says why, nothing was simulated), kUnreachable,
/// kInvalidCandidate (RunRollout) or what the physics did.
struct TaskRun {
  Pose X_WE_start = Pose::Identity();
  Pose X_WE_goal = Pose::Identity();  ///< the hand at the policy's goal
  Pose X_OA = Pose::Identity();       ///< the action-region frame (object-frame policies)
  double hold_extension = 0;          ///< s added to a pour's full tilt
  /// The task's arm can follow the hand path (always true without an arm). When false the
  /// record's status is kUnreachable, its message names the time and the joint, and nothing
  /// was simulated.
  bool reachable = true;
  double duration = 0;        ///< s of the trajectory
  PoseTrajectory trajectory;  ///< X_WE(t) from the policy (empty if it failed)
  RolloutRecord record;
  SuccessReport success;
};

/// Runs the policy from the candidate and judges the rollout (see the file comment), from a
/// scene settled with `seed` here (only if the motion can run at all).
/// Deterministic: the same inputs and seed give a bit-identical record (timing aside).
/// @throws InputError, std::runtime_error and std::logic_error as RunRollout.
TaskRun RunTask(const ObjectModel& object, const TaskSpec& task, const dmp::DmpPolicy& policy,
                const GraspCandidate& grasp, uint64_t seed, const RolloutOptions& options = {});

/// As above from a shared settled scene, with its seed; the same record as settling afresh.
TaskRun RunTask(const SettledScene& scene, const ObjectModel& object, const TaskSpec& task,
                const dmp::DmpPolicy& policy, const GraspCandidate& grasp,
                const RolloutOptions& options = {});

}  // namespace sagat::scenarios
