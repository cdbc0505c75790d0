#include "sagat/assessment/outcome.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "tests/assessment/test_outcomes.h"

namespace sagat::assessment {
namespace {

using testing::MakeTrack;
using testing::PourTrack;
using testing::State;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

rendering::ActionRegionState Hidden() { return rendering::ActionRegionState{}; }

TEST(SmoothDistribution, IsTheDocumentedAdditiveRule) {
  Eigen::VectorXd alpha(4);
  alpha << 0.5, 0.5, 0.0, 0.0;
  const double eps = 1e-3;
  const Eigen::VectorXd s = SmoothDistribution(alpha, eps);
  EXPECT_NEAR(s.sum(), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(s[0], (0.5 + eps) / (1 + 4 * eps));
  EXPECT_DOUBLE_EQ(s[2], eps / (1 + 4 * eps));
  EXPECT_GT(s.minCoeff(), 0);
}

TEST(SmoothDistribution, RefusesANonPositiveEpsilonOrANegativeMass) {
  Eigen::VectorXd alpha(2);
  alpha << 1.0, 0.0;
  EXPECT_THROW(SmoothDistribution(alpha, 0.0), InputError);
  alpha << 1.5, -0.5;
  EXPECT_THROW(SmoothDistribution(alpha, 1e-3), InputError);
}

TEST(Outcome, BothKindsAreSmoothedDistributionsOfTheDocumentedSize) {
  for (const OutcomeKind kind : {OutcomeKind::kOccupancy, OutcomeKind::kStateHistogram}) {
    OutcomeParams p;
    p.kind = kind;
    const Outcome o = CalcOutcome(PourTrack(60, 1.0), p);
    ASSERT_EQ(o.distribution.size(), p.num_bins()) << OutcomeKindName(kind);
    EXPECT_NEAR(o.distribution.sum(), 1.0, 1e-12);
    EXPECT_GE(o.distribution.minCoeff(), p.epsilon / (1 + p.num_bins() * p.epsilon) * (1 - 1e-12));
    EXPECT_EQ(o.states.rows(), 120);
    EXPECT_EQ(o.states.cols(), kStateDimension);
  }
  OutcomeParams p;
  EXPECT_EQ(p.num_bins(), 8 * (8 + 8 + 8 + 8 + 1));
  p.kind = OutcomeKind::kOccupancy;
  EXPECT_EQ(p.num_bins(), 8 * 6 * 8);
}

TEST(Outcome, OccupancyPoolsCellsAndWeighsTimeBinsByCoverage) {
  OutcomeParams p;
  p.kind = OutcomeKind::kOccupancy;
  p.time_bins = 2;
  p.epsilon = 1e-12;
  // two frames: τ = 0 covers one full 12 × 16 cell; τ = 1 covers two full cells of one block
  ActionRegionTrack track;
  track.tau = {0.0, 1.0};
  track.states = {State(10, 10, 0, 0.01), State(10, 10, 0, 0.02)};
  std::vector<float> a(192, 0.0f), b(192, 0.0f);
  a[0] = 1.0f;
  b[0] = 1.0f;
  b[1] = 1.0f;  // same 2 × 2 block (pooled cell 0)
  track.occupancy = {a, b};
  const Outcome o = CalcOutcome(track, p);
  // raw pooled coverage: bin 0 cell 0 = 1/4, bin 1 cell 0 = 2/4; normalised 1/3 and 2/3
  EXPECT_NEAR(o.distribution[0], 1.0 / 3, 1e-9);
  EXPECT_NEAR(o.distribution[48], 2.0 / 3, 1e-9);
}

TEST(Outcome, HistogramsSendHiddenFramesAndEmptyTimeBinsToTheNotVisibleBin) {
  OutcomeParams p;
  p.time_bins = 2;
  p.epsilon = 1e-12;
  const int per_bin = p.num_bins() / 2;
  // first half visible at the image centre, second half hidden
  const Outcome o = CalcOutcome(
      MakeTrack(10, [](double tau) { return tau < 0.5 ? State(160, 120, 0, 0.01) : Hidden(); }), p);
  EXPECT_NEAR(o.distribution.segment(0, per_bin).sum(), 0.5, 1e-9);
  EXPECT_NEAR(o.distribution[per_bin - 1], 0.0, 1e-9);
  EXPECT_NEAR(o.distribution[2 * per_bin - 1], 0.5, 1e-9);
  // the centre falls in u bin 4 and v bin 4 of 8, each with ¼ of the frame's mass
  EXPECT_NEAR(o.distribution[4], 0.5 * 0.25, 1e-9);
  EXPECT_NEAR(o.distribution[8 + 4], 0.5 * 0.25, 1e-9);
  // a track that stops at τ = 0.4 leaves the second time bin entirely "not visible"
  ActionRegionTrack early = MakeTrack(5, [](double) { return State(160, 120, 0, 0.01); });
  for (double& tau : early.tau) tau *= 0.4;
  const Outcome e = CalcOutcome(early, p);
  EXPECT_NEAR(e.distribution[2 * per_bin - 1], 0.5, 1e-9);
}

TEST(Outcome, HiddenFramesGetTheDocumentedStateVector) {
  const Outcome o = CalcOutcome(MakeTrack(3, [](double) { return Hidden(); }), OutcomeParams{});
  ASSERT_EQ(o.states.rows(), 3);
  EXPECT_EQ(o.states(1, 0), 0.5);
  EXPECT_EQ(o.states(1, 1), -1.0);
  EXPECT_EQ(o.states(1, 2), -1.0);
  // a "visible" state with a NaN centroid counts as hidden too
  rendering::ActionRegionState odd = State(kNaN, kNaN, 0, 0.01);
  const Outcome n = CalcOutcome(MakeTrack(2, [&](double) { return odd; }), OutcomeParams{});
  EXPECT_TRUE(n.states.allFinite());
}

TEST(Outcome, AnEmptyTrackGivesAnEmptyOutcome) {
  const Outcome o = CalcOutcome(ActionRegionTrack{}, OutcomeParams{});
  EXPECT_TRUE(o.empty());
}

TEST(Outcome, SameTrackGivesBitIdenticalOutcomes) {
  for (const OutcomeKind kind : {OutcomeKind::kOccupancy, OutcomeKind::kStateHistogram}) {
    OutcomeParams p;
    p.kind = kind;
    EXPECT_TRUE(CalcOutcome(PourTrack(60, 1.0), p) == CalcOutcome(PourTrack(60, 1.0), p));
  }
}

TEST(Outcome, BadParametersAndTracksAreInputErrors) {
  OutcomeParams p;
  p.occupancy_rows = 5;
  try {
    CalcOutcome(PourTrack(60, 1.0), p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("occupancy_rows"), std::string::npos) << e.what();
  }
  p = OutcomeParams{};
  p.epsilon = 0;
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("epsilon"), std::string::npos);
  ActionRegionTrack bad = PourTrack(60, 1.0);
  bad.tau[3] = 1.5;
  EXPECT_THROW(CalcOutcome(bad, OutcomeParams{}), InputError);
  bad = PourTrack(60, 1.0);
  bad.occupancy.pop_back();
  OutcomeParams occupancy;
  occupancy.kind = OutcomeKind::kOccupancy;
  EXPECT_THROW(CalcOutcome(bad, occupancy), InputError);
  EXPECT_THROW(ParseOutcomeKind("pixels"), InputError);
}

TEST(Outcome, ARecordWithoutCameraIsAnInputError) {
  scenarios::RolloutRecord record;
  record.grasp.id = "g";
  try {
    ExtractTrack(record);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no camera"), std::string::npos) << e.what();
  }
}

TEST(Outcome, ExtractTrackKeepsTaskAndHoldFramesWithNormalisedTime) {
  scenarios::RolloutRecord record;
  record.has_camera = true;
  record.task_start_time = 1.0;
  record.trajectory_duration = 3.5;
  record.task.hold_time = 0.5;
  const scenarios::Phase phases[] = {scenarios::Phase::kSettle, scenarios::Phase::kClose,
                                     scenarios::Phase::kTask, scenarios::Phase::kTask,
                                     scenarios::Phase::kHold};
  const double times[] = {0.2, 0.8, 1.0, 3.0, 5.0};
  for (int i = 0; i < 5; ++i) {
    scenarios::RolloutFrame f;
    f.phase = phases[i];
    f.t = times[i];
    record.frames.push_back(f);
    record.action_region.push_back(State(100, 100, 0, 0.01));
    record.action_region_occupancy.push_back(std::vector<float>(192, 0.0f));
  }
  const ActionRegionTrack track = ExtractTrack(record);
  ASSERT_EQ(track.tau.size(), 3u);
  EXPECT_DOUBLE_EQ(track.tau[0], 0.0);
  EXPECT_DOUBLE_EQ(track.tau[1], 0.5);
  EXPECT_DOUBLE_EQ(track.tau[2], 1.0);
}

}  // namespace
}  // namespace sagat::assessment
