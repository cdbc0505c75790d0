#include "sagat/scenarios/task_motion.h"

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/trajectory.h"
#include "sagat/scenarios/policy_rollout.h"
#include "sagat/scenarios/rollout.h"

namespace sagat::scenarios {
namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";
constexpr double kDeg = M_PI / 180;

TaskSpec Task(const std::string& name) {
  return LoadTaskSpec(kScenarios + "tasks/" + name + ".yaml");
}
GraspCandidate Grasp(const std::string& name) {
  return LoadGraspFile(kScenarios + "grasps/" + name + ".yaml");
}
std::shared_ptr<const ObjectModel> Object(const std::string& name) {
  return LoadObject(kScenarios + "objects/" + name + ".yaml");
}

double Angle(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// Whatever the grasp, the object moves as the demonstration moved the training object: the
// object's path through two different grasps is the same, and the demonstrated one.
TEST(TaskMotion, ObjectFollowsTheDemonstrationWhateverTheGrasp) {
  const TaskSpec task = Task("pour");
  const auto mug = Object("blue_mug");
  const dmp::DmpPolicy policy = FitTaskPolicy(task);
  const PoseTrajectory demo = ReadTrajectoryCsv(task.policy.demo);
  const GraspCandidate taught = Grasp("blue_mug_handle");
  const GraspCandidate flipped = Grasp("blue_mug_handle_flipped");
  const TaskMotion a = PlanTaskMotion(*mug, task, policy, taught);
  const TaskMotion b = PlanTaskMotion(*mug, task, policy, flipped);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_DOUBLE_EQ(a.hold_extension, 0);  // the training object's own opening
  ASSERT_EQ(a.hand.size(), b.hand.size());
  double worst_pair = 0, worst_demo = 0;
  for (size_t i = 0; i < a.hand.size(); ++i) {
    const Pose X_WO_a = a.hand.poses()[i] * taught.X_OG.inverse();
    const Pose X_WO_b = b.hand.poses()[i] * flipped.X_OG.inverse();
    worst_pair = std::max(worst_pair, (X_WO_a.translation() - X_WO_b.translation()).norm());
    worst_pair = std::max(worst_pair, Angle(X_WO_a, X_WO_b));
    const Pose X_WO_demo = demo.Sample(a.hand.times()[i]) * taught.X_OG.inverse();
    worst_demo = std::max(worst_demo, (X_WO_a.translation() - X_WO_demo.translation()).norm());
  }
  EXPECT_LT(worst_pair, 1e-6);
  EXPECT_LT(worst_demo, 2e-3);  // the DMP's reproduction of the demonstration
  // the hand starts at the candidate's grasp pose
  EXPECT_TRUE(b.X_WE_start.isApprox(task.X_WO * flipped.X_OG, 1e-9));
}

// The pour's lip: the rim point that is lowest at the demonstrated full tilt, towards the
// target; the goal puts another object's lip where the training mug's was.
TEST(TaskMotion, PourGoalPutsTheLipWhereTheDemonstrationPutIt) {
  const TaskSpec task = Task("pour");
  const dmp::DmpPolicy policy = FitTaskPolicy(task);
  const Eigen::Vector3d u_O = CalcPolicyLipDirection(policy, CalcPolicyFrame(task));
  // the mug stands turned 180° about z, the target at +y of the world: the lip is at −y_O
  EXPECT_LT((u_O - Eigen::Vector3d(0, -1, 0)).norm(), 0.05) << u_O.transpose();
  const auto mug = Object("blue_mug");
  const auto glass = Object("glass");
  Pose start_mug, goal_mug, start_glass, goal_glass;
  CalcActionStartAndGoal(task, policy, CalcActionFrame(mug->spec, task, u_O), &start_mug,
                         &goal_mug);
  CalcActionStartAndGoal(task, policy, CalcActionFrame(glass->spec, task, u_O), &start_glass,
                         &goal_glass);
  EXPECT_TRUE(goal_mug.isApprox(goal_glass, 1e-12));
  EXPECT_FALSE(start_mug.isApprox(start_glass, 1e-6));  // another opening, another start
}

TEST(TaskMotion, HandoverGoalIsTheObjectUprightAtTheHandoverPosition) {
  const TaskSpec task = Task("handover");
  const dmp::DmpPolicy policy = FitTaskPolicy(task);
  const auto bottle = Object("bottle");
  Pose start, goal;
  CalcActionStartAndGoal(task, policy, CalcActionFrame(bottle->spec, task, {}), &start, &goal);
  EXPECT_LT((goal.translation() - task.handover.p_WO_goal).norm(), 1e-12);
  EXPECT_LT(std::acos(std::clamp(goal.linear()(2, 2), -1.0, 1.0)), 1 * kDeg);
}

TEST(TaskMotion, ShakeGoalMovesTheBodyByTheDemonstratedDisplacement) {
  const TaskSpec task = Task("shake");
  const dmp::DmpPolicy policy = FitTaskPolicy(task);
  const auto glass = Object("glass");
  Pose start, goal;
  CalcActionStartAndGoal(task, policy, CalcActionFrame(glass->spec, task, {}), &start, &goal);
  const Eigen::Vector3d d = policy.goal_pose().translation() - policy.start_pose().translation();
  EXPECT_LT((goal.translation() - start.translation() - d).norm(), 1e-12);
  EXPECT_NEAR(d.z(), 0.12, 2e-3);  // lifted 12 cm, as taught
}

// A narrow opening pours longer: the bottle's neck holds the full tilt for longer than the
// mug, the hold is inserted at the plateau and the rest of the motion is unchanged.
TEST(TaskMotion, NarrowOpeningHoldsTheFullTiltLonger) {
  const TaskSpec task = Task("pour");
  const auto bottle = Object("bottle");
  const dmp::DmpPolicy policy = FitTaskPolicy(task);
  const GraspCandidate grasp = Grasp("blue_mug_handle");  // any pose: only the timing is read
  const TaskMotion base = PlanTaskMotion(*Object("blue_mug"), task, policy, grasp);
  const TaskMotion m = PlanTaskMotion(*bottle, task, policy, grasp);
  ASSERT_TRUE(m.ok);
  EXPECT_GT(m.hold_extension, 0.5);
  EXPECT_LE(m.hold_extension, kMaxPourHoldExtension);
  EXPECT_NEAR(m.hand.duration(), base.hand.duration() + m.hold_extension, 1.0 / 240 + 1e-9);
  // InsertHold: a still pause, times strictly increasing at the path's rate
  const PoseTrajectory path = base.hand;
  const PoseTrajectory held = InsertHold(path, 1.0, 0.5);
  EXPECT_EQ(held.size(), path.size() + 120);
  EXPECT_TRUE(
      held.Sample(path.start_time() + 1.2).isApprox(path.Sample(path.start_time() + 1.0), 1e-9));
  EXPECT_TRUE(
      held.Sample(path.start_time() + 2.5).isApprox(path.Sample(path.start_time() + 2.0), 1e-9));
}

TEST(TaskMotion, TiltPlateauFindsTheHeldTilt) {
  std::vector<double> t;
  std::vector<Pose> poses;
  for (int i = 0; i <= 300; ++i) {
    t.push_back(i * 0.01);
    const double s = i < 100 ? i / 100.0 : i < 200 ? 1.0 : (300 - i) / 100.0;
    poses.push_back(
        MakePose(Eigen::Vector3d::Zero(),
                 Eigen::Quaterniond(Eigen::AngleAxisd(s * 110 * kDeg, Eigen::Vector3d::UnitX()))));
  }
  const TiltPlateau p = FindTiltPlateau(PoseTrajectory(t, poses));
  EXPECT_NEAR(p.max_tilt, 110 * kDeg, 1e-9);
  EXPECT_NEAR(p.t_mid, 1.5, 0.02);
  EXPECT_NEAR(p.duration, 1.0 + 2 * 5.0 / 110, 0.02);
}

TEST(TaskMotion, ObjectFramePolicyNeedsTheTaughtGraspAndObject) {
  TaskSpec task = Task("pour");
  task.policy.grasp.clear();
  try {
    FitTaskPolicy(task);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("policy.grasp"), std::string::npos) << e.what();
  }
}

// A rim pinch of the ashtray from the sampler whose pour needs the Panda's wrist (joint 7) past
// its limit 1.2 s into the task: the candidate is unreachable, with the time and the joint, and
// nothing is simulated. Without the arm (a floating hand) the same grasp is simulated.
TEST(TaskMotion, GraspNeedingTheWristPastItsLimitIsUnreachable) {
  const auto ashtray = Object("ashtray");
  TaskSpec task = Task("pour");
  task.particles = 40;
  ASSERT_FALSE(task.arm_file.empty());
  GraspCandidate grasp;
  grasp.id = "s0157-0-1";
  grasp.X_OG = PoseFromXyzQxyzw((Vector7d() << -0.004686349268352066, 0.052722175037355906,
                                 0.024077749285908046, 0.9912548400083447, 0.03597861076319704,
                                 -0.0775699141440718, 0.10051014947388488)
                                    .finished());
  grasp.width = 0.019020937018301275;
  const TaskRun run = RunTask(*ashtray, task, FitTaskPolicy(task), grasp, 1);
  EXPECT_FALSE(run.reachable);
  EXPECT_EQ(run.record.status, RolloutStatus::kUnreachable);
  EXPECT_TRUE(run.record.frames.empty());
  EXPECT_NE(run.record.message.find("panda_joint7 past its limit"), std::string::npos)
      << run.record.message;
  EXPECT_NE(run.record.message.find("unreachable at t = 1.2"), std::string::npos)
      << run.record.message;
  EXPECT_FALSE(run.success.success);
  EXPECT_EQ(run.success.reasons.front().rfind("status unreachable", 0), 0u)
      << run.success.reasons.front();
  task.arm_file.clear();
  task.settle_time = 0.1;
  const TaskRun floating = RunTask(*ashtray, task, FitTaskPolicy(task), grasp, 1);
  EXPECT_TRUE(floating.reachable);
  EXPECT_FALSE(floating.record.frames.empty());
}

}  // namespace
}  // namespace sagat::scenarios
