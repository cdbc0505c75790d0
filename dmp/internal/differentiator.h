#pragma once
// Smoothing differentiator for sampled signals at arbitrary (non-uniform) times: a local
// least-squares polynomial (Savitzky–Golay generalised to non-uniform sampling).

#include <vector>

#include <Eigen/Core>

namespace sagat::dmp::internal {

// Filter weights for one sample i: rows 0, 1, 2 give the smoothed value, first and second
// derivative at t[i] as weights · Y over the window samples first .. first + cols − 1.
struct LocalPolynomialKernel {
  int first = 0;
  Eigen::Matrix<double, 3, Eigen::Dynamic> weights;
};

// The kernel at sample i: a polynomial of `degree` fitted to the 2·half_window + 1 samples
// nearest i (the window shifts inward at the ends; it shrinks to all samples if fewer).
// @pre t strictly increasing, t.size() >= degree + 1, degree >= 2.
LocalPolynomialKernel CalcLocalPolynomialKernel(const std::vector<double>& t, int i,
                                                int half_window, int degree);

// Smoothed values, first and second derivatives of every column of y (n × d) at the times t.
void SmoothDerivatives(const std::vector<double>& t, const Eigen::MatrixXd& y, int half_window,
                       int degree, Eigen::MatrixXd* value, Eigen::MatrixXd* first,
                       Eigen::MatrixXd* second);

}  // namespace sagat::dmp::internal
