// Injected faults drive the real failure paths: the stability check, CVODE's step limit and
// the deadline. The batch tests rely on these to check fault isolation.
#include <gtest/gtest.h>

#include "common/error.h"
#include "scenarios/grasp.h"
#include "scenarios/policy_rollout.h"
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
  EXPECT_FALSE(run.policy_ok);
  EXPECT_FALSE(run.policy_message.empty());
  EXPECT_TRUE(run.record.frames.empty());
  EXPECT_FALSE(run.success.success);
}

TEST(InjectedFault, NamesParse) {
  EXPECT_EQ(ParseInjectedFault("unstable"), InjectedFault::kUnstable);
  EXPECT_EQ(ParseInjectedFault("integrator"), InjectedFault::kIntegratorFailure);
  EXPECT_EQ(ParseInjectedFault("timeout"), InjectedFault::kTimeout);
  EXPECT_NE(test::ErrorOf([] { ParseInjectedFault("crash"); }).find("'crash'"), std::string::npos);
}

}  // namespace
}  // namespace sagat::scenarios
