#include "sagat/assessment/learning.h"

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "tests/assessment/test_outcomes.h"

namespace sagat::assessment {
namespace {

using testing::PourTrack;

LearningInputs Inputs() {
  LearningInputs inputs("pour", testing::PourPolicy());
  inputs.training_region.X_OB.translation() << 0.07, 0, 0.0475;
  inputs.training_region.half_size << 0.005, 0.01, 0.015;
  inputs.training_object = {"blue_mug", "scenarios/objects/blue_mug.yaml"};
  return inputs;
}

// Six pours that vary a little (successes) and three that go elsewhere (failures).
std::vector<LabelledReplay> Replays(const OutcomeParams& params) {
  std::vector<LabelledReplay> replays;
  for (int i = 0; i < 9; ++i) {
    LabelledReplay r;
    r.grasp.id = "g" + std::to_string(i);
    r.grasp.X_OG.translation() << 0.07, 0.0, 0.04 + 0.002 * i;
    r.seed = 100 + i;
    r.success = i < 6;
    r.outcome = r.success ? CalcOutcome(PourTrack(60 + 3 * i, 1.0 + 0.02 * i), params)
                          : CalcOutcome(PourTrack(-60 - 10 * i, -1.2), params);
    r.status = scenarios::RolloutStatus::kOk;
    replays.push_back(r);
  }
  return replays;
}

TEST(LeaveOneOut, ASuccessIsNotScoredAgainstItself) {
  const std::vector<LabelledReplay> replays = Replays(OutcomeParams{});
  const std::vector<Confidence> loo = CalcLeaveOneOutConfidences(replays, ConfidenceOptions{});
  ASSERT_EQ(loo.size(), 9u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(loo[i].confidence, 1e9) << i;  // no D = 0 against itself
    EXPECT_EQ(loo[i].kl.size(), 5u);
  }
  for (int i = 6; i < 9; ++i) EXPECT_EQ(loo[i].kl.size(), 6u);
}

TEST(BuildTaskAffordance, KeepsTheSuccessesRanksTheGraspsAndFitsDelta) {
  const std::vector<LabelledReplay> replays = Replays(OutcomeParams{});
  const TaskAffordance e = BuildTaskAffordance(Inputs(), replays);
  EXPECT_EQ(e.task, "pour");
  ASSERT_EQ(e.successes.size(), 6u);
  EXPECT_EQ(e.successes[0].grasp_id, "g0");
  ASSERT_EQ(e.ranked_grasps.size(), 9u);
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(e.ranked_grasps[i].success);
  for (int i = 0; i + 1 < 6; ++i)
    EXPECT_GE(e.ranked_grasps[i].confidence, e.ranked_grasps[i + 1].confidence);
  // R is relative to G*
  const ExperiencedGrasp& g0 =
      *std::find_if(e.ranked_grasps.begin(), e.ranked_grasps.end(),
                    [](const ExperiencedGrasp& g) { return g.id == "g0"; });
  EXPECT_TRUE(g0.X_RG.translation().isApprox(Eigen::Vector3d(0, 0, -0.0075), 1e-12));
  // δ separates the training replays
  EXPECT_EQ(e.threshold.auc, 1.0);
  for (const ReplaySummary& r : e.replays)
    EXPECT_EQ(e.threshold.Accepts(r.confidence), r.success) << r.grasp_id;
  EXPECT_EQ(e.provenance.seeds.size(), 9u);
  // and it can be saved
  Library library;
  library.tasks.emplace("pour", e);
  EXPECT_TRUE(LibraryFromJson(LibraryToJson(library)).tasks.at("pour") == e);
}

TEST(BuildTaskAffordance, IsBitIdenticalOnTheSameInputs) {
  const std::vector<LabelledReplay> replays = Replays(OutcomeParams{});
  Library a, b;
  a.tasks.emplace("pour", BuildTaskAffordance(Inputs(), replays));
  b.tasks.emplace("pour", BuildTaskAffordance(Inputs(), replays));
  EXPECT_EQ(LibraryToJson(a), LibraryToJson(b));
}

TEST(BuildTaskAffordance, NeedsAFailureToFitDelta) {
  std::vector<LabelledReplay> replays = Replays(OutcomeParams{});
  replays.resize(6);
  try {
    BuildTaskAffordance(Inputs(), replays);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot fit δ"), std::string::npos) << e.what();
  }
}

TEST(BuildTaskAffordance, NormalisedConfidenceIsInUnitsOfTheSuccessesSpread) {
  const std::vector<LabelledReplay> replays = Replays(OutcomeParams{});
  LearningInputs inputs = Inputs();
  inputs.normalise_confidence = true;
  const TaskAffordance e = BuildTaskAffordance(inputs, replays);
  const double d_ref = e.confidence_options.reference_divergence;
  EXPECT_EQ(d_ref, CalcReferenceDivergence(replays, ConfidenceOptions{}));
  ASSERT_GT(d_ref, 0);
  // C ∈ (0, 1]; about half the successes sit above ½ (D_ref is their median D)
  int above_half = 0;
  for (const ReplaySummary& r : e.replays) {
    EXPECT_GT(r.confidence, 0);
    EXPECT_LE(r.confidence, 1);
    if (r.success && r.confidence >= 0.5) ++above_half;
  }
  EXPECT_EQ(above_half, 3);
  EXPECT_EQ(e.threshold.auc, 1.0);
  EXPECT_GT(e.threshold.slope, 0);
  // it round-trips through the file
  Library library;
  library.tasks.emplace("pour", e);
  EXPECT_TRUE(LibraryFromJson(LibraryToJson(library)).tasks.at("pour") == e);
}

TEST(BuildTaskAffordance, RefusesFewerThanTheRequiredMembersPerClass) {
  LearningInputs inputs = Inputs();
  inputs.min_per_class = 10;
  try {
    BuildTaskAffordance(inputs, Replays(OutcomeParams{}));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("6 successes and 3 failures with an outcome"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("at least 10 of each"), std::string::npos) << e.what();
  }
}

TEST(BuildTaskAffordance, RefusesOutcomesOfOtherParametersAndRepeatedIds) {
  std::vector<LabelledReplay> replays = Replays(OutcomeParams{});
  OutcomeParams occupancy;
  occupancy.kind = OutcomeKind::kOccupancy;
  replays[2].outcome = CalcOutcome(PourTrack(60, 1.0), occupancy);
  EXPECT_THROW(BuildTaskAffordance(Inputs(), replays), InputError);
  replays = Replays(OutcomeParams{});
  replays[3].grasp.id = "g0";
  EXPECT_THROW(BuildTaskAffordance(Inputs(), replays), InputError);
}

}  // namespace
}  // namespace sagat::assessment
