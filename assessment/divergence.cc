#include "sagat/assessment/divergence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sagat/assessment/internal/confidence.h"
#include "sagat/common/error.h"
#include "sagat/common/fields.h"

namespace sagat::assessment {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The k-th smallest (1-based) of the squared distances from `p` to the rows of `set`, skipping
// row `skip` (−1: none). `scratch` is resized as needed.
double KthSquaredDistance(const Eigen::Ref<const Eigen::MatrixXd>& set,
                          const Eigen::Ref<const Eigen::RowVectorXd>& p, int k, Eigen::Index skip,
                          std::vector<double>* scratch) {
  scratch->clear();
  for (Eigen::Index j = 0; j < set.rows(); ++j) {
    if (j == skip) continue;
    scratch->push_back((set.row(j) - p).squaredNorm());
  }
  std::nth_element(scratch->begin(), scratch->begin() + (k - 1), scratch->end());
  return (*scratch)[k - 1];
}

void CheckFinite(const Eigen::Ref<const Eigen::MatrixXd>& m, const char* name) {
  if (!m.allFinite()) ThrowInputError("", name, "holds a value that is not finite");
}

}  // namespace

double CalcKlDivergence(const Eigen::Ref<const Eigen::VectorXd>& alpha,
                        const Eigen::Ref<const Eigen::VectorXd>& alpha_bar) {
  SAGAT_THROW_UNLESS(alpha.size() == alpha_bar.size(), alpha_bar.size());
  SAGAT_THROW_UNLESS(alpha.size() > 0, alpha.size());
  double d = 0;
  // sum in index order (deterministic); 0 log 0 = 0
  for (Eigen::Index i = 0; i < alpha.size(); ++i) {
    const double a = alpha[i], b = alpha_bar[i];
    SAGAT_THROW_UNLESS(a >= 0 && std::isfinite(a), a);
    SAGAT_THROW_UNLESS(b >= 0 && std::isfinite(b), b);
    if (a == 0) continue;
    if (b == 0) return kInfinity;
    d += a * std::log(a / b);
  }
  return d;
}

bool KnnKlOptions::IsValid(std::string* error) const {
  if (k < 1) {
    if (error) *error = "field 'k': must be at least 1, got " + std::to_string(k);
    return false;
  }
  if (!(min_distance > 0 && std::isfinite(min_distance))) {
    if (error) {
      std::ostringstream s;
      s << "field 'min_distance': must be positive and finite, got " << min_distance;
      *error = s.str();
    }
    return false;
  }
  return true;
}

double CalcKnnKlDivergence(const Eigen::Ref<const Eigen::MatrixXd>& x,
                           const Eigen::Ref<const Eigen::MatrixXd>& y,
                           const KnnKlOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("k-NN KL options: " + error);
  const Eigen::Index n = x.rows(), m = y.rows(), d = x.cols();
  SAGAT_THROW_UNLESS(y.cols() == d, y.cols());
  SAGAT_THROW_UNLESS(d > 0, d);
  SAGAT_THROW_UNLESS(n >= options.k + 1, n);
  SAGAT_THROW_UNLESS(m >= options.k, m);
  CheckFinite(x, "x");
  CheckFinite(y, "y");
  const double floor2 = options.min_distance * options.min_distance;
  std::vector<double> scratch;
  scratch.reserve(static_cast<size_t>(std::max(n, m)));
  double sum = 0;
  // Σ_i log(ν_k / ρ_k) = ½ Σ_i log(ν_k² / ρ_k²), in index order
  for (Eigen::Index i = 0; i < n; ++i) {
    const double rho2 = std::max(floor2, KthSquaredDistance(x, x.row(i), options.k, i, &scratch));
    const double nu2 = std::max(floor2, KthSquaredDistance(y, x.row(i), options.k, -1, &scratch));
    sum += 0.5 * std::log(nu2 / rho2);
  }
  return static_cast<double>(d) / static_cast<double>(n) * sum +
         std::log(static_cast<double>(m) / static_cast<double>(n - 1));
}

const char* DivergenceKindName(DivergenceKind kind) {
  switch (kind) {
    case DivergenceKind::kDiscrete:
      return "discrete";
    case DivergenceKind::kKnn:
      return "knn";
  }
  return "?";
}

DivergenceKind ParseDivergenceKind(const std::string& name, const std::string& what) {
  if (name == "discrete") return DivergenceKind::kDiscrete;
  if (name == "knn") return DivergenceKind::kKnn;
  ThrowInputError("", what, "unknown divergence '" + name + "' (expected discrete or knn)");
}

bool ConfidenceOptions::IsValid(std::string* error) const {
  if (divergence != DivergenceKind::kDiscrete && divergence != DivergenceKind::kKnn) {
    if (error) *error = "field 'divergence': unknown kind";
    return false;
  }
  std::string knn_error;
  if (!knn.IsValid(&knn_error)) {
    if (error) *error = "knn: " + knn_error;
    return false;
  }
  if (!(min_divergence > 0 && std::isfinite(min_divergence))) {
    if (error) {
      std::ostringstream s;
      s << "field 'min_divergence': must be positive and finite, got " << min_divergence;
      *error = s.str();
    }
    return false;
  }
  if (!(reference_divergence >= 0 && std::isfinite(reference_divergence))) {
    if (error) {
      std::ostringstream s;
      s << "field 'reference_divergence': must be ≥ 0 and finite, got " << reference_divergence;
      *error = s.str();
    }
    return false;
  }
  return true;
}

double ConfidenceOfDivergence(double d, const ConfidenceOptions& options) {
  if (options.reference_divergence > 0)
    return 1.0 / (1.0 + std::max(d, 0.0) / options.reference_divergence);
  return 1.0 / std::max(d, options.min_divergence);
}

void ConfidenceOptions::Validate(const std::string& what) const {
  std::string error;
  if (!IsValid(&error)) throw InputError(what + ": " + error);
}

bool operator==(const ConfidenceOptions& a, const ConfidenceOptions& b) {
  return FieldsEqual(a, b);
}

double CalcDivergence(const Outcome& alpha, const Outcome& alpha_bar,
                      const ConfidenceOptions& options) {
  if (options.divergence == DivergenceKind::kKnn)
    return CalcKnnKlDivergence(alpha.states, alpha_bar.states, options.knn);
  return CalcKlDivergence(alpha.distribution, alpha_bar.distribution);
}

Confidence CalcConfidence(const std::vector<Outcome>& successes, const Outcome& candidate,
                          const ConfidenceOptions& options) {
  return internal::CalcConfidenceOver(
      successes.size(), [&](size_t j) -> const Outcome& { return successes[j]; }, candidate,
      options);
}

}  // namespace sagat::assessment
