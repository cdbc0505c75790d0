#include "sagat/assessment/threshold.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>

#include "sagat/common/error.h"
#include "sagat/common/fields.h"

namespace sagat::assessment {
namespace {

double Sigmoid(double x) {
  if (x >= 0) return 1.0 / (1.0 + std::exp(-x));
  const double e = std::exp(x);
  return e / (1.0 + e);
}

// log σ(x) and log(1 − σ(x)) without overflow.
double LogSigmoid(double x) {
  return x >= 0 ? -std::log1p(std::exp(-x)) : x - std::log1p(std::exp(x));
}

double PenalisedLogLikelihood(const std::vector<double>& z, const std::vector<bool>& y,
                              const std::vector<double>& weight, double b0, double b1, double l2) {
  double ll = 0;
  for (size_t i = 0; i < z.size(); ++i) {
    const double eta = b0 + b1 * z[i];
    ll += weight[i] * (y[i] ? LogSigmoid(eta) : LogSigmoid(-eta));
  }
  return ll - 0.5 * l2 * b1 * b1;
}

double YoudenThreshold(const std::vector<double>& c, const std::vector<bool>& y, double* j_out) {
  std::vector<double> distinct = c;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  // candidate thresholds: below the smallest, between neighbours (geometric mean), the largest
  std::vector<double> thresholds;
  thresholds.push_back(distinct.front() > 0 ? 0.5 * distinct.front() : -1.0);
  for (size_t k = 0; k + 1 < distinct.size(); ++k) {
    const double a = std::max(distinct[k], kMinConfidence), b = distinct[k + 1];
    thresholds.push_back(std::sqrt(a) * std::sqrt(b));
  }
  thresholds.push_back(distinct.back());
  const double positives = static_cast<double>(std::count(y.begin(), y.end(), true));
  const double negatives = static_cast<double>(y.size()) - positives;
  double best_t = thresholds.front(), best_j = -2;
  for (const double t : thresholds) {
    double tp = 0, fp = 0;
    for (size_t i = 0; i < c.size(); ++i) {
      if (c[i] > t) (y[i] ? tp : fp) += 1;
    }
    const double j = tp / positives - fp / negatives;
    if (j > best_j) {
      best_j = j;
      best_t = t;
    }
  }
  *j_out = best_j;
  return best_t;
}

}  // namespace

bool ThresholdOptions::IsValid(std::string* error) const {
  std::ostringstream s;
  if (!(l2 >= 0 && std::isfinite(l2))) {
    s << "field 'l2': must be ≥ 0 and finite, got " << l2;
  } else if (max_iterations < 1) {
    s << "field 'max_iterations': must be at least 1, got " << max_iterations;
  } else if (!(tolerance > 0 && std::isfinite(tolerance))) {
    s << "field 'tolerance': must be positive, got " << tolerance;
  } else if (bootstrap_resamples < 1) {
    s << "field 'bootstrap_resamples': must be at least 1, got " << bootstrap_resamples;
  } else if (!(interval_level > 0 && interval_level < 1)) {
    s << "field 'interval_level': must be in (0, 1), got " << interval_level;
  } else {
    return true;
  }
  if (error) *error = s.str();
  return false;
}

double ConfidenceThreshold::CalcProbability(double confidence) const {
  const double z = (std::log(std::max(confidence, kMinConfidence)) - log_c_mean) / log_c_scale;
  return Sigmoid(intercept + slope * z);
}

bool operator==(const ConfidenceThreshold& a, const ConfidenceThreshold& b) {
  return FieldsEqual(a, b);
}

double CalcRocAuc(const std::vector<double>& scores, const std::vector<bool>& labels) {
  SAGAT_THROW_UNLESS(scores.size() == labels.size(), labels.size());
  for (const double s : scores) SAGAT_THROW_UNLESS(!std::isnan(s), s);
  const size_t n = scores.size();
  const size_t positives = static_cast<size_t>(std::count(labels.begin(), labels.end(), true));
  const size_t negatives = n - positives;
  if (positives == 0 || negatives == 0) {
    ThrowInputError("", "labels",
                    "the ROC AUC needs at least one success and one failure, got " +
                        std::to_string(positives) + " and " + std::to_string(negatives));
  }
  // mid-ranks (1-based) of the sorted scores; a run of ties shares its mean rank
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return scores[a] < scores[b]; });
  double positive_rank_sum = 0;
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j + 1 < n && scores[order[j + 1]] == scores[order[i]]) ++j;
    const double mid_rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (size_t k = i; k <= j; ++k) {
      if (labels[order[k]]) positive_rank_sum += mid_rank;
    }
    i = j + 1;
  }
  const double p = static_cast<double>(positives), q = static_cast<double>(negatives);
  return (positive_rank_sum - p * (p + 1) / 2) / (p * q);
}

