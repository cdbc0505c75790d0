#pragma once
/// @file
/// The picture of δ: each labelled replay's confidence against its ground truth, the fitted
/// p(success | C) and δ marked, one PNG per task (`sagat learn`).
///
/// x = log₁₀ C (C floored at kMinConfidence), y = the label (1 success, 0 failure) spread by a
/// deterministic jitter of ±0.06 (by index) so that equal confidences stay visible; the curve
/// is σ(b₀ + b₁ (log C − μ) / s); the vertical line is δ, the title gives the AUC and its
/// bootstrap interval and the class counts.
///
/// Thread-safety: a free function; safe from any thread.

#include <string>
#include <vector>

#include "sagat/assessment/threshold.h"

namespace sagat::assessment {

/// Writes the plot of the file comment.
/// @param[in] confidences, success the replays δ was fitted on (same size).
/// @throws InputError if the sizes differ or the file cannot be written.
void WriteThresholdPlot(const std::string& path, const std::string& task,
                        const std::vector<double>& confidences, const std::vector<bool>& success,
                        const ConfidenceThreshold& threshold);

}  // namespace sagat::assessment
