// Injected faults drive the real failure paths: the stability check, CVODE's step limit, the
// deadline and an exception out of the rollout. The batch tests rely on these to check fault
// isolation. Also the one status type every failure of a candidate is.
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/policy_rollout.h"
#include "tests/test_util.h"

namespace sagat::scenarios {
namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

struct PourScene {
  std::shared_ptr<const ObjectModel> mug = LoadObject(kScenarios + "objects/blue_mug.yaml");
  TaskSpec task = LoadTaskSpec(kScenarios + "tasks/pour.yaml");
  dmp::DmpPolicy policy = FitTaskPolicy(task);
  GraspCandidate grasp = LoadGraspFile(kScenarios + "grasps/blue_mug_handle.yaml");
  PourScene() { task.particles = 20; }
};

TaskRun RunWithFault(const PourScene& s, InjectedFault fault) {
  RolloutOptions options;
  options.fault = fault;
  return RunTask(*s.mug, s.task, s.policy, s.grasp, 3, options);
}

TEST(InjectedFault, UnstableIsCaughtByTheStabilityCheck) {
  const PourScene s;
  const TaskRun run = RunWithFault(s, InjectedFault::kUnstable);
  EXPECT_EQ(run.record.status, RolloutStatus::kSimUnstable);
  EXPECT_NE(run.record.message.find("object exceeded the speed"), std::string::npos)
      << run.record.message;
  EXPECT_FALSE(run.success.success);
}

TEST(InjectedFault, TimeoutStopsAtTheFirstFrameAfterTheSettle) {
  const PourScene s;
  const TaskRun run = RunWithFault(s, InjectedFault::kTimeout);
  EXPECT_EQ(run.record.status, RolloutStatus::kTimedOut);
  EXPECT_STREQ(StatusName(run.record.status), "timed_out");
  // the settle (shared by a scene's candidates) runs to its end; the candidate's own steps stop
  // at their first frame
  ASSERT_FALSE(run.record.frames.empty());
  EXPECT_EQ(run.record.frames.back().phase, Phase::kSettle);
  EXPECT_EQ(run.record.frames.size(), SettleScene(*s.mug, s.task, 1)->frames.size());
  EXPECT_FALSE(run.success.success);
}

TEST(InjectedFault, IntegratorFailureIsAPolicyFailure) {
  const PourScene s;
  const TaskRun run = RunWithFault(s, InjectedFault::kIntegratorFailure);
  EXPECT_EQ(run.record.status, RolloutStatus::kIntegratorFailed);
  EXPECT_FALSE(run.record.message.empty());
  EXPECT_TRUE(run.record.frames.empty());
  EXPECT_FALSE(run.success.success);
  ASSERT_EQ(run.success.reasons.size(), 1u);
  EXPECT_EQ(run.success.reasons[0].rfind("status integrator_failed (", 0), 0u)
      << run.success.reasons[0];
}

TEST(InjectedFault, ExceptionLeavesTheRolloutAsARuntimeError) {
  const PourScene s;
  try {
    RunWithFault(s, InjectedFault::kException);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "injected exception");
  }
}

TEST(InjectedFault, NamesParse) {
  for (const InjectedFault f :
       {InjectedFault::kNone, InjectedFault::kUnstable, InjectedFault::kIntegratorFailure,
        InjectedFault::kTimeout, InjectedFault::kException}) {
    EXPECT_EQ(ParseInjectedFault(InjectedFaultName(f)), f) << InjectedFaultName(f);
  }
  EXPECT_EQ(ParseInjectedFault("integrator"), InjectedFault::kIntegratorFailure);
  const std::string error =
      test::ErrorOf([] { ParseInjectedFault("crash", "jobs.jsonl", "line 3: faults.g1"); });
  EXPECT_NE(error.find("jobs.jsonl: field 'line 3: faults.g1': "), std::string::npos) << error;
  EXPECT_NE(error.find("'crash'"), std::string::npos) << error;
}

TEST(RolloutStatus, EveryNameParsesBackAndTheFailuresAreTheSimulationsOwn) {
  const std::vector<std::pair<RolloutStatus, bool>> statuses = {
      {RolloutStatus::kOk, false},
      {RolloutStatus::kGraspMissed, false},
      {RolloutStatus::kObjectDropped, false},
      {RolloutStatus::kSimUnstable, true},
      {RolloutStatus::kTimedOut, true},
      {RolloutStatus::kUnreachable, false},
      {RolloutStatus::kIntegratorFailed, true},
      {RolloutStatus::kInvalidCandidate, true},
      {RolloutStatus::kInvalidInput, true},
      {RolloutStatus::kError, true}};
  std::set<std::string> names;
  for (const auto& [status, failure] : statuses) {
    RolloutStatus parsed = RolloutStatus::kOk;
    ASSERT_TRUE(ParseStatus(StatusName(status), &parsed)) << StatusName(status);
    EXPECT_EQ(parsed, status);
    EXPECT_EQ(IsFailure(status), failure) << StatusName(status);
    names.insert(StatusName(status));
  }
  EXPECT_EQ(names.size(), statuses.size());
  // the batch pool's error results carry this name (batch/pool.h cannot include it)
  EXPECT_STREQ(StatusName(RolloutStatus::kError), "error");
  RolloutStatus untouched = RolloutStatus::kTimedOut;
  EXPECT_FALSE(ParseStatus("crashed", &untouched));
  EXPECT_EQ(untouched, RolloutStatus::kTimedOut);
}

// One rule for "too wide": the sampler refuses such a pose, and the rollout records it as an
// invalid candidate without simulating (no exception).
TEST(RolloutStatus, AGraspTooWideForTheGripperIsAnInvalidCandidate) {
  const PourScene s;
  const double max = s.task.gripper.max_opening;
  EXPECT_TRUE(FitsGripper(0, s.task.gripper));
  EXPECT_EQ(CalcOpening(0, s.task.gripper), max);
  EXPECT_TRUE(FitsGripper(max, s.task.gripper));
  EXPECT_FALSE(FitsGripper(max + 1e-6, s.task.gripper));
  GraspCandidate wide = s.grasp;
  wide.id = "wide";
  wide.width = max + 0.01;
  EXPECT_EQ(EvaluateGrasp(*s.mug, s.task, wide.X_OG, wide.width).check, CandidateCheck::kTooWide);
  const TaskRun run = RunTask(*s.mug, s.task, s.policy, wide, 3);
  EXPECT_EQ(run.record.status, RolloutStatus::kInvalidCandidate);
  EXPECT_TRUE(run.record.frames.empty());
  EXPECT_NE(run.record.message.find("grasp wide opens"), std::string::npos) << run.record.message;
  EXPECT_FALSE(run.success.success);
}

}  // namespace
}  // namespace sagat::scenarios
