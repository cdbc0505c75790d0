#pragma once
/// @file
/// The KL divergence between a remembered outcome α and a candidate's ᾱ, and the confidence
/// C(g) of the paper (eqs. 2 and 3).
///
/// Discrete (eq. 2): D(α‖ᾱ) = Σ_i α(i) log(α(i) / ᾱ(i)), the library outcome α as the
/// reference, the candidate's ᾱ as the approximation; terms with α(i) = 0 are 0, a term with
/// α(i) > 0 = ᾱ(i) is +∞ (smoothed outcomes, outcome.h, never have zeros).
///
/// k-nearest-neighbour (Pérez-Cruz 2008, the estimator the paper cites), on the per-frame
/// state vectors x_1…x_n of α and y_1…y_m of ᾱ (dimension d):
///   D̂(α‖ᾱ) = (d / n) Σ_i log(ν_k(i) / ρ_k(i)) + log(m / (n − 1)),
/// ρ_k(i) the Euclidean distance from x_i to its k-th nearest neighbour among the other x,
/// ν_k(i) that to its k-th nearest neighbour among the y. Zero distances (repeated states) are
/// guarded by flooring both at `min_distance` (default 1e-9), so a state repeated in both sets
/// contributes log(1) = 0 rather than 0/0. The estimate may be slightly negative (it is
/// unbiased only asymptotically).
///
/// Confidence (eq. 3): C(g) = max_{α ∈ A} 1 / D(α‖ᾱ), in one of two forms:
///  - raw (reference_divergence = 0, the paper's): C = 1 / max(D, D_min), D_min = 1e-9, so D = 0
///    (ᾱ equal to a stored α) or a negative k-NN estimate gives C = 1e9;
///  - normalised (reference_divergence = D_ref > 0, what `sagat learn` stores):
///      C = 1 / (1 + max(D, 0) / D_ref) ∈ (0, 1],
///    the same ranking as 1 / D (a monotone map of the smallest D), but bounded: D = 0 gives
///    C = 1, not certainty, and δ is a fraction of that scale. D_ref is the training
///    successes' own spread, the median of their leave-one-out smallest D (learning.h), so
///    C = ½ means "as far from A as a typical remembered success is from the others".
/// An empty A or an empty candidate outcome gives C = 0.
///
/// Thread-safety: free functions on values; safe to call from any thread.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/assessment/outcome.h"

namespace sagat::assessment {

/// D(α‖ᾱ) of two discrete distributions of one size (see the file comment). ≥ 0 up to rounding
/// for distributions that each sum to 1; +∞ if ᾱ(i) = 0 < α(i) for some i.
/// @param[in] alpha the reference α (the library's), dim n.
/// @param[in] alpha_bar the candidate's ᾱ, dim n.
/// @throws InputError if the sizes differ or are 0, or an entry is negative or not finite.
double CalcKlDivergence(const Eigen::Ref<const Eigen::VectorXd>& alpha,
                        const Eigen::Ref<const Eigen::VectorXd>& alpha_bar);

/// Options of the k-NN estimator. Value type.
struct KnnKlOptions {
  int k = 1;                   ///< neighbour rank, ≥ 1
  double min_distance = 1e-9;  ///< floor on ρ_k and ν_k, > 0

  bool IsValid(std::string* error) const;  ///< Nullable: error.
};

/// The k-NN estimate D̂(P‖Q) from samples x ~ P (rows of `x`) and y ~ Q (rows of `y`).
/// Deterministic (brute force, O(n (n + m) d)).
/// @param[in] x n × d samples of the reference P, n ≥ k + 1.
/// @param[in] y m × d samples of Q, m ≥ k, same d.
/// @throws InputError if the options are invalid, the dimensions differ, there are too few
///   samples, or a value is not finite.
double CalcKnnKlDivergence(const Eigen::Ref<const Eigen::MatrixXd>& x,
                           const Eigen::Ref<const Eigen::MatrixXd>& y,
                           const KnnKlOptions& options = {});

enum class DivergenceKind {
  kDiscrete,  ///< eq. 2 on the binned distributions
  kKnn,       ///< the k-NN estimator on the per-frame state vectors
};
/// "discrete" or "knn".
const char* DivergenceKindName(DivergenceKind kind);
/// @throws InputError for any other name (naming `what`).
DivergenceKind ParseDivergenceKind(const std::string& name, const std::string& what = "kind");
// the names for the field archives (common/internal/json_fields.h)
inline const char* EnumName(DivergenceKind kind) { return DivergenceKindName(kind); }
inline void ParseEnum(const std::string& name, DivergenceKind* kind) {
  *kind = ParseDivergenceKind(name, "");
}

/// How confidence is computed. Value type, stored in the library.
struct ConfidenceOptions {
  DivergenceKind divergence = DivergenceKind::kDiscrete;
  KnnKlOptions knn;                 ///< for kKnn
  double min_divergence = 1e-9;     ///< D_min > 0: C = 1 / max(D, D_min) (raw form)
  double reference_divergence = 0;  ///< D_ref ≥ 0; > 0: C = 1 / (1 + D / D_ref)

  bool IsValid(std::string* error) const;  ///< Nullable: error.
  /// @throws InputError naming `what` and the first bad field.
  void Validate(const std::string& what = "confidence options") const;

  /// The field list (common/fields.h), with the k-NN options under flat names.
  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("divergence", self.divergence);
    visit("knn_k", self.knn.k);
    visit("knn_min_distance", self.knn.min_distance);
    visit("min_divergence", self.min_divergence);
    visit("reference_divergence", self.reference_divergence);
  }
};

bool operator==(const ConfidenceOptions& a, const ConfidenceOptions& b);

/// C(g) and the divergences it came from. Value type.
struct Confidence {
  double confidence = 0;   ///< C of the file comment; 0 for an empty A or outcome
  std::vector<double> kl;  ///< D(α_j‖ᾱ) for every stored α_j, in A's order (+∞ if empty)
  int best = -1;           ///< the index j of the arg max (lowest D; first on ties); −1 if none
};

/// D(α‖ᾱ) of one stored outcome against a candidate's, by `options.divergence`.
/// @throws InputError if the two outcomes do not fit together (sizes, dimensions).
double CalcDivergence(const Outcome& alpha, const Outcome& alpha_bar,
                      const ConfidenceOptions& options);

/// C of the smallest divergence D (either form of the file comment).
double ConfidenceOfDivergence(double divergence, const ConfidenceOptions& options);

/// C(g) of a candidate outcome ᾱ against the successful outcomes A.
/// @throws InputError if the options are invalid or an outcome does not fit.
Confidence CalcConfidence(const std::vector<Outcome>& successes, const Outcome& candidate,
                          const ConfidenceOptions& options);

}  // namespace sagat::assessment
