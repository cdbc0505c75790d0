#include "sagat/assessment/divergence.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "tests/assessment/test_outcomes.h"

namespace sagat::assessment {
namespace {

using testing::PourTrack;

Eigen::VectorXd Dist(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (const double x : values) v[i++] = x;
  return v;
}

TEST(KlDivergence, IsZeroForEqualDistributions) {
  const Eigen::VectorXd a = Dist({0.1, 0.2, 0.3, 0.4});
  EXPECT_EQ(CalcKlDivergence(a, a), 0.0);
  const Outcome o = CalcOutcome(PourTrack(60, 1.0), OutcomeParams{});
  EXPECT_EQ(CalcKlDivergence(o.distribution, o.distribution), 0.0);
}

TEST(KlDivergence, IsNonNegativeOnRandomDistributions) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd a(16), b(16);
    for (int i = 0; i < 16; ++i) {
      a[i] = u(rng);
      b[i] = u(rng);
    }
    a /= a.sum();
    b /= b.sum();
    EXPECT_GE(CalcKlDivergence(a, b), 0.0);
  }
}

TEST(KlDivergence, MatchesAHandComputedValue) {
  const Eigen::VectorXd a = Dist({0.5, 0.5});
  const Eigen::VectorXd b = Dist({0.25, 0.75});
  EXPECT_NEAR(CalcKlDivergence(a, b), 0.5 * std::log(2.0) + 0.5 * std::log(2.0 / 3.0), 1e-15);
}

TEST(KlDivergence, EmptyBinsAreInfiniteRawAndFiniteSmoothed) {
  const Eigen::VectorXd a = Dist({0.5, 0.5, 0.0});
  const Eigen::VectorXd b = Dist({1.0, 0.0, 0.0});
  EXPECT_EQ(CalcKlDivergence(b, a), std::log(2.0));  // α(i) = 0 terms vanish
  EXPECT_TRUE(std::isinf(CalcKlDivergence(a, b)));
  const double d = CalcKlDivergence(SmoothDistribution(a, 1e-3), SmoothDistribution(b, 1e-3));
  EXPECT_TRUE(std::isfinite(d));
  EXPECT_GT(d, 0.0);
  // and the smoothed penalty is bounded by log((1 + n ε) / ε)
  EXPECT_LT(d, std::log((1 + 3e-3) / 1e-3));
}

TEST(KlDivergence, SizeMismatchIsAnInputError) {
  EXPECT_THROW(CalcKlDivergence(Dist({0.5, 0.5}), Dist({1.0})), InputError);
  EXPECT_THROW(CalcKlDivergence(Dist({1.5, -0.5}), Dist({0.5, 0.5})), InputError);
}

// KL(N(0, I) ‖ N(μ, σ² I)) in d dimensions.
double GaussianKl(int d, double mu_norm2, double sigma2) {
  return 0.5 * (d / sigma2 + mu_norm2 / sigma2 - d + d * std::log(sigma2));
}

Eigen::MatrixXd GaussianSamples(int n, int d, double mean0, double sigma, std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd x(n, d);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < d; ++j) x(i, j) = (j == 0 ? mean0 : 0.0) + sigma * normal(*rng);
  }
  return x;
}

TEST(KnnKlDivergence, EstimatesTheKlOfTwoGaussiansWithin10Percent) {
  std::mt19937_64 rng(42);
  const int n = 2000, d = 2;
  const Eigen::MatrixXd x = GaussianSamples(n, d, 0.0, 1.0, &rng);
  const Eigen::MatrixXd y_shift = GaussianSamples(n, d, 1.0, 1.0, &rng);
  const Eigen::MatrixXd y_wide = GaussianSamples(n, d, 0.0, std::sqrt(2.0), &rng);
  const double shift = GaussianKl(d, 1.0, 1.0);  // 0.5
  const double wide = GaussianKl(d, 0.0, 2.0);   // log 2 − 1/2 ≈ 0.193
  EXPECT_NEAR(CalcKnnKlDivergence(x, y_shift), shift, 0.1 * shift);
  KnnKlOptions k5;
  k5.k = 5;
  EXPECT_NEAR(CalcKnnKlDivergence(x, y_shift, k5), shift, 0.1 * shift);
  EXPECT_NEAR(CalcKnnKlDivergence(x, y_wide, k5), wide, 0.1 * wide + 0.02);
}

