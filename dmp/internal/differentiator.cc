#include "sagat/dmp/internal/differentiator.h"

#include <algorithm>

#include <Eigen/QR>

#include "sagat/common/error.h"

namespace sagat::dmp::internal {

LocalPolynomialKernel CalcLocalPolynomialKernel(const std::vector<double>& t, int i,
                                                int half_window, int degree) {
  const int n = static_cast<int>(t.size());
  SAGAT_DEMAND(degree >= 2 && n >= degree + 1 && i >= 0 && i < n);
  // window of 2k + 1 samples around i, shifted inward at the ends
  const int m = std::min(n, 2 * half_window + 1);
  const int first = std::clamp(i - m / 2, 0, n - m);
  // centred, scaled times for a well-conditioned Vandermonde matrix
  double scale = 0;
  for (int j = first; j < first + m; ++j) scale = std::max(scale, std::abs(t[j] - t[i]));
  Eigen::MatrixXd V(m, degree + 1);
  for (int j = 0; j < m; ++j) {
    const double s = (t[first + j] - t[i]) / scale;
    double power = 1;
    for (int p = 0; p <= degree; ++p) {
      V(j, p) = power;
      power *= s;
    }
  }
  // least-squares coefficients c = V⁺ y; value c0, slope c1/scale, curvature 2 c2/scale²
  const Eigen::MatrixXd pinv = V.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(m, m));
  LocalPolynomialKernel kernel;
  kernel.first = first;
  kernel.weights.resize(3, m);
  kernel.weights.row(0) = pinv.row(0);
  kernel.weights.row(1) = pinv.row(1) / scale;
  kernel.weights.row(2) = 2.0 * pinv.row(2) / (scale * scale);
  return kernel;
}

void SmoothDerivatives(const std::vector<double>& t, const Eigen::MatrixXd& y, int half_window,
                       int degree, Eigen::MatrixXd* value, Eigen::MatrixXd* first,
                       Eigen::MatrixXd* second) {
  const int n = static_cast<int>(t.size());
  SAGAT_DEMAND(y.rows() == n);
  value->resize(n, y.cols());
  first->resize(n, y.cols());
  second->resize(n, y.cols());
  for (int i = 0; i < n; ++i) {
    const LocalPolynomialKernel k = CalcLocalPolynomialKernel(t, i, half_window, degree);
    const auto window = y.middleRows(k.first, k.weights.cols());
    value->row(i) = k.weights.row(0) * window;
    first->row(i) = k.weights.row(1) * window;
    second->row(i) = k.weights.row(2) * window;
  }
}

}  // namespace sagat::dmp::internal
