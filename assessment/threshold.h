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
/// maximising Σ_i w_i log-likelihood_i − ½ λ b₁² (λ = l2, default 1e-2; the intercept is not
/// penalised), with class weights w_i = n / (2 n_class) (balanced, the default: each class
/// weighs half, so δ does not move with how many replays of each class were run; 1 otherwise)
/// by Newton's method (IRLS) with step halving, from b = 0, in a fixed order: deterministic.
/// The penalty keeps b₁ finite on separable data; b₀ is finite whenever both classes occur.
/// The fit uses the rollouts with an outcome (C > 0) when both classes remain among them
/// (fit_only_with_outcome, the default): a rollout without task frames (C = 0, e.g. an
/// unreachable candidate) is rejected by any δ ≥ 0 and would otherwise pull the fit by the
/// floor's arbitrary log(1e-9). The AUC and the class counts are over all rollouts.
///
/// Operating point: δ = the confidence where p = ½, log δ = μ + s (−b₀ / b₁), fitted only on a
/// positive slope: if b₁ ≤ 0 (confidence does not rise with success on these replays) there is
/// no operating point to trust and FitThreshold refuses (InputError, with the slope and AUC). The
/// Youden-optimal threshold (maximum of TPR − FPR for the rule C > t, t at the geometric midpoints
/// between consecutive distinct training confidences) is stored alongside for reference.
///
/// AUC: the Mann–Whitney statistic P(C_success > C_failure) + ½ P(equal), from mid-ranks, with a
/// stratified percentile bootstrap interval (CalcAucInterval): B resamples, each drawing the
/// successes with replacement from the successes and the failures from the failures (so both
/// classes stay), from a std::mt19937_64 with a fixed seed: deterministic.
///
/// Thread-safety: free functions on values; safe from any thread.

#include <cstdint>
#include <string>
#include <vector>

namespace sagat::assessment {

/// Confidences below this are raised to it before taking logs (C = 0: no usable outcome).
inline constexpr double kMinConfidence = 1e-9;

/// Options of FitThreshold. Value type.
struct ThresholdOptions {
  double l2 = 1e-2;                   ///< λ ≥ 0 on the slope b₁
  int max_iterations = 100;           ///< Newton iterations, ≥ 1
  double tolerance = 1e-12;           ///< stop when the Newton step's max-norm falls below it
  bool balanced = true;               ///< class weights n / (2 n_class)
  bool fit_only_with_outcome = true;  ///< fit on the C > 0 rollouts (see the file comment)
  int bootstrap_resamples = 2000;     ///< B of the AUC interval, ≥ 1
  double interval_level = 0.95;       ///< the interval's coverage, in (0, 1)
  uint64_t bootstrap_seed = 1;        ///< the resampling stream's seed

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
  double auc_low = 0;           ///< its bootstrap interval (interval_level)
  double auc_high = 0;
  int num_success = 0;
  int num_failure = 0;
  int iterations = 0;  ///< Newton iterations used
  int num_fitted = 0;  ///< rollouts the logistic model was fitted on

  /// p(success | C) = σ(b₀ + b₁ (log max(C, kMinConfidence) − μ) / s).
  double CalcProbability(double confidence) const;
  /// C > delta.
  bool Accepts(double confidence) const { return confidence > delta; }

  /// The field list (common/fields.h).
  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("delta", self.delta);
    visit("intercept", self.intercept);
    visit("slope", self.slope);
    visit("log_c_mean", self.log_c_mean);
    visit("log_c_scale", self.log_c_scale);
    visit("l2", self.l2);
    visit("youden_threshold", self.youden_threshold);
    visit("youden_j", self.youden_j);
    visit("auc", self.auc);
    visit("auc_low", self.auc_low);
    visit("auc_high", self.auc_high);
    visit("num_success", self.num_success);
    visit("num_failure", self.num_failure);
    visit("iterations", self.iterations);
    visit("num_fitted", self.num_fitted);
  }
};

bool operator==(const ConfidenceThreshold& a, const ConfidenceThreshold& b);

/// ROC AUC of `scores` against `labels` (true = positive): Mann–Whitney with ties counting ½.
/// @throws InputError if the sizes differ, a score is NaN, or a class is missing.
double CalcRocAuc(const std::vector<double>& scores, const std::vector<bool>& labels);

/// The AUC's stratified percentile bootstrap interval (see the file comment): the
/// (1 − level) / 2 and (1 + level) / 2 quantiles of B resampled AUCs.
/// @param[out] low, high the interval; not null.
/// @throws InputError as CalcRocAuc, or if B < 1 or the level is not in (0, 1).
void CalcAucInterval(const std::vector<double>& scores, const std::vector<bool>& labels,
                     int resamples, double level, uint64_t seed, double* low, double* high);

/// Fits the classifier and δ on training confidences and success labels.
/// @param[in] confidences C of each labelled rollout (≥ 0; +∞ not allowed).
/// @param[in] success the ground truth of each rollout.
/// @throws InputError if the sizes differ, a confidence is negative or not finite, the options
///   are invalid, there is not at least one success and one failure, or the fitted slope is not
///   positive ("the fitted slope b1 = … is not positive: …").
ConfidenceThreshold FitThreshold(const std::vector<double>& confidences,
                                 const std::vector<bool>& success,
                                 const ThresholdOptions& options = {});

}  // namespace sagat::assessment
