#include "sagat/assessment/transfer.h"

#include <cmath>

#include "sagat/assessment/internal/confidence.h"
#include "sagat/common/error.h"

namespace sagat::assessment {
namespace {

CandidateAssessment Assess(int order, const scenarios::GraspCandidate& grasp,
                           const ForwardSimulator& simulate, const TaskAffordance& entry,
                           double delta) {
  CandidateAssessment a;
  a.order = order;
  a.grasp = grasp;
  a.confidence = ScoreOutcome(entry, simulate(grasp));
  a.accepted = a.confidence.confidence > delta;
  return a;
}

void CheckArguments(const ForwardSimulator& simulate, double delta) {
  if (!simulate) ThrowInputError("", "simulate", "no forward simulation was given");
  SAGAT_THROW_UNLESS(!std::isnan(delta), delta);
}

}  // namespace

Confidence ScoreOutcome(const TaskAffordance& entry, const Outcome& outcome) {
  if (!outcome.empty() && outcome.distribution.size() != entry.outcome_params.num_bins()) {
    ThrowInputError("", "outcome",
                    "has " + std::to_string(outcome.distribution.size()) +
                        " bins; the library's task '" + entry.task + "' uses " +
                        std::to_string(entry.outcome_params.num_bins()) +
                        " (outcomes must be made with the library's outcome parameters)");
  }
  return internal::CalcConfidenceOver(
      entry.successes.size(),
      [&](size_t j) -> const Outcome& { return entry.successes[j].outcome; }, outcome,
      entry.confidence_options);
}

TransferResult RunOneShotTransfer(const std::vector<scenarios::GraspCandidate>& ordered,
                                  const ForwardSimulator& simulate, const TaskAffordance& entry,
                                  double delta) {
  CheckArguments(simulate, delta);
  TransferResult result;
  result.delta = delta;
  // pop the best prospect, simulate, stop at the first that passes δ
  for (size_t i = 0; i < ordered.size(); ++i) {
    result.evaluated.push_back(Assess(static_cast<int>(i), ordered[i], simulate, entry, delta));
    ++result.num_rollouts;
    if (result.evaluated.back().accepted) {
      result.found = true;
      result.chosen = static_cast<int>(result.evaluated.size()) - 1;
      break;
    }
  }
  return result;
}

TransferResult RunExhaustiveTransfer(const std::vector<scenarios::GraspCandidate>& candidates,
                                     const ForwardSimulator& simulate, const TaskAffordance& entry,
                                     double delta) {
  CheckArguments(simulate, delta);
  std::vector<CandidateAssessment> assessments;
  assessments.reserve(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i)
    assessments.push_back(Assess(static_cast<int>(i), candidates[i], simulate, entry, delta));
  return SelectBest(std::move(assessments), delta);
}

TransferResult RunArgMaxTransfer(const std::vector<scenarios::GraspCandidate>& candidates,
                                 const ForwardSimulator& simulate, const TaskAffordance& entry,
                                 double delta) {
  CheckArguments(simulate, delta);
  std::vector<CandidateAssessment> assessments;
  assessments.reserve(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i)
    assessments.push_back(Assess(static_cast<int>(i), candidates[i], simulate, entry, delta));
  return SelectArgMax(std::move(assessments), delta);
}

namespace {

// The highest C among the eligible assessments (every one with an outcome, or only those above
// δ); ties go to the lower order. Every assessment is marked accepted when C > δ.
TransferResult SelectHighest(std::vector<CandidateAssessment> assessments, double delta,
                             bool only_accepted) {
  SAGAT_THROW_UNLESS(!std::isnan(delta), delta);
  TransferResult result;
  result.delta = delta;
  result.num_rollouts = static_cast<int>(assessments.size());
  result.evaluated = std::move(assessments);
  for (size_t i = 0; i < result.evaluated.size(); ++i) {
    CandidateAssessment& a = result.evaluated[i];
    a.accepted = a.confidence.confidence > delta;
    if (only_accepted ? !a.accepted : !(a.confidence.confidence > 0)) continue;
    if (result.chosen >= 0) {
      const CandidateAssessment& best = result.evaluated[static_cast<size_t>(result.chosen)];
      if (!(a.confidence.confidence > best.confidence.confidence ||
            (a.confidence.confidence == best.confidence.confidence && a.order < best.order)))
        continue;
    }
    result.chosen = static_cast<int>(i);
  }
  result.found = result.chosen >= 0;
  return result;
}

}  // namespace

// arg max of C over every candidate with an outcome
TransferResult SelectArgMax(std::vector<CandidateAssessment> assessments, double delta) {
  return SelectHighest(std::move(assessments), delta, /*only_accepted=*/false);
}

TransferResult SelectFirstAboveDelta(std::vector<CandidateAssessment> ordered, double delta) {
  SAGAT_THROW_UNLESS(!std::isnan(delta), delta);
  TransferResult result;
  result.delta = delta;
  // the one-shot loop over stored assessments: stop at the first that passes
  for (CandidateAssessment& a : ordered) {
    a.accepted = a.confidence.confidence > delta;
    result.evaluated.push_back(std::move(a));
    ++result.num_rollouts;
    if (result.evaluated.back().accepted) {
      result.found = true;
      result.chosen = static_cast<int>(result.evaluated.size()) - 1;
      break;
    }
  }
  return result;
}

// arg max of C among the accepted (eq. 4)
TransferResult SelectBest(std::vector<CandidateAssessment> assessments, double delta) {
  return SelectHighest(std::move(assessments), delta, /*only_accepted=*/true);
}

}  // namespace sagat::assessment
