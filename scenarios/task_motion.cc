#include "sagat/scenarios/task_motion.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "sagat/common/error.h"
#include "sagat/dmp/fit.h"
#include "sagat/dmp/generate.h"
#include "sagat/scenarios/policy_rollout.h"

namespace sagat::scenarios {
namespace {

constexpr double kDegree = M_PI / 180;
constexpr double kPlateauBand = 5 * kDegree;  // samples this close to the largest tilt

double Tilt(const Eigen::Matrix3d& R_WA) { return std::acos(std::clamp(R_WA(2, 2), -1.0, 1.0)); }

// The extent of a part from its centre along the object-frame direction u (support function).
double SupportAlong(const ObjectPart& part, const Eigen::Vector3d& u_O) {
  const Eigen::Vector3d u_P = part.X_OP.linear().transpose() * u_O;
  if (part.kind == ObjectPart::Kind::kCylinder) {
    return part.half_size.x() * std::hypot(u_P.x(), u_P.y()) +
           part.half_size.z() * std::abs(u_P.z());
  }
  return part.half_size.cwiseProduct(u_P.cwiseAbs()).sum();
}

}  // namespace

Pose CalcPolicyFrame(const TaskSpec& task) {
  return task.policy.goal_frame == GoalFrame::kTarget ? task.X_WT * task.policy.X_TF
                                                      : Pose::Identity();
}

Eigen::Vector3d CalcLipDirection(const std::vector<Eigen::Matrix3d>& R_WO) {
  double best = -1;
  Eigen::Vector3d u_O(0, -1, 0);
  for (const Eigen::Matrix3d& R : R_WO) {
    const double tilt = Tilt(R);
    if (tilt <= best) continue;
    // the downward vertical in the object frame, projected on its xy plane
    const Eigen::Vector3d down_O = R.transpose() * Eigen::Vector3d(0, 0, -1);
    const Eigen::Vector3d horizontal(down_O.x(), down_O.y(), 0);
    if (horizontal.norm() < 1e-6) continue;
    best = tilt;
    u_O = horizontal.normalized();
  }
  return u_O;
}

Eigen::Vector3d CalcPolicyLipDirection(const dmp::DmpPolicy& policy, const Pose& X_WF) {
  dmp::GenerateOptions options;
  options.rate = 60;
  const dmp::DmpRollout rollout =
      dmp::GenerateRollout(policy, policy.start_pose(), policy.goal_pose(), options);
  std::vector<Eigen::Matrix3d> R_WO;
  for (const Pose& X_FA : rollout.trajectory.poses()) R_WO.push_back(X_WF.linear() * X_FA.linear());
  return CalcLipDirection(R_WO);
}

Pose CalcActionFrame(const ObjectSpec& object, const TaskSpec& task, const Eigen::Vector3d& u_O) {
  Pose X_OA = Pose::Identity();
  switch (task.kind) {
    case TaskKind::kPour: {
      // the lip: the opening's rim point along u
      const ObjectPart& opening = object.ActionRegionPart(task.name);
      X_OA.translation() = opening.X_OP.translation() + SupportAlong(opening, u_O) * u_O;
      break;
    }
    case TaskKind::kShake:
      X_OA.translation() = object.ActionRegionPart(task.name).X_OP.translation();
      break;
    case TaskKind::kHandover:
      break;  // the object frame: the goal is the object's pose
  }
  return X_OA;
}

double CalcPourHoldExtension(const ObjectSpec& object, const TaskSpec& task,
                             double training_opening_radius, double demo_hold) {
  const ObjectPart* opening = object.FindPart("opening");
  if (!opening || training_opening_radius <= 0 || task.particles <= 0 || demo_hold <= 0) return 0;
  // the free aperture for particles of diameter d
  const double d = 2 * task.liquid.radius;
  const double aperture = std::max(2 * opening->half_size.x() - d, 0.25 * d);
  const double aperture_train = std::max(2 * training_opening_radius - d, 0.25 * d);
  const double ratio = std::pow(aperture_train / aperture, kPourApertureExponent);
  return std::clamp(demo_hold * (ratio - 1), 0.0, kMaxPourHoldExtension);
}

TiltPlateau FindTiltPlateau(const PoseTrajectory& X_WA) {
  TiltPlateau plateau;
  if (X_WA.empty()) return plateau;
  const std::vector<Pose>& poses = X_WA.poses();
  size_t peak = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const double tilt = Tilt(poses[i].linear());
    if (tilt > plateau.max_tilt) plateau.max_tilt = tilt, peak = i;
  }
  // the contiguous samples around the peak within the band
  size_t first = peak, last = peak;
  while (first > 0 && Tilt(poses[first - 1].linear()) >= plateau.max_tilt - kPlateauBand) --first;
  while (last + 1 < poses.size() &&
         Tilt(poses[last + 1].linear()) >= plateau.max_tilt - kPlateauBand) {
    ++last;
  }
  const std::vector<double>& t = X_WA.times();
  plateau.duration = t[last] - t[first];
  plateau.t_mid = 0.5 * (t[first] + t[last]) - X_WA.start_time();
  return plateau;
}

