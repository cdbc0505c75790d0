#pragma once
/// @file
/// Scoring candidates against a library entry, and the paper's Algorithm 1.
///
/// One-shot (Algorithm 1): take the candidates in the given order (OrderCandidates), forward
/// simulate each, and return the first whose confidence C passes, C > δ; "none" when no
/// candidate passes is a result, not an error. Exhaustive (paper eq. 4, search-based):
/// simulate every candidate and return the arg max of C among those with C > δ (ties: the
/// earlier in the given order).
///
/// The forward simulation is a callback, so that the caller plugs in the rollout and the
/// camera (scenarios::RunRollout with a CameraView, then CalcOutcome with the entry's
/// outcome_params): Algorithm 1 here knows nothing of physics. A callback that cannot produce
/// an outcome for a candidate returns an empty Outcome (C = 0, never accepted); exceptions from
/// the callback propagate.
///
/// Arg-max variant: simulate every candidate and return the arg max of C over all of them,
/// whether or not it passes δ (ties: the earlier in the given order; a candidate with C = 0,
/// which has no outcome, is never chosen). Algorithm 1 stops at the first candidate above δ,
/// which need not be the best one tried later; the variant spends every rollout to take the
/// best, and reports whether that best passes δ.
///
/// To score many candidates in parallel, run the rollouts in any order, ScoreOutcome each, and
/// SelectBest over the assessments in the candidates' order: the result does not depend on
/// the schedule.
///
/// Thread-safety: free functions; RunOneShotTransfer/RunExhaustiveTransfer call the callback
/// from the calling thread only, one candidate at a time.

#include <functional>
#include <vector>

#include "sagat/assessment/divergence.h"
#include "sagat/assessment/library.h"
#include "sagat/assessment/outcome.h"
#include "sagat/scenarios/grasp.h"

namespace sagat::assessment {

/// Forward-simulates one candidate and returns its outcome ᾱ (empty if there is none).
using ForwardSimulator = std::function<Outcome(const scenarios::GraspCandidate&)>;

/// One candidate scored against the library. Value type.
struct CandidateAssessment {
  int order = 0;  ///< position in the list that was given (0 = first)
  scenarios::GraspCandidate grasp;
  Confidence confidence;  ///< C, and D against every α ∈ A (in A's order)
  bool accepted = false;  ///< C > δ
};

/// What a transfer decided. Value type.
struct TransferResult {
  bool found = false;    ///< a candidate passed δ
  int chosen = -1;       ///< index into `evaluated` of the choice; −1 for none
  int num_rollouts = 0;  ///< forward simulations spent
  double delta = 0;      ///< the δ used
  std::vector<CandidateAssessment> evaluated;  ///< in the order they were simulated

  /// The chosen candidate. @pre found.
  const CandidateAssessment& choice() const { return evaluated.at(static_cast<size_t>(chosen)); }
};

/// C of an outcome against the entry's A with the entry's confidence options.
/// @throws InputError if the outcome was made with other outcome parameters (its size differs).
Confidence ScoreOutcome(const TaskAffordance& entry, const Outcome& outcome);

/// Algorithm 1 (one-shot): the first candidate in `ordered` with C > delta.
/// @param[in] ordered the candidates, best prospect first (e.g. from OrderCandidates).
/// @param[in] simulate the forward simulation; called once per candidate tried.
/// @param[in] entry the library's entry for the task.
/// @param[in] delta δ (usually entry.threshold.delta).
/// @throws InputError if `simulate` is empty, or as ScoreOutcome; and whatever `simulate`
///   throws.
TransferResult RunOneShotTransfer(const std::vector<scenarios::GraspCandidate>& ordered,
                                  const ForwardSimulator& simulate, const TaskAffordance& entry,
                                  double delta);

/// The exhaustive variant: every candidate is simulated; the arg max of C with C > delta.
/// @throws as RunOneShotTransfer.
TransferResult RunExhaustiveTransfer(const std::vector<scenarios::GraspCandidate>& candidates,
                                     const ForwardSimulator& simulate, const TaskAffordance& entry,
                                     double delta);

/// The arg-max variant (see the file comment): every candidate is simulated.
/// @throws as RunOneShotTransfer.
TransferResult RunArgMaxTransfer(const std::vector<scenarios::GraspCandidate>& candidates,
                                 const ForwardSimulator& simulate, const TaskAffordance& entry,
                                 double delta);

/// The arg-max choice over assessments already made: sets `accepted` from `delta`; `chosen` is
/// the arg max of C over all with C > 0 (ties: lower `order`); `found` = something was chosen
/// (whether it passes δ is its `accepted`).
TransferResult SelectArgMax(std::vector<CandidateAssessment> assessments, double delta);

/// Algorithm 1 replayed on assessments already made in the one-shot order (e.g. in parallel):
/// the first with C > delta; `evaluated` keeps only the candidates it would have tried.
TransferResult SelectFirstAboveDelta(std::vector<CandidateAssessment> ordered, double delta);

/// The exhaustive choice over assessments already made (e.g. in parallel): sets `accepted`
/// from `delta`, and picks the arg max of C among the accepted (ties: lower `order`).
/// `evaluated` keeps the given order; num_rollouts = their number.
TransferResult SelectBest(std::vector<CandidateAssessment> assessments, double delta);

}  // namespace sagat::assessment