void CalcAucInterval(const std::vector<double>& scores, const std::vector<bool>& labels,
                     int resamples, double level, uint64_t seed, double* low, double* high) {
  SAGAT_DEMAND(low != nullptr && high != nullptr);
  SAGAT_THROW_UNLESS(resamples >= 1, resamples);
  SAGAT_THROW_UNLESS(level > 0 && level < 1, level);
  CalcRocAuc(scores, labels);  // checks the sizes and the classes
  std::vector<double> positives, negatives;
  for (size_t i = 0; i < scores.size(); ++i)
    (labels[i] ? positives : negatives).push_back(scores[i]);
  std::mt19937_64 rng(seed);
  std::vector<double> aucs;
  aucs.reserve(static_cast<size_t>(resamples));
  std::vector<double> s;
  std::vector<bool> y;
  // each resample keeps the class sizes: successes from the successes, failures likewise
  for (int b = 0; b < resamples; ++b) {
    s.clear();
    y.clear();
    for (size_t k = 0; k < positives.size(); ++k) {
      s.push_back(positives[static_cast<size_t>(rng() % positives.size())]);
      y.push_back(true);
    }
    for (size_t k = 0; k < negatives.size(); ++k) {
      s.push_back(negatives[static_cast<size_t>(rng() % negatives.size())]);
      y.push_back(false);
    }
    aucs.push_back(CalcRocAuc(s, y));
  }
  std::sort(aucs.begin(), aucs.end());
  const auto quantile = [&](double q) {
    const double at = q * static_cast<double>(aucs.size() - 1);
    const size_t i = static_cast<size_t>(std::floor(at));
    const size_t j = std::min(i + 1, aucs.size() - 1);
    return aucs[i] + (at - static_cast<double>(i)) * (aucs[j] - aucs[i]);
  };
  *low = quantile((1 - level) / 2);
  *high = quantile((1 + level) / 2);
}

