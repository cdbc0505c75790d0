#include "sagat/scenarios/demonstration.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/trajectory.h"
#include "sagat/dmp/fit.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/policy_rollout.h"
#include "sagat/scenarios/success.h"
#include "sagat/scenarios/task.h"
#include "sagat/scenarios/task_motion.h"

namespace sagat::scenarios {
namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// What `sagat demo` writes for the task, as text.
std::string Regenerate(const std::string& name) {
  TaskSpec task = LoadTaskSpec(kScenarios + "tasks/" + name + ".yaml");
  // the pour was made from the built-in pour (sagat demo without --task-file)
  if (task.kind == TaskKind::kPour) task.X_WO = DefaultPourTask().X_WO;
  const Pose X_WE0 = CalcTaskStart(task, LoadGraspFile(task.policy.grasp));
  std::vector<Waypoint> w;
  if (task.kind == TaskKind::kPour) w = PourWaypoints(X_WE0);
  if (task.kind == TaskKind::kShake) {
    w = ShakeWaypoints(X_WE0, 0.12, task.shake.demo_amplitude, 0.5, 5, task.shake.axis);
  }
  if (task.kind == TaskKind::kHandover) w = HandoverWaypoints(X_WE0, CalcTaskGoal(task, X_WE0));
  const std::string path = ::testing::TempDir() + name + "_demo.csv";
  WriteTrajectoryCsv(path, MakeDemonstration(w, 100, {}, 1));
  return ReadText(path);
}

TEST(Demonstration, ShippedDemonstrationsAreWhatTheToolWrites) {
  for (const char* name : {"pour", "shake", "handover"}) {
    EXPECT_TRUE(Regenerate(name) == ReadText(kScenarios + "demos/" + name + ".csv")) << name;
  }
}

TEST(Demonstration, ShakeHasTheAmplitudeAndPeriodItsTaskExpects) {
  const TaskSpec task = LoadTaskSpec(kScenarios + "tasks/shake.yaml");
  const PoseTrajectory demo = ReadTrajectoryCsv(task.policy.demo);
  const double amplitude = CalcOscillationAmplitude(demo, task.shake.axis, task.shake.window_start,
                                                    task.shake.window_end);
  EXPECT_NEAR(amplitude, task.shake.demo_amplitude, 1e-3);  // the tremor is 0.4 mm
  // 2 Hz: the extremes alternate every 0.25 s from 1.25 s to 3.5 s
  const double y0 = demo.poses().front().translation().y();
  for (int k = 0; k < 10; ++k) {
    const double t = 1.25 + 0.25 * k;
    const double y = demo.Sample(demo.start_time() + t).translation().y() - y0;
    EXPECT_NEAR(y, k % 2 == 0 ? 0.05 : -0.05, 1e-3) << "at t = " << t;
  }
  // orientation held: the lift and the shake only translate the hand
  for (const Pose& X : demo.poses()) {
    EXPECT_LT(Eigen::AngleAxisd(X.linear().transpose() * demo.poses().front().linear()).angle(),
              0.01);
  }
}

TEST(Demonstration, HandoverEndsStillAtTheHandoverPose) {
  const TaskSpec task = LoadTaskSpec(kScenarios + "tasks/handover.yaml");
  const PoseTrajectory demo = ReadTrajectoryCsv(task.policy.demo);
  const Pose X_GO = LoadGraspFile(task.policy.grasp).X_OG.inverse();
  const Pose X_WO_end = demo.poses().back() * X_GO;
  EXPECT_LT((X_WO_end.translation() - task.handover.p_WO_goal).norm(), 1e-9);
  EXPECT_GT(X_WO_end.linear()(2, 2), 1 - 1e-9);  // upright
  // still over the last 0.8 s (tremor aside)
  for (size_t i = 0; i < demo.size(); ++i) {
    if (demo.times()[i] < 2.2) continue;
    EXPECT_LT((demo.poses()[i].translation() - demo.poses().back().translation()).norm(), 1e-3);
  }
}

TEST(Demonstration, BadShakeParametersAreRejected) {
  EXPECT_THROW(ShakeWaypoints(Pose::Identity(), 0.1, -0.05), InputError);
  EXPECT_THROW(ShakeWaypoints(Pose::Identity(), 0.1, 0.05, 0.5, 0), InputError);
  EXPECT_THROW(ShakeWaypoints(Pose::Identity(), 0.1, 0.05, 0.5, 5, Eigen::Vector3d::Zero()),
               InputError);
}

// Each task's policy, fitted as the task file says, reproduces its demonstration closely.
// Run from the taught grasp, each task's policy (object frame) moves the hand along the
// demonstration, and its hand-frame fit reproduces the demonstration file itself.
TEST(Demonstration, TaskPoliciesReproduceTheirDemonstrations) {
  for (const char* name : {"pour", "shake", "handover"}) {
    TaskSpec task = LoadTaskSpec(kScenarios + "tasks/" + name + ".yaml");
    const PoseTrajectory demo = ReadTrajectoryCsv(task.policy.demo);
    const auto object = LoadObject(task.policy.object);
    const TaskMotion motion =
        PlanTaskMotion(*object, task, FitTaskPolicy(task), LoadGraspFile(task.policy.grasp));
    ASSERT_TRUE(motion.ok) << name;
    double sum = 0, worst_angle = 0;
    for (size_t i = 0; i < motion.hand.size(); ++i) {
      const Pose expected = demo.Sample(motion.hand.times()[i]);
      sum += (motion.hand.poses()[i].translation() - expected.translation()).squaredNorm();
      worst_angle = std::max(worst_angle, Eigen::AngleAxisd(expected.linear().transpose() *
                                                            motion.hand.poses()[i].linear())
                                              .angle());
    }
    EXPECT_LT(std::sqrt(sum / motion.hand.size()), 1e-3) << name;
    EXPECT_LT(worst_angle, 1.0 * M_PI / 180) << name;
    task.policy.frame = PolicyFrame::kHand;
    const dmp::ReproductionError e = dmp::CalcReproductionError(FitTaskPolicy(task), demo);
    EXPECT_LT(e.position_rms, 1e-3) << name;
    EXPECT_LT(e.orientation_rms, 0.5 * M_PI / 180) << name;
  }
}

}  // namespace
}  // namespace sagat::scenarios
