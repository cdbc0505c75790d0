// The discrete DMP reaches its goal and keeps still through a demonstrated rest: on
// demonstrations that rest at their start, that end while still moving (a tremor to the last
// sample, a cut-off) or both, and on the shipped task demonstrations.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/dmp/fit.h"
#include "sagat/dmp/generate.h"
#include "tests/dmp/synthetic_demos.h"

namespace sagat::dmp {
namespace {

using testing::AngleError;
using testing::AxisAngle;
using testing::PositionError;
using testing::SegmentDemo;
using testing::SegmentPourWaypoints;
using testing::Tremor;

constexpr double kDeg = M_PI / 180.0;
// what the DMP guarantees
constexpr double kMaxGoalPositionError = 1e-3;     // m, final pose to the goal
constexpr double kMaxGoalAngleError = 0.1 * kDeg;  // rad
constexpr double kMaxStartDrift = 0.5e-3;          // m, during a demonstrated rest
constexpr double kMaxStartTurn = 0.05 * kDeg;      // rad, during a demonstrated rest

constexpr double kRest = 0.8;  // s
// a demonstrator's tremor: 0.4 mm and 0.15° at 4–10 Hz
const Tremor kTremorFromStart{0.4e-3, 0.15 * kDeg, 0.0};
const Tremor kTremorAfterRest{0.4e-3, 0.15 * kDeg, kRest};

// rests 0.8 s, then pours and ends still
PoseTrajectory RestDemo() { return SegmentDemo(SegmentPourWaypoints(kRest), kRest + 4.0); }
// pours with a tremor that lasts to the last sample
PoseTrajectory TremorDemo() {
  return SegmentDemo(SegmentPourWaypoints(0), 4.0, 100.0, kTremorFromStart);
}
// cut off at 3.5 s while tilting back at 1.5 rad/s
PoseTrajectory CutOffDemo() { return SegmentDemo(SegmentPourWaypoints(0), 3.5); }
// rests 0.8 s, then pours with a tremor to the last sample
PoseTrajectory RestAndTremorDemo() {
  return SegmentDemo(SegmentPourWaypoints(kRest), kRest + 4.0, 100.0, kTremorAfterRest);
}

// Goals displaced from the demonstrated one by 10 cm and 30° (and none).
std::vector<Pose> Goals(const DmpPolicy& policy) {
  std::vector<Pose> goals = {policy.goal_pose()};
  const std::vector<Eigen::Vector3d> offsets = {
      {0.1, 0, 0}, {0, -0.1, 0}, {0, 0, 0.1}, Eigen::Vector3d(1, -1, 1).normalized() * 0.1};
  const std::vector<Eigen::Vector3d> axes = {
      Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), {1, 1, 0}};
  for (size_t i = 0; i < offsets.size(); ++i) {
    goals.push_back(
        ApplyOffset(policy.goal_pose(), MakePose(offsets[i], AxisAngle(30 * kDeg, axes[i]))));
  }
  return goals;
}

// The rollout at 240 Hz over the demonstrated duration (the default options).
DmpRollout RunDefault(const DmpPolicy& policy, const Pose& X_start, const Pose& X_goal) {
  const DmpRollout rollout = GenerateRollout(policy, X_start, X_goal, GenerateOptions{});
  EXPECT_TRUE(rollout.ok()) << rollout.message;
  return rollout;
}

void ExpectEndsAtTheGoal(const DmpRollout& rollout, const Pose& X_goal, const std::string& what) {
  ASSERT_FALSE(rollout.trajectory.empty()) << what;
  const Pose& X_end = rollout.trajectory.poses().back();
  EXPECT_LT(PositionError(X_end, X_goal), kMaxGoalPositionError) << what;
  EXPECT_LT(AngleError(X_end, X_goal), kMaxGoalAngleError) << what;
  // and at rest there: 1 mm/s, 0.1°/s
  EXPECT_LT(rollout.v_WE.back().norm(), 1e-3) << what;
  EXPECT_LT(rollout.w_WE.back().norm(), 0.1 * kDeg) << what;
}

// The largest deviation from the start up to `until` (s).
void ExpectStillUntil(const DmpRollout& rollout, double until, const std::string& what) {
  const Pose& X_start = rollout.X_WE_start;
  double drift = 0, turn = 0;
  int count = 0;
  for (size_t i = 0; i < rollout.trajectory.size(); ++i) {
    if (rollout.trajectory.times()[i] > until) break;
    drift = std::max(drift, PositionError(rollout.trajectory.poses()[i], X_start));
    turn = std::max(turn, AngleError(rollout.trajectory.poses()[i], X_start));
    ++count;
  }
  EXPECT_GT(count, 1) << what;
  EXPECT_LT(drift, kMaxStartDrift) << what;
  EXPECT_LT(turn, kMaxStartTurn) << what;
}

void ExpectReproduces(const DmpPolicy& policy, const PoseTrajectory& demo, double max_rms,
                      double max_angle_rms, const std::string& what) {
  const ReproductionError e = CalcReproductionError(policy, demo);
  EXPECT_LT(e.position_rms, max_rms) << what;
  EXPECT_LT(e.orientation_rms, max_angle_rms) << what;
  EXPECT_GE(e.position_max, e.position_rms) << what;
  EXPECT_GE(e.orientation_max, e.orientation_rms) << what;
  std::printf("%s: RMS %.4f mm %.4f deg, max %.4f mm %.4f deg, final %.2e mm %.2e deg\n",
              what.c_str(), 1e3 * e.position_rms, e.orientation_rms / kDeg, 1e3 * e.position_max,
              e.orientation_max / kDeg, 1e3 * e.final_position_error,
              e.final_orientation_error / kDeg);
}

TEST(DmpGoal, FitFindsTheDemonstratedRest) {
  EXPECT_NEAR(FitDiscreteDmp(RestDemo(), FitOptions{}).spec().start_rest, kRest, 0.03);
  EXPECT_NEAR(FitDiscreteDmp(RestAndTremorDemo(), FitOptions{}).spec().start_rest, kRest, 0.03);
  // a motion that starts smoothly at once, or stillness shorter than min_rest, is no rest
  EXPECT_EQ(FitDiscreteDmp(TremorDemo(), FitOptions{}).spec().start_rest, 0.0);
  EXPECT_EQ(FitDiscreteDmp(testing::PourDemo(), FitOptions{}).spec().start_rest, 0.0);
  EXPECT_EQ(
      FitDiscreteDmp(SegmentDemo(SegmentPourWaypoints(0.05), 4.05), FitOptions{}).spec().start_rest,
      0.0);
}

TEST(DmpGoal, KeepsStillThroughTheDemonstratedRest) {
  for (const PoseTrajectory& demo : {RestDemo(), RestAndTremorDemo()}) {
    const DmpPolicy policy = FitDiscreteDmp(demo, FitOptions{});
    // towards the demonstrated goal and towards displaced ones: the goal waits for the motion
    for (const Pose& X_goal : Goals(policy)) {
      const DmpRollout rollout = RunDefault(policy, policy.start_pose(), X_goal);
      ExpectStillUntil(rollout, kRest, "rest");
      // exactly: nothing evolves before the motion starts
      EXPECT_EQ(rollout.trajectory.poses()[100].matrix(), rollout.X_WE_start.matrix());
    }
    // from a new start to the goal moved with it
    const Pose X_start =
        ApplyOffset(policy.start_pose(), MakePose({-0.2, 0.1, 0.05}, AxisAngle(1.0, {0, 1, 1})));
    ExpectStillUntil(RunDefault(policy, X_start, DefaultGoal(policy, X_start)), kRest, "new start");
  }
}

TEST(DmpGoal, TheRestScalesWithTheDuration) {
  const DmpPolicy policy = FitDiscreteDmp(RestDemo(), FitOptions{});
  const Pose X_goal =
      ApplyOffset(policy.goal_pose(), MakePose({0.1, 0.05, 0}, AxisAngle(0.3, {0, 0, 1})));
  GenerateOptions normal, slow;
  normal.rate = 100;
  slow.duration = 2 * policy.spec().tau;
  slow.rate = 50;  // the same phases
  const DmpRollout a = GenerateRollout(policy, policy.start_pose(), X_goal, normal);
  const DmpRollout b = GenerateRollout(policy, policy.start_pose(), X_goal, slow);
  EXPECT_DOUBLE_EQ(b.start_rest, 2 * a.start_rest);
  EXPECT_DOUBLE_EQ(a.tau + a.start_rest, policy.spec().tau);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_LT(PositionError(a.trajectory.poses()[i], b.trajectory.poses()[i]), 1e-6) << i;
    EXPECT_LT(AngleError(a.trajectory.poses()[i], b.trajectory.poses()[i]), 1e-6) << i;
  }
  ExpectStillUntil(b, 2 * kRest, "slow");
  ExpectEndsAtTheGoal(b, X_goal, "slow");
}

