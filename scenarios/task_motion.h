#pragma once
/// @file
/// Object-centric task motion: the demonstrated motion of the object's action region,
/// retargeted to another object and executed through any grasp of it.
///
/// A demonstration is a hand path X_WE_d(t) taught with a grasp X_OG_d of a training object.
/// Through that grasp it is the path of the training object, X_WO_d(t) = X_WE_d(t) · X_OG_d⁻¹,
/// and of its action-region frame A, X_WA_d(t) = X_WO_d(t) · X_OA_d. The task's DMP is fitted
/// to X_FA_d(t) = X_WF⁻¹ · X_WA_d(t), in the policy frame F of the task's goal (the target's
/// frame T for a pour, the world otherwise). On a candidate object with grasp X_OG:
///
///     X_OA        the object's action-region frame (CalcActionFrame)
///     X_AE        = X_OA⁻¹ · X_OG                     (the grasp in the action-region frame)
///     start       X_FA(0) = X_WF⁻¹ · X_WO · X_OA       (the action region at rest)
///     goal        per task (CalcActionGoal)
///     X_FA(t)     the DMP from start to goal
///     X_WE(t)     = X_WF · X_FA(t) · X_AE              (the hand follows through the grasp)
///
/// The action-region frame has the object's axes, so the object turns exactly as the training
/// object turned in the demonstration whatever the grasp; only its origin depends on the task:
/// - pour: the lip, the point of the opening's rim that is lowest at the demonstrated full tilt;
///   the goal puts the new object's lip where the demonstration put the training object's,
///   relative to the target, which corrects for the opening's size and height;
/// - shake: the centre of the task's action-region part (the body); the goal is the start moved
///   by the demonstrated displacement, so the body oscillates about its own start along the
///   demonstrated axis;
/// - handover: the object frame's origin (its base centre); the goal is the object at the
///   handover position (the task's HandoverCriteria::p_WO_goal) in the demonstrated final
///   orientation (upright).
///
/// A pour is also held at its demonstrated full tilt for longer when the object's opening
/// passes its fill more slowly than the training object's (CalcPourHoldExtension).
///
/// Thread-safe: every function is pure; inputs are only read.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"
#include "sagat/dmp/dmp_policy.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/task.h"

namespace sagat::scenarios {

/// The policy frame F of a task's DMP in the world: X_WT · X_TF (TaskPolicySpec) for goals
/// relative to the target, the identity otherwise.
Pose CalcPolicyFrame(const TaskSpec& task);

/// The direction of the pouring lip in the object frame: at the sample of largest tilt of the
/// object's z axis from the world's, the downward vertical projected onto the object's xy plane
/// and normalised. Falls back to the object's −y axis if the path never tilts (then no lip is
/// lowest).
/// @param[in] R_WO the object's orientations along a path.
Eigen::Vector3d CalcLipDirection(const std::vector<Eigen::Matrix3d>& R_WO);

/// The lip direction of an object-frame pour policy: CalcLipDirection over the policy's own
/// motion from its demonstrated start to its goal (the policy frame F given by X_WF).
Eigen::Vector3d CalcPolicyLipDirection(const dmp::DmpPolicy& policy, const Pose& X_WF);

/// The action-region frame X_OA of an object for a task (see the file comment); `u_O` is the
/// lip direction (pour only).
/// @throws InputError naming the object file if the task has no action-region part.
Pose CalcActionFrame(const ObjectSpec& object, const TaskSpec& task, const Eigen::Vector3d& u_O);

/// How much longer (s) a pour holds its full tilt on `object` than the demonstration did. The
/// fill passes the opening at a rate that scales with its free aperture, so the time to pass
/// at most the training fill (every fill is, FillForObject) is
///
///     T(object) ∝ 1 / (D − d)^k,    D the opening's inner diameter, d the particles' diameter,
///
/// relative to the training object (the demonstration's hold passed its fill):
/// extension = T_hold · (T(object) / T(training) − 1), clamped to [0, kMaxPourHoldExtension];
/// k = kPourApertureExponent. 0 when the object has no opening part.
/// @param[in] training_opening_radius the training object's opening radius (m).
/// @param[in] demo_hold the demonstrated time at full tilt (s).
double CalcPourHoldExtension(const ObjectSpec& object, const TaskSpec& task,
                             double training_opening_radius, double demo_hold);

/// Aperture exponent k of CalcPourHoldExtension (measured: see the README's tasks section).
inline constexpr double kPourApertureExponent = 1.0;
/// The longest extension of a pour's hold (s).
inline constexpr double kMaxPourHoldExtension = 4.0;

/// The time (s from the start) at the middle of a path's full tilt (the samples within 5° of
/// its largest tilt of z_A from the world's z) and how long that plateau lasts.
struct TiltPlateau {
  double t_mid = 0;
  double duration = 0;
  double max_tilt = 0;  ///< rad
};
TiltPlateau FindTiltPlateau(const PoseTrajectory& X_WA);

/// The same path held still at `t_hold` for `extension` seconds: samples after t_hold move
/// later by the extension, and samples at the path's rate fill the pause.
PoseTrajectory InsertHold(const PoseTrajectory& path, double t_hold, double extension);

/// An object-frame policy fitted to a task's demonstration (see the file comment).
/// @throws InputError naming the task file if it names no demonstration, grasp or training
///   object, or as dmp::FitDiscreteDmp for a bad demonstration.
dmp::DmpPolicy FitObjectCentricPolicy(const TaskSpec& task);

/// The motion one candidate executes. Value type.
struct TaskMotion {
  bool ok = true;
  std::string message;  ///< why the policy could not be integrated
  PolicyFrame frame = PolicyFrame::kObject;
  Pose X_WF = Pose::Identity();  ///< the policy frame
  Pose X_OA = Pose::Identity();  ///< object frame: the action-region frame
  Pose X_AE = Pose::Identity();  ///< object frame: the grasp in A
  Pose X_WE_start = Pose::Identity();
  Pose X_WE_goal = Pose::Identity();  ///< the hand at the DMP's goal
  double hold_extension = 0;          ///< s added at the pour's full tilt
  PoseTrajectory hand;                ///< X_WE(t) at the physics rate
};

/// The start pose and goal, in the policy frame F, of an object-frame policy's action region
/// with frame X_OA (CalcActionFrame of the object).
void CalcActionStartAndGoal(const TaskSpec& task, const dmp::DmpPolicy& policy, const Pose& X_OA,
                            Pose* X_FA_start, Pose* X_FA_goal);

/// The hand path of a candidate: the policy run from the candidate's start towards the task's
/// goal, at the physics rate, for an object-frame policy through the grasp (file comment), for
/// a hand-frame one from X_WO · X_OG to the hand goal (TaskPolicySpec::goal). The pour's hold
/// extension uses the task's particle count (the fill of this run).
/// @param[in] max_num_steps CVODE's step limit per output interval (a limit of 1 makes the
///   integration fail on purpose, for fault tests).
TaskMotion PlanTaskMotion(const ObjectModel& object, const TaskSpec& task,
                          const dmp::DmpPolicy& policy, const GraspCandidate& grasp,
                          long max_num_steps = 100000);

}  // namespace sagat::scenarios
