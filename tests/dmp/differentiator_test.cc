#include "sagat/dmp/internal/differentiator.h"

#include <cmath>

#include <gtest/gtest.h>

namespace sagat::dmp::internal {
namespace {

// A local polynomial of degree 4 is exact for quartics, at non-uniform times and at the ends.
TEST(Differentiator, ExactForPolynomialsAtNonUniformTimes) {
  std::vector<double> t;
  for (int i = 0; i < 60; ++i) t.push_back(0.05 * i + 0.01 * std::sin(3.0 * i));
  Eigen::MatrixXd y(t.size(), 1);
  for (size_t i = 0; i < t.size(); ++i)
    y(i, 0) = 1 - 2 * t[i] + 3 * std::pow(t[i], 3) - std::pow(t[i], 4);
  Eigen::MatrixXd value, first, second;
  SmoothDerivatives(t, y, 5, 4, &value, &first, &second);
  for (size_t i = 0; i < t.size(); ++i) {
    const double s = t[i];
    EXPECT_NEAR(value(i, 0), y(i, 0), 1e-9);
    EXPECT_NEAR(first(i, 0), -2 + 9 * s * s - 4 * s * s * s, 1e-8);
    EXPECT_NEAR(second(i, 0), 18 * s - 12 * s * s, 1e-6);
  }
}

// Noise is smoothed: the derivative of a noisy line is close to the slope.
TEST(Differentiator, SmoothsNoise) {
  std::vector<double> t;
  Eigen::MatrixXd y(200, 1);
  for (int i = 0; i < 200; ++i) {
    t.push_back(0.01 * i);
    y(i, 0) = 2.0 * t.back() + 1e-4 * ((i * 7919) % 13 - 6) / 6.0;  // deterministic "noise"
  }
  Eigen::MatrixXd value, first, second;
  SmoothDerivatives(t, y, 10, 2, &value, &first, &second);
  for (int i = 10; i < 190; ++i) EXPECT_NEAR(first(i, 0), 2.0, 0.02);
}

}  // namespace
}  // namespace sagat::dmp::internal