TEST(DmpGoal, AGoalChangedDuringTheRestActsWhenTheMotionStarts) {
  const DmpPolicy policy = FitDiscreteDmp(RestDemo(), FitOptions{});
  const Pose X_new =
      ApplyOffset(policy.goal_pose(), MakePose({0, 0.1, 0}, AxisAngle(30 * kDeg, {0, 0, 1})));
  GenerateOptions options;
  options.goal_changes.push_back({0.4, X_new});
  const DmpRollout rollout =
      GenerateRollout(policy, policy.start_pose(), policy.goal_pose(), options);
  ASSERT_TRUE(rollout.ok()) << rollout.message;
  ExpectStillUntil(rollout, kRest, "goal change");
  ExpectEndsAtTheGoal(rollout, X_new, "goal change");
}

TEST(DmpGoal, ADemonstrationThatEndsMovingEndsAtTheGoal) {
  struct Case {
    const char* name;
    PoseTrajectory demo;
    double max_angle_rms;  // of the reproduction
  };
  // bringing the cut-off to rest at its last pose departs from the demonstration near the end
  const std::vector<Case> cases = {{"tremor", TremorDemo(), 0.5 * kDeg},
                                   {"cut-off", CutOffDemo(), 2.5 * kDeg},
                                   {"rest and tremor", RestAndTremorDemo(), 0.5 * kDeg}};
  for (const Case& c : cases) {
    const DmpPolicy policy = FitDiscreteDmp(c.demo, FitOptions{});
    ExpectReproduces(policy, c.demo, 1e-3, c.max_angle_rms, c.name);
    const std::vector<Pose> goals = Goals(policy);
    for (size_t i = 0; i < goals.size(); ++i) {
      ExpectEndsAtTheGoal(RunDefault(policy, policy.start_pose(), goals[i]), goals[i],
                          std::string(c.name) + " goal " + std::to_string(i));
    }
    // the demonstrated goal from a new start, and at another speed
    const Pose X_start =
        ApplyOffset(policy.start_pose(), MakePose({0.1, -0.2, 0.05}, AxisAngle(0.8, {1, 0, 1})));
    ExpectEndsAtTheGoal(RunDefault(policy, X_start, DefaultGoal(policy, X_start)),
                        DefaultGoal(policy, X_start), std::string(c.name) + " new start");
    GenerateOptions fast;
    fast.duration = 0.5 * policy.spec().tau;
    ExpectEndsAtTheGoal(GenerateRollout(policy, policy.start_pose(), goals[1], fast), goals[1],
                        std::string(c.name) + " fast");
  }
}