TEST(KnnKlDivergence, RepeatedStatesAreGuardedAndFinite) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(10, 3);  // all identical: ρ = 0
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(12, 3);
  const double d = CalcKnnKlDivergence(x, y);
  EXPECT_TRUE(std::isfinite(d));
  EXPECT_NEAR(d, std::log(12.0 / 9.0), 1e-12);  // the ratios are floor / floor = 1
}

TEST(KnnKlDivergence, TooFewSamplesOrOtherDimensionsAreInputErrors) {
  EXPECT_THROW(CalcKnnKlDivergence(Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(5, 2)),
               InputError);
  EXPECT_THROW(CalcKnnKlDivergence(Eigen::MatrixXd::Zero(5, 2), Eigen::MatrixXd::Zero(5, 3)),
               InputError);
  KnnKlOptions bad;
  bad.k = 0;
  EXPECT_THROW(CalcKnnKlDivergence(Eigen::MatrixXd::Zero(5, 2), Eigen::MatrixXd::Zero(5, 2), bad),
               InputError);
}

TEST(Confidence, RanksCraftedOutcomesByLikeness) {
  const OutcomeParams p;
  const std::vector<Outcome> library = {CalcOutcome(PourTrack(60, 1.0), p),
                                        CalcOutcome(PourTrack(70, 1.1), p)};
  const ConfidenceOptions options;
  // a near copy, a moderate change and an upside-down-like change (a different tilt and path)
  const double near =
      CalcConfidence(library, CalcOutcome(PourTrack(62, 1.0), p), options).confidence;
  const double mid =
      CalcConfidence(library, CalcOutcome(PourTrack(120, 0.5), p), options).confidence;
  const double far =
      CalcConfidence(library, CalcOutcome(PourTrack(-80, -1.4), p), options).confidence;
  EXPECT_GT(near, mid);
  EXPECT_GT(mid, far);
  EXPECT_GT(far, 0.0);
}

TEST(Confidence, IsTheMaximumOfInverseKlOverTheLibrary) {
  const OutcomeParams p;
  const std::vector<Outcome> library = {CalcOutcome(PourTrack(0, 0.0), p),
                                        CalcOutcome(PourTrack(60, 1.0), p)};
  const Outcome candidate = CalcOutcome(PourTrack(61, 1.0), p);
  const Confidence c = CalcConfidence(library, candidate, ConfidenceOptions{});
  ASSERT_EQ(c.kl.size(), 2u);
  EXPECT_EQ(c.best, 1);
  EXPECT_EQ(c.confidence, 1.0 / c.kl[1]);
  EXPECT_LT(c.kl[1], c.kl[0]);
  EXPECT_EQ(c.kl[0], CalcKlDivergence(library[0].distribution, candidate.distribution));
}

TEST(Confidence, ZeroDivergenceIsFlooredAtMinDivergence) {
  const Outcome o = CalcOutcome(PourTrack(60, 1.0), OutcomeParams{});
  ConfidenceOptions options;
  EXPECT_DOUBLE_EQ(CalcConfidence({o}, o, options).confidence, 1e9);
  options.min_divergence = 1e-3;
  EXPECT_DOUBLE_EQ(CalcConfidence({o}, o, options).confidence, 1e3);
}

TEST(Confidence, EmptyLibraryOrEmptyOutcomeGivesZero) {
  const Outcome o = CalcOutcome(PourTrack(60, 1.0), OutcomeParams{});
  EXPECT_EQ(CalcConfidence({}, o, ConfidenceOptions{}).confidence, 0.0);
  const Confidence c = CalcConfidence({o}, Outcome{}, ConfidenceOptions{});
  EXPECT_EQ(c.confidence, 0.0);
  EXPECT_EQ(c.best, -1);
  EXPECT_TRUE(std::isinf(c.kl[0]));
}

TEST(Confidence, KnnOptionRanksCraftedOutcomesToo) {
  const OutcomeParams p;
  const std::vector<Outcome> library = {CalcOutcome(PourTrack(60, 1.0), p)};
  ConfidenceOptions options;
  options.divergence = DivergenceKind::kKnn;
  options.knn.k = 3;
  const double near =
      CalcConfidence(library, CalcOutcome(PourTrack(62, 1.0), p), options).confidence;
  const double far =
      CalcConfidence(library, CalcOutcome(PourTrack(-80, -1.4), p), options).confidence;
  EXPECT_GT(near, far);
}

}  // namespace
}  // namespace sagat::assessment
