#pragma once
/// @file
/// Building one task's library entry from labelled replays of the policy on the training object
/// (the paper's 9 replays from different grasps): A, R and δ.
///
///  - A = the outcomes of the successful replays, in input order; with max_outcomes = m > 0 and
///    more successes than m, m of them evenly spaced in input order (the k-th of m is success
///    ⌊k · s / m⌋ of s, so the first, the demonstrated grasp's, is kept). With the discrete
///    divergence, A's per-frame states are not kept (only the k-NN estimator reads them).
///  - Each replay's confidence is leave-one-out: C of replay i against A without replay i's
///    own outcome (against itself D = 0 and C would be 1 / D_min). A success that is the only
///    one has no reference and gets C = 0.
///  - R = every replay's grasp relative to the training region, X_RG = X_OR⁻¹ X_OG, with that
///    confidence and its label, ranked by RankExperiences (successful first, then C).
///  - Normalised confidence (normalise_confidence): D_ref = the median over the successful
///    replays of their leave-one-out smallest D (the spread of A around itself), stored as
///    ConfidenceOptions::reference_divergence, so C = 1 / (1 + D / D_ref) ∈ (0, 1]
///    (divergence.h); the leave-one-out confidences are then of that form.
///  - δ = FitThreshold(confidences, labels): it needs at least `min_per_class` successes and
///    failures with an outcome (a rollout without task frames is a failure that any δ
///    rejects, and does not count), and a positive slope (else it refuses, threshold.h). When
///    fewer failures have an outcome but at least min_per_class failures exist (on the training
///    object only unreachable candidates fail), δ is fitted with those C = 0 failures, so it
///    rejects only candidates without task frames, and provenance.notes says so.
///
/// A `sagat learn` is then: fit π, run K rollouts with the camera, label them by the task's
/// ground truth, CalcOutcome each, BuildTaskAffordance, put the entry in a Library and
/// SaveLibrary.
///
/// Thread-safety: a free function on values; safe from any thread.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sagat/assessment/library.h"
#include "sagat/scenarios/grasp.h"

namespace sagat::assessment {

/// One labelled replay. Value type.
struct LabelledReplay {
  scenarios::GraspCandidate grasp;  ///< X_OG on the training object
  uint64_t seed = 0;
  Outcome outcome;       ///< made with the entry's outcome parameters
  bool success = false;  ///< the task's ground truth
  scenarios::RolloutStatus status = scenarios::RolloutStatus::kOk;  ///< the rollout's
};

/// What BuildTaskAffordance needs besides the replays. Value type.
struct LearningInputs {
  LearningInputs(std::string task_name, dmp::DmpPolicy task_policy)
      : task(std::move(task_name)), policy(std::move(task_policy)) {}

  std::string task;
  dmp::DmpPolicy policy;
  OutcomeParams outcome_params;
  ConfidenceOptions confidence_options;
  ThresholdOptions threshold_options;
  scenarios::OrientedBox training_region;  ///< G* on the training object
  rendering::Camera camera;
  ObjectReference training_object;
  Provenance provenance;              ///< its seeds are filled from the replays if empty
  bool normalise_confidence = false;  ///< store D_ref (file comment)
  int min_per_class = 1;              ///< successes and failures δ needs, each ≥ 1
  int max_outcomes = 0;               ///< the most outcomes A keeps (0: all)
};

/// Task-feature weights from the training successes' spread (OutcomeParams::feature_weights):
/// for each success, D against its nearest other success (discrete, equal weights) split by
/// feature (CalcDivergenceByFeature); s_f the median of feature f's part over the successes,
/// s̄ the mean of the s_f; w_f = 1 / (s_f + s̄), scaled to a mean of 1. A feature the successes
/// agree on weighs more than one they spread in, by at most (s_max + s̄) / s̄ ≤ F + 1 (no
/// weight is unbounded where the successes are identical). Empty (equal weights) with fewer
/// than two successes or when the successes do not spread at all.
/// @throws InputError unless `params` are task features and every success has an outcome of
///   `params` made with equal weights.
std::vector<double> CalcSpreadWeights(const OutcomeParams& params,
                                      const std::vector<LabelledReplay>& replays);

/// D_ref of the file comment: the median over the successes of their leave-one-out smallest D
/// against A (finite ones), or 1 when fewer than two successes have one.
/// @param[in] in_a Nullable: which replays are in A (default: every success).
double CalcReferenceDivergence(const std::vector<LabelledReplay>& replays,
                               const ConfidenceOptions& options,
                               const std::vector<bool>* in_a = nullptr);

/// Leave-one-out confidences of the replays (see the file comment), in input order: replay i
/// against A without itself, A = the successes, or the replays flagged in `in_a`.
/// @param[in] in_a Nullable: which replays are in A (size of replays).
/// @throws InputError as CalcConfidence.
std::vector<Confidence> CalcLeaveOneOutConfidences(const std::vector<LabelledReplay>& replays,
                                                   const ConfidenceOptions& options,
                                                   const std::vector<bool>* in_a = nullptr);

/// The entry for `inputs.task` (see the file comment).
/// @throws InputError if the task name is empty, the parameters or the region are invalid, an
///   outcome does not match the outcome parameters, there are fewer than min_per_class
///   successes or failures among the replays, δ's slope is not positive (δ cannot be
///   fitted), or grasp ids repeat.
TaskAffordance BuildTaskAffordance(const LearningInputs& inputs,
                                   const std::vector<LabelledReplay>& replays);

}  // namespace sagat::assessment