TEST(DmpGoal, HoldsTheGoalAfterTheEnd) {
  // past u = 1 the forcing is zero: only the spring acts, at rest at the goal
  const DmpPolicy policy = FitDiscreteDmp(TremorDemo(), FitOptions{});
  GenerateOptions options;
  options.duration = policy.spec().tau;
  for (int k = 0; k <= 600; ++k) options.output_times.push_back(k * 1.5 * options.duration / 600);
  for (const Pose& X_goal : Goals(policy)) {
    const DmpRollout rollout = GenerateRollout(policy, policy.start_pose(), X_goal, options);
    ASSERT_TRUE(rollout.ok()) << rollout.message;
    for (size_t i = 400; i < rollout.trajectory.size(); ++i) {
      EXPECT_LT(PositionError(rollout.trajectory.poses()[i], X_goal), kMaxGoalPositionError) << i;
      EXPECT_LT(AngleError(rollout.trajectory.poses()[i], X_goal), kMaxGoalAngleError) << i;
    }
  }
  EXPECT_EQ(policy.CalcForcing(std::exp(-1.01 * policy.spec().gains.alpha_x)),
            (Eigen::Matrix<double, 6, 1>::Zero()));
}

// The task demonstrations shipped in scenarios/demos, with the basis counts of
// scenarios/tasks/*.yaml (the shake is a 2 Hz oscillation in one discrete DMP).
TEST(DmpGoal, ShippedDemonstrationsReproduceAndReachTheirGoals) {
  const std::vector<std::pair<std::string, int>> demos = {
      {"pour", 30}, {"shake", 120}, {"handover", 30}};
  for (const auto& [name, num_basis] : demos) {
    const PoseTrajectory demo =
        ReadTrajectoryCsv(std::string(SAGAT_SOURCE_DIR) + "/scenarios/demos/" + name + ".csv");
    FitOptions options;
    options.num_basis = num_basis;
    const DmpPolicy policy = FitDiscreteDmp(demo, options);
    EXPECT_EQ(policy.spec().start_rest, 0.0) << name;  // they move from the first sample
    ExpectReproduces(policy, demo, 1e-3, 0.5 * kDeg, name);
    for (const Pose& X_goal : Goals(policy)) {
      ExpectEndsAtTheGoal(RunDefault(policy, policy.start_pose(), X_goal), X_goal, name);
    }
  }
}

TEST(DmpGoal, FittingIsDeterministic) {
  const PoseTrajectory demo = RestAndTremorDemo();
  EXPECT_TRUE(FitDiscreteDmp(demo, FitOptions{}).spec() ==
              FitDiscreteDmp(demo, FitOptions{}).spec());
}

TEST(DmpGoal, BadRestSettingsAreRejected) {
  FitOptions options;
  options.min_rest = -1;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("min_rest = -1 must be >= 0"), std::string::npos) << error;
  options = FitOptions{};
  options.rest_angle_tolerance = std::nan("");
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("rest_angle_tolerance = nan must be >= 0"), std::string::npos) << error;
  DmpPolicySpec spec = FitDiscreteDmp(RestDemo(), FitOptions{}).spec();
  spec.start_rest = spec.tau;
  try {
    DmpPolicy policy(spec);
    FAIL() << "a rest as long as the demonstration was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'parameters.start_rest'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sagat::dmp