ConfidenceThreshold FitThreshold(const std::vector<double>& confidences,
                                 const std::vector<bool>& success,
                                 const ThresholdOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("threshold options: " + error);
  SAGAT_THROW_UNLESS(confidences.size() == success.size(), success.size());
  for (const double c : confidences) SAGAT_THROW_UNLESS(c >= 0 && std::isfinite(c), c);
  ConfidenceThreshold t;
  t.l2 = options.l2;
  t.auc = CalcRocAuc(confidences, success);  // also checks that both classes occur
  CalcAucInterval(confidences, success, options.bootstrap_resamples, options.interval_level,
                  options.bootstrap_seed, &t.auc_low, &t.auc_high);
  t.num_success = static_cast<int>(std::count(success.begin(), success.end(), true));
  t.num_failure = static_cast<int>(success.size()) - t.num_success;

  // the fitting set: the replays with an outcome (C > 0) when both classes remain among them
  std::vector<double> fit_c;
  std::vector<bool> fit_y;
  for (size_t i = 0; i < confidences.size(); ++i) {
    if (confidences[i] > 0 || !options.fit_only_with_outcome) {
      fit_c.push_back(confidences[i]);
      fit_y.push_back(success[i]);
    }
  }
  const size_t fit_success = static_cast<size_t>(std::count(fit_y.begin(), fit_y.end(), true));
  if (fit_success == 0 || fit_success == fit_y.size()) {
    fit_c = confidences;
    fit_y = success;
  }
  t.num_fitted = static_cast<int>(fit_c.size());
  const std::vector<bool>& y = fit_y;
  // class weights: n / (2 n_class) when balanced (each class weighs half), else 1
  const size_t n = fit_c.size();
  const double n_pos = static_cast<double>(std::count(y.begin(), y.end(), true));
  const double n_neg = static_cast<double>(n) - n_pos;
  std::vector<double> weight(n, 1.0);
  for (size_t i = 0; i < n && options.balanced; ++i)
    weight[i] = static_cast<double>(n) / (2 * (y[i] ? n_pos : n_neg));

  // standardise log C
  std::vector<double> z(n);
  for (size_t i = 0; i < n; ++i) z[i] = std::log(std::max(fit_c[i], kMinConfidence));
  double mean = 0;
  for (const double v : z) mean += v;
  mean /= static_cast<double>(n);
  double var = 0;
  for (const double v : z) var += (v - mean) * (v - mean);
  var /= static_cast<double>(n);
  const double scale = var > 0 ? std::sqrt(var) : 1.0;
  for (double& v : z) v = (v - mean) / scale;
  t.log_c_mean = mean;
  t.log_c_scale = scale;

  // Newton (IRLS) with step halving on the penalised log-likelihood
  double b0 = 0, b1 = 0;
  double ll = PenalisedLogLikelihood(z, y, weight, b0, b1, options.l2);
  int it = 0;
  for (; it < options.max_iterations; ++it) {
    double g0 = 0, g1 = -options.l2 * b1, h00 = 0, h01 = 0, h11 = options.l2;
    for (size_t i = 0; i < n; ++i) {
      const double p = Sigmoid(b0 + b1 * z[i]);
      const double r = weight[i] * ((y[i] ? 1.0 : 0.0) - p);
      const double w = weight[i] * p * (1 - p);
      g0 += r;
      g1 += r * z[i];
      h00 += w;
      h01 += w * z[i];
      h11 += w * z[i] * z[i];
    }
    // solve the 2 × 2 system H s = g (H is the negated Hessian, positive definite)
    const double det = h00 * h11 - h01 * h01;
    if (!(det > 0)) break;
    double s0 = (h11 * g0 - h01 * g1) / det;
    double s1 = (h00 * g1 - h01 * g0) / det;
    double step = 1;
    double next = PenalisedLogLikelihood(z, y, weight, b0 + s0, b1 + s1, options.l2);
    while (!(next >= ll) && step > 1e-10) {
      step *= 0.5;
      next = PenalisedLogLikelihood(z, y, weight, b0 + step * s0, b1 + step * s1, options.l2);
    }
    if (!(next >= ll)) break;
    b0 += step * s0;
    b1 += step * s1;
    ll = next;
    if (std::max(std::abs(step * s0), std::abs(step * s1)) < options.tolerance) {
      ++it;
      break;
    }
  }
  t.intercept = b0;
  t.slope = b1;
  t.iterations = it;

  // the operating point p = ½, and Youden's threshold
  if (!(b1 > 0)) {
    std::ostringstream s;
    s << "the fitted slope b1 = " << b1
      << " is not positive: confidence does not rise with success on these " << n << " replays ("
      << t.num_success << " successes, " << t.num_failure << " failures, ROC AUC " << t.auc
      << "), so no operating point delta can be trusted; refusing to fit delta";
    ThrowInputError("", "delta", s.str());
  }
  // clamped so that δ stays finite in files (C itself is at most 1 / D_min = 1e9)
  const double log_delta =
      std::clamp(mean + scale * (-b0 / b1), std::log(kMinConfidence), std::log(1e12));
  t.delta = std::exp(log_delta);
  t.youden_threshold = YoudenThreshold(confidences, success, &t.youden_j);
  return t;
}

}  // namespace sagat::assessment
