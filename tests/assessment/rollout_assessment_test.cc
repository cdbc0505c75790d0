// Assessment of real rollouts: the blue mug poured from its handle and from the flipped handle
// grasp (which turns the mug upside down and spills before the pour), seen by the head camera.

#include <map>
#include <memory>

#include <gtest/gtest.h>

#include "sagat/assessment/learning.h"
#include "sagat/assessment/transfer.h"
#include "sagat/common/trajectory.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/scenarios/rollout.h"
#include "tests/assessment/test_outcomes.h"

namespace sagat::assessment {
namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

// Three short rollouts (80 particles), made once: the library's handle pour (seed 11), and the
// candidates' handle and flipped pours (seed 12).
struct Rollouts {
  scenarios::GraspCandidate handle, flipped;
  scenarios::RolloutRecord library_handle, handle_record, flipped_record;

  Rollouts() {
    const auto mug = scenarios::LoadObject(kScenarios + "objects/blue_mug.yaml");
    scenarios::TaskSpec task = scenarios::DefaultPourTask();
    task.particles = 80;
    handle = scenarios::LoadGraspFile(kScenarios + "grasps/blue_mug_handle.yaml");
    flipped = scenarios::LoadGraspFile(kScenarios + "grasps/blue_mug_handle_flipped.yaml");
    const PoseTrajectory pour = ReadTrajectoryCsv(kScenarios + "demos/pour.csv");
    rendering::CameraView view;
    scenarios::RolloutOptions options;
    options.camera_view = &view;
    auto run = [&](const scenarios::GraspCandidate& g, uint64_t seed) {
      return scenarios::RunRollout(*mug, task, g, pour, scenarios::TrajectoryFrame::kWorld, seed,
                                   options);
    };
    library_handle = run(handle, 11);
    handle_record = run(handle, 12);
    flipped_record = run(flipped, 12);
  }
};

const Rollouts& Shared() {
  static const Rollouts* rollouts = new Rollouts();
  return *rollouts;
}

TaskAffordance EntryFrom(const scenarios::RolloutRecord& record, const OutcomeParams& params,
                         const ConfidenceOptions& confidence) {
  TaskAffordance e = testing::MakeEntry();
  e.outcome_params = params;
  e.confidence_options = confidence;
  e.successes = {{record.grasp.id, record.seed, CalcOutcome(record, params)}};
  return e;
}

TEST(RolloutAssessment, TheRolloutsAreWhatTheTestAssumes) {
  const Rollouts& r = Shared();
  ASSERT_TRUE(r.handle_record.has_camera);
  EXPECT_EQ(r.handle_record.status, scenarios::RolloutStatus::kOk);
  EXPECT_EQ(r.flipped_record.status, scenarios::RolloutStatus::kOk);
  const Outcome o = CalcOutcome(r.handle_record, OutcomeParams{});
  EXPECT_GT(o.states.rows(), 60);  // the task and hold frames at 30 Hz
}

TEST(RolloutAssessment, HandlePourIsCloserToTheLibraryThanTheFlippedPour) {
  const Rollouts& r = Shared();
  for (const OutcomeKind kind : {OutcomeKind::kStateHistogram, OutcomeKind::kOccupancy}) {
    OutcomeParams params;
    params.kind = kind;
    const TaskAffordance entry = EntryFrom(r.library_handle, params, ConfidenceOptions{});
    const Confidence handle = ScoreOutcome(entry, CalcOutcome(r.handle_record, params));
    const Confidence flipped = ScoreOutcome(entry, CalcOutcome(r.flipped_record, params));
    EXPECT_GT(handle.confidence, 2 * flipped.confidence)
        << OutcomeKindName(kind) << ": handle C = " << handle.confidence
        << ", flipped C = " << flipped.confidence;
    std::printf("[ measured ] %s: C(handle) = %.4g, C(flipped) = %.4g\n", OutcomeKindName(kind),
                handle.confidence, flipped.confidence);
  }
}

TEST(RolloutAssessment, KnnDivergenceAlsoPrefersTheHandlePour) {
  const Rollouts& r = Shared();
  ConfidenceOptions knn;
  knn.divergence = DivergenceKind::kKnn;
  knn.knn.k = 3;
  const TaskAffordance entry = EntryFrom(r.library_handle, OutcomeParams{}, knn);
  const double handle =
      ScoreOutcome(entry, CalcOutcome(r.handle_record, OutcomeParams{})).confidence;
  const double flipped =
      ScoreOutcome(entry, CalcOutcome(r.flipped_record, OutcomeParams{})).confidence;
  EXPECT_GT(handle, flipped);
  std::printf("[ measured ] knn: C(handle) = %.4g, C(flipped) = %.4g\n", handle, flipped);
}

TEST(RolloutAssessment, OneShotTransferRejectsTheFlippedGraspAndTakesTheHandle) {
  const Rollouts& r = Shared();
  const OutcomeParams params;
  const TaskAffordance entry = EntryFrom(r.library_handle, params, ConfidenceOptions{});
  // the rollouts were made already: the forward simulation looks them up
  std::map<std::string, const scenarios::RolloutRecord*> records = {
      {r.handle.id, &r.handle_record}, {r.flipped.id, &r.flipped_record}};
  int calls = 0;
  const ForwardSimulator simulate = [&](const scenarios::GraspCandidate& g) {
    ++calls;
    return CalcOutcome(*records.at(g.id), params);
  };
  const double c_handle = ScoreOutcome(entry, CalcOutcome(r.handle_record, params)).confidence;
  const double c_flipped = ScoreOutcome(entry, CalcOutcome(r.flipped_record, params)).confidence;
  const double delta = std::sqrt(c_handle * c_flipped);
  // the one-shot order cannot tell the twins apart (π roll symmetry): try the flipped first
  const TransferResult t = RunOneShotTransfer({r.flipped, r.handle}, simulate, entry, delta);
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.choice().grasp.id, r.handle.id);
  EXPECT_EQ(t.num_rollouts, 2);
  EXPECT_EQ(calls, 2);
}

TEST(RolloutAssessment, OutcomesOfARecordAreBitIdentical) {
  const Rollouts& r = Shared();
  OutcomeParams occupancy;
  occupancy.kind = OutcomeKind::kOccupancy;
  EXPECT_TRUE(CalcOutcome(r.handle_record, occupancy) == CalcOutcome(r.handle_record, occupancy));
}

}  // namespace
}  // namespace sagat::assessment