PoseTrajectory InsertHold(const PoseTrajectory& path, double t_hold, double extension) {
  if (extension <= 0 || path.size() < 2) return path;
  const std::vector<double>& t = path.times();
  const double dt = t[1] - t[0];
  const int count = static_cast<int>(std::lround(extension / dt));
  if (count <= 0) return path;
  // the sample nearest t_hold is held
  const double t_abs = path.start_time() + t_hold;
  size_t k = std::lower_bound(t.begin(), t.end(), t_abs) - t.begin();
  k = std::min(k, t.size() - 1);
  std::vector<double> times;
  std::vector<Pose> poses;
  times.reserve(t.size() + count);
  poses.reserve(t.size() + count);
  for (size_t i = 0; i <= k; ++i) times.push_back(t[i]), poses.push_back(path.poses()[i]);
  for (int j = 1; j <= count; ++j) times.push_back(t[k] + j * dt), poses.push_back(path.poses()[k]);
  for (size_t i = k + 1; i < t.size(); ++i) {
    times.push_back(t[i] + count * dt);
    poses.push_back(path.poses()[i]);
  }
  return PoseTrajectory(std::move(times), std::move(poses));
}

dmp::DmpPolicy FitObjectCentricPolicy(const TaskSpec& task) {
  const TaskPolicySpec& p = task.policy;
  if (p.demo.empty())
    ThrowInputError(task.file, "policy.demo", "the task names no demonstration to fit");
  if (p.grasp.empty()) {
    ThrowInputError(task.file, "policy.grasp",
                    "an object-frame policy needs the grasp the demonstration was taught with");
  }
  if (p.object.empty()) {
    ThrowInputError(task.file, "policy.object",
                    "an object-frame policy needs the object the demonstration was taught with");
  }
  const PoseTrajectory demo = ReadTrajectoryCsv(p.demo);
  const GraspCandidate grasp = LoadGraspFile(p.grasp);
  const ObjectSpec training = LoadObjectSpec(p.object);
  // the training object's path through the taught grasp
  const Pose X_GO = grasp.X_OG.inverse();
  std::vector<Eigen::Matrix3d> R_WO;
  for (const Pose& X_WE : demo.poses()) R_WO.push_back((X_WE * X_GO).linear());
  const Pose X_OA = CalcActionFrame(training, task, CalcLipDirection(R_WO));
  // ... as the action region's, in the policy frame
  const Pose X_FW = CalcPolicyFrame(task).inverse();
  std::vector<Pose> X_FA;
  for (const Pose& X_WE : demo.poses()) X_FA.push_back(X_FW * X_WE * X_GO * X_OA);
  const PoseTrajectory motion(demo.times(), std::move(X_FA));
  const dmp::DemoProvenance provenance = dmp::ReadDemoProvenance(p.demo);
  dmp::FitOptions options;
  options.num_basis = p.num_basis;
  return p.kind == dmp::DmpKind::kDiscrete ? dmp::FitDiscreteDmp(motion, options, provenance)
                                           : dmp::FitRhythmicDmp(motion, options, provenance);
}

