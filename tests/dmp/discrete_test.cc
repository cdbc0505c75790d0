#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/dmp/fit.h"
#include "sagat/dmp/generate.h"
#include "sagat/dmp/internal/so3.h"
#include "tests/dmp/synthetic_demos.h"

namespace sagat::dmp {
namespace {

using testing::AngleError;
using testing::AxisAngle;
using testing::LiftTiltReturnDemo;
using testing::PositionError;
using testing::PourDemo;

constexpr double kDeg = M_PI / 180.0;

DmpPolicy FitPour() { return FitDiscreteDmp(PourDemo(), FitOptions{}); }

TEST(DiscreteDmp, ReproducesDemonstration) {
  for (const PoseTrajectory& demo : {PourDemo(), LiftTiltReturnDemo()}) {
    const DmpPolicy policy = FitDiscreteDmp(demo, FitOptions{});
    const ReproductionError e = CalcReproductionError(policy, demo);
    EXPECT_LT(e.position_rms_percent, 1.0);
    EXPECT_LT(e.orientation_rms, 1.0 * kDeg);
    RecordProperty("position_rms_percent", std::to_string(e.position_rms_percent));
    std::printf("reproduction: %.4f mm (%.4f %% of %.1f mm), %.5f deg, final %.4f mm %.5f deg\n",
                1e3 * e.position_rms, e.position_rms_percent, 1e3 * e.path_length,
                e.orientation_rms / kDeg, 1e3 * e.final_position_error,
                e.final_orientation_error / kDeg);
  }
}

// the shipped example file (tests/data/dmp, used in the README) fits as documented
TEST(DiscreteDmp, FitsTheShippedDemonstration) {
  const std::string path = std::string(SAGAT_TEST_DATA_DIR) + "/dmp/pour_demo.csv";
  const DmpPolicy policy = FitDmpFromCsv(path, DmpKind::kDiscrete, FitOptions{});
  EXPECT_EQ(policy.spec().demo.path, path);
  EXPECT_EQ(policy.spec().demo.num_samples, 201);
  const ReproductionError e = CalcReproductionError(policy, ReadTrajectoryCsv(path));
  EXPECT_LT(e.position_rms_percent, 0.01);
  EXPECT_LT(e.orientation_rms, 0.01 * kDeg);
}

TEST(DiscreteDmp, ConvergesToDisplacedGoals) {
  const DmpPolicy policy = FitPour();
  const Pose X_start = policy.start_pose();
  const std::vector<Eigen::Vector3d> offsets = {
      {0.3, 0, 0}, {0, -0.3, 0}, {0, 0, 0.3}, Eigen::Vector3d(-1, 1, -1).normalized() * 0.3};
  const std::vector<Eigen::Quaterniond> turns = {AxisAngle(90 * kDeg, Eigen::Vector3d::UnitX()),
                                                 AxisAngle(-90 * kDeg, Eigen::Vector3d::UnitY()),
                                                 AxisAngle(90 * kDeg, Eigen::Vector3d::UnitZ()),
                                                 AxisAngle(90 * kDeg, Eigen::Vector3d(1, 1, 1))};
  for (size_t i = 0; i < offsets.size(); ++i) {
    const Pose X_goal = ApplyOffset(policy.goal_pose(), MakePose(offsets[i], turns[i]));
    const PoseTrajectory trajectory = GeneratePoseTrajectory(policy, X_start, X_goal, 0, 240);
    ASSERT_FALSE(trajectory.empty());
    EXPECT_LT(PositionError(trajectory.poses().back(), X_goal), 1e-3) << i;
    EXPECT_LT(AngleError(trajectory.poses().back(), X_goal), 0.1 * kDeg) << i;
  }
}

TEST(DiscreteDmp, ConvergesFromNewStart) {
  const DmpPolicy policy = FitPour();
  const Pose X_start =
      ApplyOffset(policy.start_pose(), MakePose({-0.2, 0.1, 0.05}, AxisAngle(1.0, {0, 1, 1})));
  const Pose X_goal = DefaultGoal(policy, X_start);
  const PoseTrajectory trajectory = GeneratePoseTrajectory(policy, X_start, X_goal, 3.0, 240);
  EXPECT_LT(PositionError(trajectory.poses().front(), X_start), 1e-12);
  EXPECT_LT(PositionError(trajectory.poses().back(), X_goal), 1e-3);
  EXPECT_LT(AngleError(trajectory.poses().back(), X_goal), 0.1 * kDeg);
}

TEST(DiscreteDmp, DoublingTauKeepsThePath) {
  const DmpPolicy policy = FitPour();
  const Pose X_goal =
      ApplyOffset(policy.goal_pose(), MakePose({0.1, 0.05, 0}, AxisAngle(0.3, {0, 0, 1})));
  GenerateOptions fast, slow;
  fast.duration = 2.0;
  fast.rate = 100;
  slow.duration = 4.0;
  slow.rate = 50;  // the same phases
  const DmpRollout a = GenerateRollout(policy, policy.start_pose(), X_goal, fast);
  const DmpRollout b = GenerateRollout(policy, policy.start_pose(), X_goal, slow);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_NEAR(b.trajectory.times()[i], 2 * a.trajectory.times()[i], 1e-12);
    EXPECT_LT(PositionError(a.trajectory.poses()[i], b.trajectory.poses()[i]), 1e-6) << i;
    EXPECT_LT(AngleError(a.trajectory.poses()[i], b.trajectory.poses()[i]), 1e-6) << i;
    // velocities halve
    EXPECT_LT((a.v_WE[i] - 2 * b.v_WE[i]).norm(), 1e-5) << i;
  }
}

TEST(DiscreteDmp, QuaternionNormStaysUnit) {
  const DmpPolicy policy = FitPour();
  // a large turn that also re-anchors the orientation chart
  const Pose X_goal =
      ApplyOffset(policy.goal_pose(), MakePose({0, 0, 0}, AxisAngle(170 * kDeg, {0, 1, 0})));
  GenerateOptions options;
  options.goal_changes.push_back(
      {2.0, ApplyOffset(X_goal, MakePose({0, 0, 0}, AxisAngle(170 * kDeg, {0, 1, 0})))});
  for (const Integrator integrator : {Integrator::kCvode, Integrator::kRk4}) {
    options.integrator = integrator;
    const DmpRollout rollout = GenerateRollout(policy, policy.start_pose(), X_goal, options);
    ASSERT_TRUE(rollout.ok()) << rollout.message;
    EXPECT_GT(rollout.num_chart_switches, 0);
    for (const Eigen::Quaterniond& q : rollout.q_WE) EXPECT_NEAR(q.norm(), 1.0, 1e-9);
  }
}

TEST(DiscreteDmp, CvodeAgreesWithRk4) {
  const DmpPolicy policy = FitPour();
  const Pose X_goal =
      ApplyOffset(policy.goal_pose(), MakePose({0.2, -0.1, 0.1}, AxisAngle(1.0, {1, 0, 1})));
  GenerateOptions cvode, rk4;
  cvode.rtol = 1e-10;
  cvode.atol = 1e-12;
  rk4.integrator = Integrator::kRk4;
  rk4.rk4_max_step = 1e-3;
  const DmpRollout a = GenerateRollout(policy, policy.start_pose(), X_goal, cvode);
  const DmpRollout b = GenerateRollout(policy, policy.start_pose(), X_goal, rk4);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  double worst_p = 0, worst_q = 0;
  for (size_t i = 0; i < a.trajectory.size(); ++i) {
    worst_p = std::max(worst_p, PositionError(a.trajectory.poses()[i], b.trajectory.poses()[i]));
    worst_q = std::max(worst_q, a.q_WE[i].angularDistance(b.q_WE[i]));
  }
  EXPECT_LT(worst_p, 1e-6);
  EXPECT_LT(worst_q, 1e-6);
  // the default tolerance is close too
  const DmpRollout c = GenerateRollout(policy, policy.start_pose(), X_goal, GenerateOptions{});
  EXPECT_LT(PositionError(c.trajectory.poses()[500], b.trajectory.poses()[500]), 1e-6);
}

TEST(DiscreteDmp, StartEqualToGoalKeepsTheDemonstratedShape) {
  const PoseTrajectory demo = LiftTiltReturnDemo();
  const DmpPolicy policy = FitDiscreteDmp(demo, FitOptions{});
  // a new place, start == goal: the same lift-tilt-return, moved
  const Pose X_move = MakePose({-0.1, 0.25, 0.05}, Eigen::Quaterniond::Identity());
  const Pose X_start = X_move * policy.start_pose();
  GenerateOptions options;
  for (const double t : demo.times()) options.output_times.push_back(t);
  const DmpRollout rollout = GenerateRollout(policy, X_start, X_start, options);
  ASSERT_TRUE(rollout.ok());
  double peak = 0;
  for (size_t i = 0; i < demo.size(); ++i) {
    const Pose& X = rollout.trajectory.poses()[i];
    ASSERT_TRUE(X.matrix().allFinite());
    EXPECT_LT(PositionError(X, X_move * demo.poses()[i]), 2e-3) << i;
    EXPECT_LT(AngleError(X, X_move * demo.poses()[i]), 1 * kDeg) << i;
    peak = std::max(peak, PositionError(X, X_start));
  }
  EXPECT_GT(peak, 0.15);  // it really moves
  // the pour policy with start == goal also moves finitely and returns
  const DmpPolicy pour = FitPour();
  const PoseTrajectory back =
      GeneratePoseTrajectory(pour, pour.start_pose(), pour.start_pose(), 0, 240);
  for (const Pose& X : back.poses()) ASSERT_TRUE(X.matrix().allFinite());
  EXPECT_LT(PositionError(back.poses().back(), pour.start_pose()), 1e-3);
}

TEST(DiscreteDmp, FollowsAGoalChangedDuringExecution) {
  const DmpPolicy policy = FitPour();
  const Pose X_new =
      ApplyOffset(policy.goal_pose(), MakePose({0, 0.2, 0}, AxisAngle(0.5, {0, 0, 1})));
  GenerateOptions options;
  options.duration = 4.0;
  options.goal_changes.push_back({1.5, X_new});
  const DmpRollout rollout =
      GenerateRollout(policy, policy.start_pose(), policy.goal_pose(), options);
  ASSERT_TRUE(rollout.ok()) << rollout.message;
  EXPECT_LT(PositionError(rollout.trajectory.poses().back(), X_new), 1e-3);
  EXPECT_LT(AngleError(rollout.trajectory.poses().back(), X_new), 0.1 * kDeg);
  // smooth: no jump between consecutive samples at 240 Hz
  for (size_t i = 1; i < rollout.trajectory.size(); ++i) {
    EXPECT_LT(PositionError(rollout.trajectory.poses()[i], rollout.trajectory.poses()[i - 1]),
              5e-3);
  }
}

TEST(DiscreteDmp, SameInputsGiveBitIdenticalOutput) {
  const DmpPolicy policy = FitPour();
  const Pose X_goal =
      ApplyOffset(policy.goal_pose(), MakePose({0.1, 0, 0}, AxisAngle(0.4, {1, 0, 0})));
  auto run = [&](std::vector<Vector7d>* out) {
    const DmpRollout r = GenerateRollout(policy, policy.start_pose(), X_goal, GenerateOptions{});
    for (const Pose& X : r.trajectory.poses()) out->push_back(PoseToXyzQxyzw(X));
  };
  std::vector<Vector7d> serial_a, serial_b, thread_a, thread_b;
  run(&serial_a);
  run(&serial_b);
  // two threads sharing the policy read-only
  std::thread t1([&] { run(&thread_a); });
  std::thread t2([&] { run(&thread_b); });
  t1.join();
  t2.join();
  ASSERT_EQ(serial_a.size(), serial_b.size());
  for (size_t i = 0; i < serial_a.size(); ++i) {
    EXPECT_TRUE((serial_a[i].array() == serial_b[i].array()).all()) << i;
    EXPECT_TRUE((serial_a[i].array() == thread_a[i].array()).all()) << i;
    EXPECT_TRUE((serial_a[i].array() == thread_b[i].array()).all()) << i;
  }
  // fitting is deterministic too
  EXPECT_TRUE(FitPour().spec() == policy.spec());
}

TEST(DiscreteDmp, OutputsAtTheRequestedRate) {
  const DmpPolicy policy = FitPour();
  const PoseTrajectory trajectory =
      GeneratePoseTrajectory(policy, policy.start_pose(), policy.goal_pose(), 4.0, 240);
  ASSERT_EQ(trajectory.size(), 961u);
  EXPECT_DOUBLE_EQ(trajectory.times()[1], 1.0 / 240);
  EXPECT_DOUBLE_EQ(trajectory.end_time(), 4.0);
  // a duration off the grid ends exactly at the duration
  const std::vector<double> times = OutputTimes(1.001, 100);
  EXPECT_EQ(times.size(), 102u);
  EXPECT_DOUBLE_EQ(times.back(), 1.001);
}

// tier 3: a CVODE failure is a status with CVODE's message, not an exception or a print
TEST(DiscreteDmp, IntegratorFailureIsAStatus) {
  const DmpPolicy policy = FitPour();
  GenerateOptions options;
  options.max_num_steps = 2;
  const DmpRollout rollout =
      GenerateRollout(policy, policy.start_pose(), policy.goal_pose(), options);
  EXPECT_EQ(rollout.status, GenerateStatus::kIntegratorFailed);
  EXPECT_NE(rollout.message.find("CVode failed with code -1"), std::string::npos)
      << rollout.message;
  EXPECT_TRUE(rollout.trajectory.empty());
}

TEST(DiscreteDmp, InvalidOptionsThrow) {
  const DmpPolicy policy = FitPour();
  GenerateOptions options;
  options.rate = -1;
  EXPECT_THROW(GenerateRollout(policy, policy.start_pose(), policy.goal_pose(), options),
               InputError);
  options = GenerateOptions{};
  options.frequency_scale = 2;
  EXPECT_THROW(GenerateRollout(policy, policy.start_pose(), policy.goal_pose(), options),
               InputError);
  options = GenerateOptions{};
  options.goal_changes.push_back({-1, Pose::Identity()});
  EXPECT_THROW(GenerateRollout(policy, policy.start_pose(), policy.goal_pose(), options),
               InputError);
}

}  // namespace
}  // namespace sagat::dmp
