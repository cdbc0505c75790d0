#pragma once
// C(g) over any sequence of stored outcomes, without copying them (shared by CalcConfidence and
// ScoreOutcome).

#include <algorithm>
#include <cstddef>
#include <limits>

#include "sagat/assessment/divergence.h"

namespace sagat::assessment::internal {

// `outcome_of(j)` returns the j-th stored outcome (const Outcome&), j < count.
template <typename OutcomeOf>
Confidence CalcConfidenceOver(size_t count, const OutcomeOf& outcome_of, const Outcome& candidate,
                              const ConfidenceOptions& options) {
  options.Validate();
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  Confidence c;
  c.kl.assign(count, kInfinity);
  if (candidate.empty()) return c;
  // the lowest D gives the highest 1 / D; the first index wins ties
  double best_d = kInfinity;
  for (size_t j = 0; j < count; ++j) {
    const Outcome& alpha = outcome_of(j);
    if (alpha.empty()) continue;
    c.kl[j] = CalcDivergence(alpha, candidate, options);
    if (c.kl[j] < best_d) {
      best_d = c.kl[j];
      c.best = static_cast<int>(j);
    }
  }
  if (c.best >= 0) c.confidence = ConfidenceOfDivergence(best_d, options);
  return c;
}

}  // namespace sagat::assessment::internal
