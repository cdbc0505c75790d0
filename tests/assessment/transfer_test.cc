#include "sagat/assessment/transfer.h"

#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "tests/assessment/test_outcomes.h"

namespace sagat::assessment {
namespace {

using testing::MakeEntry;
using testing::PourTrack;

scenarios::GraspCandidate Candidate(const std::string& id) {
  scenarios::GraspCandidate c;
  c.id = id;
  return c;
}

// A crafted forward simulation: each candidate id maps to a pour track; counts its calls.
struct CraftedSimulator {
  std::map<std::string, std::pair<double, double>> tracks;  // id → (shift, tilt)
  std::vector<std::string> calls;

  ForwardSimulator Callback(const OutcomeParams& params) {
    return [this, params](const scenarios::GraspCandidate& c) {
      calls.push_back(c.id);
      const auto it = tracks.find(c.id);
      if (it == tracks.end()) return Outcome{};  // e.g. a rollout with no task frame
      return CalcOutcome(PourTrack(it->second.first, it->second.second), params);
    };
  }
};

const std::vector<scenarios::GraspCandidate> kOrdered = {Candidate("spill"), Candidate("good"),
                                                         Candidate("better"), Candidate("lost")};

CraftedSimulator Simulator() {
  CraftedSimulator s;
  s.tracks = {{"spill", {-80, -1.4}}, {"good", {75, 1.1}}, {"better", {66, 1.05}}};
  return s;
}

TEST(OneShotTransfer, StopsAtTheFirstAcceptedCandidate) {
  const TaskAffordance entry = MakeEntry();
  CraftedSimulator sim = Simulator();
  const double c_good =
      ScoreOutcome(entry, sim.Callback(entry.outcome_params)(Candidate("good"))).confidence;
  const double c_spill =
      ScoreOutcome(entry, sim.Callback(entry.outcome_params)(Candidate("spill"))).confidence;
  ASSERT_GT(c_good, c_spill);
  sim.calls.clear();
  const double delta = 0.5 * (c_good + c_spill);
  const TransferResult r =
      RunOneShotTransfer(kOrdered, sim.Callback(entry.outcome_params), entry, delta);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.choice().grasp.id, "good");
  EXPECT_EQ(r.num_rollouts, 2);
  EXPECT_EQ(sim.calls, (std::vector<std::string>{"spill", "good"}));
  ASSERT_EQ(r.evaluated.size(), 2u);
  EXPECT_FALSE(r.evaluated[0].accepted);
  EXPECT_EQ(r.evaluated[0].confidence.kl.size(), entry.successes.size());
  EXPECT_EQ(r.choice().confidence.confidence, c_good);
  EXPECT_EQ(r.delta, delta);
}

TEST(OneShotTransfer, ReturnsNoneWhenNoCandidatePasses) {
  const TaskAffordance entry = MakeEntry();
  CraftedSimulator sim = Simulator();
  const TransferResult r =
      RunOneShotTransfer(kOrdered, sim.Callback(entry.outcome_params), entry, 1e12);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.chosen, -1);
  EXPECT_EQ(r.num_rollouts, 4);
  EXPECT_EQ(r.evaluated.size(), 4u);
  EXPECT_EQ(r.evaluated[3].confidence.confidence, 0.0);  // "lost" had no outcome
  const TransferResult empty =
      RunOneShotTransfer({}, sim.Callback(entry.outcome_params), entry, 1.0);
  EXPECT_FALSE(empty.found);
  EXPECT_EQ(empty.num_rollouts, 0);
}

TEST(ExhaustiveTransfer, SimulatesEveryCandidateAndTakesTheArgMax) {
  const TaskAffordance entry = MakeEntry();
  CraftedSimulator sim = Simulator();
  const TransferResult r =
      RunExhaustiveTransfer(kOrdered, sim.Callback(entry.outcome_params), entry, 0.0);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.num_rollouts, 4);
  EXPECT_EQ(sim.calls.size(), 4u);
  EXPECT_EQ(r.choice().grasp.id, "better");
  for (const CandidateAssessment& a : r.evaluated)
    EXPECT_LE(a.confidence.confidence, r.choice().confidence.confidence);
  EXPECT_FALSE(r.evaluated[3].accepted);  // C = 0 never passes δ = 0
}

TEST(SelectBest, BreaksTiesByOrderAndRespectsDelta) {
  std::vector<CandidateAssessment> a(3);
  for (int i = 0; i < 3; ++i) {
    a[i].order = i;
    a[i].grasp.id = "c" + std::to_string(i);
  }
  a[0].confidence.confidence = 2.0;
  a[1].confidence.confidence = 5.0;
  a[2].confidence.confidence = 5.0;
  const TransferResult r = SelectBest(a, 1.0);
  EXPECT_EQ(r.choice().grasp.id, "c1");
  EXPECT_TRUE(r.evaluated[0].accepted);
  EXPECT_FALSE(SelectBest(a, 5.0).found);  // C > δ is strict
}

