#pragma once
/// @file
/// δ, the confidence a candidate must exceed (paper eq. 4), fitted by a binary classifier on
/// labelled rollouts, and the ROC AUC that says how well confidence separates success from
/// failure.
///
/// Classifier: logistic regression of the label y ∈ {0, 1} (1 = success) on the standardised
/// log-confidence z = (log C − μ) / s (μ, s the mean and standard deviation of log C over the
/// training set; s = 1 when they are all equal; C is floored at kMinConfidence = 1e-9 first):
///   p(success | C) = σ(b₀ + b₁ z),
/// maximising Σ log-likelihood − ½ λ b₁² (λ = l2, default 1e-2; the intercept is not penalised)
/// by Newton's method (IRLS) with step halving, from b = 0, in a fixed order: deterministic.
/// The penalty keeps b₁ finite on separable data; b₀ is finite whenever both classes occur.
///
/// Operating point: δ = the confidence where p = ½, log δ = μ + s (−b₀ / b₁) (for b₁ > 0). If
/// b₁ ≤ 0 (confidence does not rise with success) δ is the largest training confidence, so only
/// a candidate more confident than every training replay would pass. The Youden-optimal
/// threshold (maximum of TPR − FPR for the rule C > t, t at the geometric midpoints between
/// consecutive distinct training confidences) is stored alongside for reference.
///
/// AUC: the Mann–Whitney statistic P(C_success > C_failure) + ½ P(equal), from mid-ranks.
///
/// Thread-safety: free functions on values; safe from any thread.

#include <string>
#include <vector>

namespace sagat::assessment {

/// Confidences below this are raised to it before taking logs (C = 0: no usable outcome).
inline constexpr double kMinConfidence = 1e-9;

/// Options of FitThreshold. Value type.
struct ThresholdOptions {
  double l2 = 1e-2;          ///< λ ≥ 0 on the slope b₁
  int max_iterations = 100;  ///< Newton iterations, ≥ 1
  double tolerance = 1e-12;  ///< stop when the Newton step's max-norm falls below it

  bool IsValid(std::string* error) const;  ///< Nullable: error.
};

/// The fitted classifier and its operating point. Value type, stored in the library.
struct ConfidenceThreshold {
  double delta = 0;             ///< the operating point: accept when C > delta
  double intercept = 0;         ///< b₀
  double slope = 0;             ///< b₁ (per unit of z)
  double log_c_mean = 0;        ///< μ
  double log_c_scale = 1;       ///< s > 0
  double l2 = 0;                ///< λ used
  double youden_threshold = 0;  ///< argmax_t TPR − FPR for C > t
  double youden_j = 0;          ///< TPR − FPR at that threshold
  double auc = 0;               ///< ROC AUC of C against the labels
  int num_success = 0;
  int num_failure = 0;
  int iterations = 0;           ///< Newton iterations used

  /// p(success | C) = σ(b₀ + b₁ (log max(C, kMinConfidence) − μ) / s).
  double CalcProbability(double confidence) const;
  /// C > delta.
  bool Accepts(double confidence) const { return confidence > delta; }
};

bool operator==(const ConfidenceThreshold& a, const ConfidenceThreshold& b);

/// ROC AUC of `scores` against `labels` (true = positive): Mann–Whitney with ties counting ½.
/// @throws InputError if the sizes differ, a score is NaN, or a class is missing.
double CalcRocAuc(const std::vector<double>& scores, const std::vector<bool>& labels);

/// Fits the classifier and δ on training confidences and success labels.
/// @param[in] confidences C of each labelled rollout (≥ 0; +∞ not allowed).
/// @param[in] success the ground truth of each rollout.
/// @throws InputError if the sizes differ, a confidence is negative or not finite, the options
///   are invalid, or there is not at least one success and one failure.
ConfidenceThreshold FitThreshold(const std::vector<double>& confidences,
                                 const std::vector<bool>& success,
                                 const ThresholdOptions& options = {});

}  // namespace sagat::assessment
