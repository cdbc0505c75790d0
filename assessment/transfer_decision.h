#pragma once
/// @file
/// `sagat transfer` as one call: an object's candidates pruned to G*, put in the one-shot order
/// of the library's best experiences, forward simulated (CandidateScorer) and decided by
/// Algorithm 1 (SelectFirstAboveDelta), eq. 4 (SelectBest) or Algorithm 1's own rollouts only
/// (RunOneShotTransfer, one at a time); with the arg-max variant and the stand-alone baseline.
/// Thread-safety: free functions.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sagat/assessment/library.h"
#include "sagat/assessment/scoring.h"
#include "sagat/assessment/transfer.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/task.h"

namespace sagat::assessment {

/// How the candidates in G* are searched.
enum class TransferSearch {
  kOneShot,      ///< every one simulated (in parallel), Algorithm 1 replayed in one-shot order
  kExhaustive,   ///< every one simulated, eq. 4: the arg max of C with C > δ
  kOneShotOnly,  ///< only Algorithm 1's rollouts, one at a time (no arg-max variant)
};
/// "one_shot", "exhaustive", "one_shot_only".
const char* TransferSearchName(TransferSearch search);
/// @throws InputError naming `what` for an unknown name.
TransferSearch ParseTransferSearch(const std::string& name, const std::string& what);

/// What a transfer decided, and from what. Value type.
struct TransferDecision {
  std::string object, task;
  TransferSearch search = TransferSearch::kOneShot;
  double delta = 0;                                   ///< δ of the library's entry
  size_t num_candidates = 0;                          ///< given
  std::vector<scenarios::GraspCandidate> ordered;     ///< those in G*, in one-shot order
  std::optional<scenarios::GraspCandidate> baseline;  ///< best detector score in G*
  TransferResult result;  ///< the choice (Algorithm 1, or eq. 4 with kExhaustive)
  TransferResult argmax;  ///< the arg max of C over `ordered` (not with kOneShotOnly)
  std::map<std::string, CandidateEvaluation> evaluations;  ///< every rollout, by candidate id

  /// Forward simulations spent: every candidate in G*, or Algorithm 1's with kOneShotOnly.
  int num_rollouts() const;
  /// The ground truth of a simulated candidate. @pre it was simulated.
  bool Succeeded(const CandidateAssessment& candidate) const;
};

/// Runs the transfer of `candidates` of `object` for `task` against the library's entry, all in
/// the scene of `seed`, on `num_threads` threads (0: all cores; kOneShotOnly: one). `on_done`
/// (Nullable) is called after each parallel rollout with the number done.
/// @param[in] source names the candidates in errors (e.g. their file).
/// @throws InputError if no candidate lies in G*; and as ScoreCandidates.
TransferDecision DecideTransfer(const scenarios::ObjectModel& object,
                                const scenarios::TaskSpec& task, const TaskAffordance& entry,
                                const std::vector<scenarios::GraspCandidate>& candidates,
                                uint64_t seed, TransferSearch search, int num_threads,
                                const std::function<void(size_t)>& on_done = nullptr,
                                const std::string& source = "");

/// The decision as `sagat transfer --out` writes it (indented JSON): task, object, mode, delta,
/// candidates, in_region, rollouts, algorithm1_rollouts, baseline, grasp and (unless one-shot
/// only) argmax, each grasp with id, pose, width, confidence, passes_delta and
/// ground_truth_success; and `tried`, the candidates Algorithm 1 tried in order (not with
/// kExhaustive), alike.
std::string TransferDecisionToJson(const TransferDecision& decision);

}  // namespace sagat::assessment
