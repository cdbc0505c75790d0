#pragma once
// The basis functions of both DMP kinds, shared by evaluation and fitting so they cannot
// drift apart.

#include <algorithm>
#include <cmath>

#include "sagat/dmp/dmp_policy.h"

namespace sagat::dmp::internal {

// Zero-weight basis functions continuing the discrete centres past u = 1 (t = τ).
inline constexpr int kNumTrailingBasis = 3;
// The discrete forcing ends at u = 1; this much past it (rounding of exp and log) still counts.
inline constexpr double kEndTolerance = 1e-9;

// Calls visit(i, ψ_i) for the basis functions at `phase` that matter (discrete: the centres
// within 8σ of the nearest; the others are zero to 1e-14 and are not visited) and returns
// gate / Σ_i ψ_i, so
// that the forcing term is a ⊙ (factor · Σ_i w_i ψ_i). The ψ_i are scaled so that the nearest
// centre has ψ = 1 (this cancels in the normalised sum and avoids underflow far past τ).
//  discrete: Gaussians in u = −ln(x)/α_x, centres i/(n−1), σ = width/(n−1), gate x, plus
//    kNumTrailingBasis zero-weight Gaussians past u = 1 in the normalising sum; past u = 1
//    (the end of the motion) nothing is visited and the factor is 0, so f = 0 there;
//  rhythmic: von Mises exp(h (cos(φ − c_i) − 1)), c_i = 2π i/n, h = 1/(width·2π/n)², gate 1.
template <typename Visit>
double VisitBasis(DmpKind kind, int n, double width, double alpha_x, double phase, Visit&& visit) {
  double total = 0;
  if (kind == DmpKind::kDiscrete) {
    const double x = std::max(phase, 1e-300);
    const double u = -std::log(x) / alpha_x;
    if (u > 1.0 + kEndTolerance) return 0.0;
    const double spacing = 1.0 / (n - 1);
    const double inv_two_var = 0.5 / (width * spacing * width * spacing);
    const int last = n - 1 + kNumTrailingBasis;
    const int nearest_index =
        static_cast<int>(std::clamp(std::round(u / spacing), 0.0, static_cast<double>(last)));
    const double nearest = nearest_index * spacing;
    const double e_max = -(u - nearest) * (u - nearest) * inv_two_var;
    // only centres within 8σ of the nearest: the others weigh < exp(−32) ≈ 1e-14 of it
    const int reach = static_cast<int>(std::ceil(8.0 * width));
    const int begin = std::max(0, nearest_index - reach);
    const int end = std::min(last, nearest_index + reach);
    for (int i = begin; i <= end; ++i) {
      const double d = u - i * spacing;
      const double psi = std::exp(-d * d * inv_two_var - e_max);
      if (i < n) visit(i, psi);
      total += psi;
    }
    return x / total;
  }
  const double spacing = 2.0 * M_PI / n;
  const double h = 1.0 / (width * spacing * width * spacing);
  const double nearest = std::round(phase / spacing) * spacing;
  const double e_max = h * (std::cos(phase - nearest) - 1.0);
  for (int i = 0; i < n; ++i) {
    const double psi = std::exp(h * (std::cos(phase - i * spacing) - 1.0) - e_max);
    visit(i, psi);
    total += psi;
  }
  return 1.0 / total;
}

}  // namespace sagat::dmp::internal