void CalcActionStartAndGoal(const TaskSpec& task, const dmp::DmpPolicy& policy, const Pose& X_OA,
                            Pose* X_FA_start, Pose* X_FA_goal) {
  SAGAT_DEMAND(X_FA_start != nullptr && X_FA_goal != nullptr);
  const Pose X_WF = CalcPolicyFrame(task);
  *X_FA_start = X_WF.inverse() * task.X_WO * X_OA;
  switch (task.policy.goal_frame) {
    case GoalFrame::kTarget:
      *X_FA_goal = policy.goal_pose();
      break;
    case GoalFrame::kStart:
      *X_FA_goal = dmp::DefaultGoal(policy, *X_FA_start);
      break;
    case GoalFrame::kWorld:
      *X_FA_goal = policy.goal_pose();
      if (task.kind == TaskKind::kHandover) {
        // the object at the handover position, in the demonstrated orientation
        X_FA_goal->translation() =
            task.handover.p_WO_goal + X_FA_goal->linear() * X_OA.translation();
      }
      break;
  }
}

TaskMotion PlanTaskMotion(const ObjectModel& object, const TaskSpec& task,
                          const dmp::DmpPolicy& policy, const GraspCandidate& grasp,
                          long max_num_steps) {
  TaskMotion motion;
  motion.frame = task.policy.frame;
  dmp::GenerateOptions generate;
  generate.duration = task.policy.duration;
  generate.rate = 1.0 / task.physics.time_step;
  generate.max_num_steps = max_num_steps;
  Pose X_F_start, X_F_goal;
  if (motion.frame == PolicyFrame::kHand) {
    // the taught hand path from the candidate's hand pose to the hand goal
    X_F_start = CalcTaskStart(task, grasp);
    X_F_goal = CalcTaskGoal(task, X_F_start);
  } else {
    // the action region's demonstrated motion, retargeted to this object
    motion.X_WF = CalcPolicyFrame(task);
    const Eigen::Vector3d u_O = task.kind == TaskKind::kPour
                                    ? CalcPolicyLipDirection(policy, motion.X_WF)
                                    : Eigen::Vector3d(0, -1, 0);
    motion.X_OA = CalcActionFrame(object.spec, task, u_O);
    motion.X_AE = motion.X_OA.inverse() * grasp.X_OG;
    CalcActionStartAndGoal(task, policy, motion.X_OA, &X_F_start, &X_F_goal);
  }
  const dmp::DmpRollout rollout = dmp::GenerateRollout(policy, X_F_start, X_F_goal, generate);
  if (!rollout.ok() || rollout.trajectory.size() < 2) {
    motion.ok = false;
    motion.message = rollout.message.empty() ? "the policy produced no motion" : rollout.message;
    return motion;
  }
  if (motion.frame == PolicyFrame::kHand) {
    motion.hand = rollout.trajectory;
  } else {
    PoseTrajectory action = rollout.trajectory.Transformed(motion.X_WF);
    // a pour through a narrow opening holds its full tilt longer
    if (task.kind == TaskKind::kPour && task.policy.scale_pour_time) {
      const TiltPlateau plateau = FindTiltPlateau(action);
      motion.hold_extension = CalcPourHoldExtension(
          object.spec, task, task.policy.training_opening_radius, plateau.duration);
      action = InsertHold(action, plateau.t_mid, motion.hold_extension);
    }
    std::vector<Pose> hand;
    hand.reserve(action.size());
    for (const Pose& X_WA : action.poses()) hand.push_back(X_WA * motion.X_AE);
    motion.hand = PoseTrajectory(action.times(), std::move(hand));
  }
  motion.X_WE_start = motion.hand.poses().front();
  motion.X_WE_goal =
      motion.frame == PolicyFrame::kHand ? X_F_goal : motion.X_WF * X_F_goal * motion.X_AE;
  return motion;
}

}  // namespace sagat::scenarios