TEST(SelectBest, ParallelScoringGivesTheSerialResultBitForBit) {
  const TaskAffordance entry = MakeEntry();
  CraftedSimulator serial_sim = Simulator();
  const TransferResult serial =
      RunExhaustiveTransfer(kOrdered, serial_sim.Callback(entry.outcome_params), entry, 0.0);
  // two threads, each scoring every other candidate, then one reduction in the given order
  std::vector<CandidateAssessment> assessments(kOrdered.size());
  auto work = [&](size_t first) {
    CraftedSimulator sim = Simulator();
    const ForwardSimulator simulate = sim.Callback(entry.outcome_params);
    for (size_t i = first; i < kOrdered.size(); i += 2) {
      assessments[i].order = static_cast<int>(i);
      assessments[i].grasp = kOrdered[i];
      assessments[i].confidence = ScoreOutcome(entry, simulate(kOrdered[i]));
    }
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  const TransferResult parallel = SelectBest(assessments, 0.0);
  ASSERT_EQ(parallel.evaluated.size(), serial.evaluated.size());
  EXPECT_EQ(parallel.chosen, serial.chosen);
  for (size_t i = 0; i < serial.evaluated.size(); ++i) {
    EXPECT_EQ(parallel.evaluated[i].confidence.confidence,
              serial.evaluated[i].confidence.confidence);
    EXPECT_EQ(parallel.evaluated[i].confidence.kl, serial.evaluated[i].confidence.kl);
    EXPECT_EQ(parallel.evaluated[i].accepted, serial.evaluated[i].accepted);
  }
}

TEST(ArgMaxTransfer, TakesTheBestTriedWhereAlgorithmOneTakesTheFirstAboveDelta) {
  const TaskAffordance entry = MakeEntry();
  CraftedSimulator sim = Simulator();
  const auto simulate = sim.Callback(entry.outcome_params);
  const double c_spill = ScoreOutcome(entry, simulate(Candidate("spill"))).confidence;
  const double c_good = ScoreOutcome(entry, simulate(Candidate("good"))).confidence;
  const double c_better = ScoreOutcome(entry, simulate(Candidate("better"))).confidence;
  ASSERT_GT(c_better, c_good);
  ASSERT_GT(c_good, c_spill);
  const double delta = 0.5 * (c_good + c_spill);
  // the paper: "good" is the first above δ in this order; the variant: "better"
  sim.calls.clear();
  const TransferResult first = RunOneShotTransfer(kOrdered, simulate, entry, delta);
  const TransferResult best = RunArgMaxTransfer(kOrdered, simulate, entry, delta);
  ASSERT_TRUE(first.found);
  ASSERT_TRUE(best.found);
  EXPECT_EQ(first.choice().grasp.id, "good");
  EXPECT_EQ(best.choice().grasp.id, "better");
  EXPECT_TRUE(best.choice().accepted);
  EXPECT_EQ(best.num_rollouts, 4);
  // over stored assessments the two rules agree with the simulating ones
  std::vector<CandidateAssessment> stored;
  for (size_t i = 0; i < kOrdered.size(); ++i)
    stored.push_back(
        {static_cast<int>(i), kOrdered[i], ScoreOutcome(entry, simulate(kOrdered[i])), false});
  EXPECT_EQ(SelectFirstAboveDelta(stored, delta).choice().grasp.id, "good");
  EXPECT_EQ(SelectFirstAboveDelta(stored, delta).num_rollouts, 2);
  EXPECT_EQ(SelectArgMax(stored, delta).choice().grasp.id, "better");
}

TEST(ArgMaxTransfer, ChoosesTheBestEvenBelowDeltaButNeverAnEmptyOutcome) {
  std::vector<CandidateAssessment> a(3);
  for (int i = 0; i < 3; ++i) {
    a[i].order = i;
    a[i].grasp.id = "c" + std::to_string(i);
  }
  a[0].confidence.confidence = 0.2;
  a[1].confidence.confidence = 0.4;
  a[2].confidence.confidence = 0.4;
  const TransferResult r = SelectArgMax(a, 0.9);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.choice().grasp.id, "c1");  // ties: the earlier order
  EXPECT_FALSE(r.choice().accepted);     // below δ, and said so
  for (auto& x : a) x.confidence.confidence = 0;
  EXPECT_FALSE(SelectArgMax(a, 0.9).found);  // C = 0: no outcome to choose by
}

TEST(Transfer, AnOutcomeOfOtherParametersOrNoSimulatorIsAnInputError) {
  const TaskAffordance entry = MakeEntry();
  OutcomeParams other;
  other.kind = OutcomeKind::kOccupancy;
  EXPECT_THROW(ScoreOutcome(entry, CalcOutcome(PourTrack(60, 1.0), other)), InputError);
  EXPECT_THROW(RunOneShotTransfer(kOrdered, ForwardSimulator{}, entry, 1.0), InputError);
}

}  // namespace
}  // namespace sagat::assessment
