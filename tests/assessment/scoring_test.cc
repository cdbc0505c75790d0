// The shipped library against held-out candidates of the training mug, with real rollouts.
#include "sagat/assessment/scoring.h"

#include <gtest/gtest.h>

#include "sagat/assessment/library.h"
#include "sagat/assessment/threshold.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/catalogue.h"

namespace sagat::assessment {
namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

struct Shared {
  Library library = LoadLibrary(kScenarios + "libraries/blue_mug.json");
  std::shared_ptr<const scenarios::ObjectModel> mug =
      scenarios::LoadObject(kScenarios + "objects/blue_mug.yaml");
};
const Shared& Get() {
  static const Shared* shared = new Shared();
  return *shared;
}

std::vector<scenarios::GraspCandidate> HeldOut(const scenarios::TaskSpec& task, int n) {
  scenarios::CandidateOptions options;
  options.num_candidates = n;
  // the library was learnt from seed 1: seed 2 gives other candidates
  return scenarios::SampleAntipodalCandidates(*Get().mug, task, options, 2);
}

TEST(Scoring, PourConfidenceSeparatesSuccessFromFailureOnHeldOutCandidates) {
  const scenarios::TaskSpec task = scenarios::ResolveTask("pour", kScenarios + "tasks");
  const TaskAffordance& entry = Get().library.task("pour");
  const auto candidates = HeldOut(task, 24);
  const auto evaluations =
      ScoreCandidates(*Get().mug, task, *entry.policy, &entry, candidates, 1, 2);
  std::vector<double> confidence;
  std::vector<bool> success;
  for (const auto& e : evaluations) {
    ASSERT_NE(e.status(), scenarios::RolloutStatus::kInvalidInput) << e.run.record.message;
    ASSERT_NE(e.status(), scenarios::RolloutStatus::kInvalidCandidate) << e.run.record.message;
    confidence.push_back(e.confidence.confidence);
    success.push_back(e.run.success.success);
  }
  const int successes = static_cast<int>(std::count(success.begin(), success.end(), true));
  ASSERT_GT(successes, 0);
  ASSERT_LT(successes, static_cast<int>(success.size()));
  const double auc = CalcRocAuc(confidence, success);
  RecordProperty("pour_heldout_auc", std::to_string(auc));
  EXPECT_GE(auc, 0.9);
}

// With the object-frame policy the flipped handle pinch pours as the taught one does (the mug
// follows the demonstration whatever the grasp): both succeed, and self-assessment accepts both.
// A grasp the Panda cannot execute (the ashtray's wrist-limited rim pinch is in
// tests/scenarios/task_motion_test.cc) scores C = 0.
TEST(Scoring, TaughtAndFlippedHandlePinchesBothPourAndAreAccepted) {
  const scenarios::TaskSpec task = scenarios::ResolveTask("pour", kScenarios + "tasks");
  const TaskAffordance& entry = Get().library.task("pour");
  const std::vector<scenarios::GraspCandidate> pair = {
      scenarios::LoadGraspFile(kScenarios + "grasps/blue_mug_handle.yaml"),
      scenarios::LoadGraspFile(kScenarios + "grasps/blue_mug_handle_flipped.yaml")};
  const auto e = ScoreCandidates(*Get().mug, task, *entry.policy, &entry, pair, 5, 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(e[i].run.success.success) << pair[i].id;
    EXPECT_TRUE(e[i].accepted) << pair[i].id;
    EXPECT_GT(e[i].confidence.confidence, entry.threshold.delta) << pair[i].id;
  }
}

// The shipped shake entry sees a slip in the physics: the taught handle pinch shakes the mug
// cleanly at the task's pad friction (0.8) and slips in the hand at 0.3 (about 19 mm against
// the 10 mm limit), the same grasp and scene; the camera's view of the slip costs confidence.
TEST(Scoring, AShakeThatSlipsInTheHandScoresBelowTheSameGraspHeldFirmly) {
  const scenarios::TaskSpec task = scenarios::ResolveTask("shake", kScenarios + "tasks");
  const TaskAffordance& entry = Get().library.task("shake");
  const std::vector<scenarios::GraspCandidate> grasp = {
      scenarios::LoadGraspFile(kScenarios + "grasps/blue_mug_handle.yaml")};
  scenarios::TaskSpec slippery = task;
  slippery.gripper.friction = 0.3;
  const auto firm = ScoreCandidates(*Get().mug, task, *entry.policy, &entry, grasp, 3, 1);
  const auto slipping = ScoreCandidates(*Get().mug, slippery, *entry.policy, &entry, grasp, 3, 1);
  ASSERT_EQ(firm[0].status(), scenarios::RolloutStatus::kOk) << firm[0].run.record.message;
  ASSERT_EQ(slipping[0].status(), scenarios::RolloutStatus::kOk);
  EXPECT_TRUE(firm[0].run.success.success);
  ASSERT_FALSE(slipping[0].run.success.success);
  EXPECT_NE(slipping[0].run.success.reasons.at(0).find("moved in the hand"), std::string::npos)
      << slipping[0].run.success.reasons.at(0);
  const double c_firm = firm[0].confidence.confidence;
  const double c_slip = slipping[0].confidence.confidence;
  RecordProperty("shake_firm_confidence", std::to_string(c_firm));
  RecordProperty("shake_slip_confidence", std::to_string(c_slip));
  EXPECT_TRUE(firm[0].accepted) << "C = " << c_firm << ", delta = " << entry.threshold.delta;
  EXPECT_FALSE(slipping[0].accepted) << "C = " << c_slip << ", delta = " << entry.threshold.delta;
  EXPECT_LT(c_slip, 0.5 * c_firm);
}

TEST(Scoring, ResultsDoNotDependOnTheThreadCount) {
  scenarios::TaskSpec task = scenarios::ResolveTask("pour", kScenarios + "tasks");
  task.particles = 60;
  const TaskAffordance& entry = Get().library.task("pour");
  const auto candidates = HeldOut(task, 3);
  const auto one = ScoreCandidates(*Get().mug, task, *entry.policy, &entry, candidates, 9, 1);
  const auto two = ScoreCandidates(*Get().mug, task, *entry.policy, &entry, candidates, 9, 2);
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(EvaluationToJson(one[i], false), EvaluationToJson(two[i], false));
  }
}

}  // namespace
}  // namespace sagat::assessment
