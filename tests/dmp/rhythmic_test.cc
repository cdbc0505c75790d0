#include <cmath>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/dmp/fit.h"
#include "sagat/dmp/generate.h"
#include "tests/dmp/synthetic_demos.h"

namespace sagat::dmp {
namespace {

using testing::AngleError;
using testing::PositionError;
using testing::ShakeDemo;
using testing::ShakePose;

constexpr double kDeg = M_PI / 180.0;
constexpr double kPeriod = 0.5;

DmpPolicy FitShake() {
  FitOptions options;
  options.num_basis = 25;
  return FitRhythmicDmp(ShakeDemo(), options);
}

TEST(RhythmicDmp, EstimatesThePeriod) {
  EXPECT_NEAR(EstimatePeriod(ShakeDemo()), kPeriod, 1e-5);
  EXPECT_NEAR(EstimatePeriod(ShakeDemo(0.8, 4)), 0.8, 1e-5);
  EXPECT_NEAR(FitShake().demo_time_scale(), kPeriod, 1e-5);
}

TEST(RhythmicDmp, ReproducesAPeriodicDemonstration) {
  const PoseTrajectory demo = ShakeDemo();
  const DmpPolicy policy = FitShake();
  const ReproductionError e = CalcReproductionError(policy, demo);
  std::printf("rhythmic reproduction: %.4f mm (%.4f %% of %.1f mm), %.4f deg\n",
              1e3 * e.position_rms, e.position_rms_percent, 1e3 * e.path_length,
              e.orientation_rms / kDeg);
  EXPECT_LT(e.position_rms_percent, 1.0);
  EXPECT_LT(e.position_rms, 1e-4);
  EXPECT_LT(e.orientation_rms, 1.0 * kDeg);
  // the anchor is the mean pose
  EXPECT_LT((policy.spec().p_goal - testing::kShakeCentre).norm(), 1e-3);
}

TEST(RhythmicDmp, KeepsItsLimitCycleFromAnyStart) {
  const DmpPolicy policy = FitShake();
  // start 10 cm and 30° away from the anchor: the motion settles onto the same cycle
  const Pose X_start = ApplyOffset(
      policy.goal_pose(), MakePose({0.1, -0.05, 0.05}, testing::AxisAngle(0.5, {1, 0, 0})));
  GenerateOptions options;
  options.duration = 10 * kPeriod;
  options.rate = 200;
  const DmpRollout rollout = GenerateRollout(policy, X_start, policy.goal_pose(), options);
  ASSERT_TRUE(rollout.ok()) << rollout.message;
  const double period = policy.demo_time_scale();
  // after 5 periods: periodic, and on the demonstrated cycle
  for (size_t i = 0; i < rollout.trajectory.size(); ++i) {
    const double t = rollout.trajectory.times()[i];
    if (t < 5 * kPeriod) continue;
    const Pose X = rollout.trajectory.poses()[i];
    const Pose X_earlier = rollout.trajectory.Sample(t - period);
    EXPECT_LT(PositionError(X, X_earlier), 1e-3) << t;
    // the demo at the same phase
    const double demo_t = std::fmod(t, period) * kPeriod / period;
    EXPECT_LT(PositionError(X, ShakePose(demo_t, kPeriod)), 1e-4) << t;
    EXPECT_LT(AngleError(X, ShakePose(demo_t, kPeriod)), 0.01 * kDeg) << t;
  }
}

TEST(RhythmicDmp, ModulatesAmplitudeAndFrequency) {
  const DmpPolicy policy = FitShake();
  auto x_range = [&](double amplitude, double frequency) {
    GenerateOptions options;
    options.duration = 12 * kPeriod;
    options.rate = 400;
    options.amplitude_scale = amplitude;
    options.frequency_scale = frequency;
    const DmpRollout rollout =
        GenerateRollout(policy, policy.goal_pose(), policy.goal_pose(), options);
    EXPECT_TRUE(rollout.ok());
    double lo = 1e9, hi = -1e9;
    for (size_t i = 0; i < rollout.trajectory.size(); ++i) {
      if (rollout.trajectory.times()[i] < 6 * kPeriod) continue;
      const double x = rollout.trajectory.poses()[i].translation().x() - policy.spec().p_goal.x();
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    return std::make_pair(hi - lo, rollout.tau);
  };
  const auto [range1, tau1] = x_range(1.0, 1.0);
  const auto [range2, tau2] = x_range(2.0, 1.0);
  const auto [range_fast, tau_fast] = x_range(1.0, 2.0);
  EXPECT_NEAR(range1, 0.12, 2e-3);        // the demo's x swing: ±6 cm
  EXPECT_NEAR(range2, 2 * range1, 1e-6);  // the position system is linear in r
  EXPECT_NEAR(tau_fast, tau1 / 2, 1e-15);
  EXPECT_NEAR(range_fast, range1, 2e-3);  // same shape at twice the frequency
  (void)tau2;
}

TEST(RhythmicDmp, FollowsAMovedAnchor) {
  const DmpPolicy policy = FitShake();
  const Pose X_anchor =
      ApplyOffset(policy.goal_pose(), MakePose({0.2, 0.1, -0.1}, Eigen::Quaterniond::Identity()));
  GenerateOptions options;
  options.duration = 8 * kPeriod;
  const DmpRollout rollout = GenerateRollout(policy, policy.goal_pose(), X_anchor, options);
  ASSERT_TRUE(rollout.ok());
  // over the last period the mean position is the new anchor
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int count = 0;
  for (size_t i = 0; i < rollout.trajectory.size(); ++i) {
    if (rollout.trajectory.times()[i] < 7 * kPeriod) continue;
    mean += rollout.trajectory.poses()[i].translation();
    ++count;
  }
  EXPECT_LT((mean / count - X_anchor.translation()).norm(), 2e-3);
}

TEST(RhythmicDmp, RejectsADemoWithoutAPeriod) {
  EXPECT_THROW(FitRhythmicDmp(testing::PourDemo(), FitOptions{}), InputError);
  FitOptions options;
  options.period = 10.0;  // longer than the demo
  try {
    FitRhythmicDmp(ShakeDemo(), options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'period'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sagat::dmp
