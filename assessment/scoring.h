#pragma once
/// @file
/// Forward simulation of one grasp candidate for self-assessment: the library's task policy is
/// run from the candidate's hand pose in the physics, the task's head camera watches it, the
/// action region's evolution becomes the outcome ᾱ and its confidence C against the entry's A;
/// the task's ground truth is judged on the same rollout. This is what `sagat learn`,
/// `sagat score`, `sagat transfer` and `sagat batch` call per candidate.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "sagat/assessment/library.h"
#include "sagat/assessment/transfer.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/policy_rollout.h"
#include "sagat/scenarios/rollout_camera.h"
#include "sagat/scenarios/scene_cache.h"
#include "sagat/scenarios/task.h"

namespace sagat::assessment {

/// One candidate, forward simulated and judged. Value type. Its status and message are its
/// record's (run.record): how the rollout ended, kInvalidCandidate for a grasp the gripper
/// cannot take, kInvalidInput (with the InputError's message) for inputs that cannot be
/// simulated at all.
struct CandidateEvaluation {
  scenarios::GraspCandidate grasp;
  uint64_t seed = 0;
  bool in_region = false;  ///< inside the object's G* for the task
  scenarios::TaskRun run;  ///< the rollout record and its ground truth
  Outcome outcome;         ///< ᾱ (empty if the policy or the camera gave nothing)
  Confidence confidence;   ///< C and D against every stored α (zero without a library)
  /// Task features with the discrete divergence: D against the nearest α split by feature
  /// (CalcDivergenceByFeature), as (TaskFeatureName, D_f) in feature order; empty otherwise.
  std::vector<std::pair<std::string, double>> divergence_by_feature;
  bool accepted = false;  ///< C > δ

  scenarios::RolloutStatus status() const { return run.record.status; }
};

/// Limits on one candidate's rollout.
struct EvaluationLimits {
  /// Wall-clock seconds of the candidate's own rollout (after the scene's settle, which is
  /// shared) before it stops as timed_out; 0: none. A shared settle gets the same budget from
  /// the candidate that settles it, and a settle past it times out every candidate of the scene.
  double timeout_s = 0;
  scenarios::InjectedFault fault = scenarios::InjectedFault::kNone;  ///< for tests only
};

/// Scores candidates of one object and task against one library entry. Holds immutable
/// references (and a thread-safe scene cache); one per thread, each with its own CameraView (OSMesa
/// contexts never change threads). The entry may be null when learning (no A yet: confidence 0).
///
/// The seed names the scene: the liquid's initial state, spawned from it and settled in the
/// object at rest. Candidates evaluated with one seed start from the same settled liquid, so
/// they are compared under the same conditions, and with a SceneCache the settle is computed
/// once for all of them.
class CandidateScorer {
 public:
  /// @param[in] view the calling thread's camera view; outlives the scorer.
  /// @param[in] scenes settled scenes shared with other scorers of the same object and task
  ///   under `scene_key` (Nullable: every Evaluate() settles its own, identical scene).
  CandidateScorer(const scenarios::ObjectModel& object, const scenarios::TaskSpec& task,
                  const dmp::DmpPolicy& policy, const TaskAffordance* entry,
                  rendering::CameraView* view, scenarios::SceneCache* scenes = nullptr,
                  uint64_t scene_key = 0);

  /// Runs and judges one candidate in the scene of `seed`. Expected failures (a drop, a failed
  /// integration, a grasp too wide for the gripper) are its status, and so is an InputError of
  /// its inputs (kInvalidInput); pictures and video on request.
  /// @throws std::runtime_error as RunRollout (a failing renderer, InjectedFault::kException);
  ///   std::logic_error for a broken invariant (never a candidate's status).
  CandidateEvaluation Evaluate(const scenarios::GraspCandidate& grasp, uint64_t seed,
                               const scenarios::CameraOutputs& outputs = {},
                               const EvaluationLimits& limits = {}) const;

  /// The entry's outcome parameters (or the defaults when learning).
  const OutcomeParams& outcome_params() const { return params_; }

 private:
  const scenarios::ObjectModel& object_;
  const scenarios::TaskSpec& task_;
  const dmp::DmpPolicy& policy_;
  const TaskAffordance* entry_;
  rendering::CameraView* view_;
  scenarios::SceneCache* scenes_;
  uint64_t scene_key_;
  OutcomeParams params_;
};

/// Scores candidates on `num_threads` threads (0: the CPUs this process may use), each thread with
/// its own CameraView and scorer, all in the scene of `seed` (settled once); the results come back
/// in the candidates' order whatever the schedule, bit-identical for any thread count. `on_done`
/// (Nullable) is called after each candidate, from one thread at a time, with the number done so
/// far.
/// @throws what Evaluate() throws, after the running candidates finished (the pool stops).
std::vector<CandidateEvaluation> ScoreCandidates(
    const scenarios::ObjectModel& object, const scenarios::TaskSpec& task,
    const dmp::DmpPolicy& policy, const TaskAffordance* entry,
    const std::vector<scenarios::GraspCandidate>& candidates, uint64_t seed, int num_threads,
    const std::function<void(size_t)>& on_done = nullptr);

/// The ranking of `sagat score`: indices into `evaluations` by confidence C, highest first,
/// ties in the given order.
std::vector<size_t> RankByConfidence(const std::vector<CandidateEvaluation>& evaluations);

/// One JSON object on one line: id, pose, width, score, in_region, confidence, kl, accepted,
/// status, success {ok, reasons}, liquid (final fate fractions), seed, and with
/// `include_timing` the wall-clock seconds (which make the line irreproducible).
std::string EvaluationToJson(const CandidateEvaluation& evaluation, bool include_timing);

/// One line of a results file written by `sagat score` or `sagat batch` (EvaluationToJson), as
/// far as a picture of the candidates needs it.
struct ScoredCandidate {
  scenarios::GraspCandidate grasp;  ///< id (a batch line's "candidate"), pose, width, score
  double confidence = 0;
  bool accepted = false;
  bool success = false;
  scenarios::RolloutStatus status = scenarios::RolloutStatus::kOk;
};

/// Reads every candidate line of a results file (a batch file's header line is skipped).
/// @throws InputError naming the file, the line and the field for a line that is not a result.
std::vector<ScoredCandidate> ReadScoreResults(const std::string& path);

/// Caption lines for a picture of the candidate's rollout: "C = 0.1196 > delta = 0.0877
/// (accepted)", then "ground truth: success" or "ground truth: failure (its first reason)", or
/// the status and its message when the task did not run to the end.
std::vector<std::string> DescribeEvaluation(const CandidateEvaluation& evaluation, double delta);

}  // namespace sagat::assessment
