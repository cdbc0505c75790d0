#include "sagat/assessment/threshold.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sagat/common/error.h"

namespace sagat::assessment {
namespace {

TEST(RocAuc, IsOneForAPerfectRankingAndZeroForAReversedOne) {
  EXPECT_EQ(CalcRocAuc({1, 2, 3, 4}, {false, false, true, true}), 1.0);
  EXPECT_EQ(CalcRocAuc({1, 2, 3, 4}, {true, true, false, false}), 0.0);
}

TEST(RocAuc, CountsTiesAsHalf) {
  EXPECT_EQ(CalcRocAuc({5, 5, 5, 5}, {true, false, true, false}), 0.5);
  // one positive tied with one of two negatives and above the other: (1 + 0.5) / 2
  EXPECT_EQ(CalcRocAuc({2, 2, 1}, {true, false, false}), 0.75);
}

TEST(RocAuc, MatchesTheMannWhitneyCountOfAMixedRanking) {
  // positives 0.9, 0.6, 0.4; negatives 0.7, 0.3: pairs won 2 + 1 + 1 = 4 of 6
  EXPECT_DOUBLE_EQ(CalcRocAuc({0.9, 0.7, 0.6, 0.4, 0.3}, {true, false, true, true, false}),
                   4.0 / 6.0);
}

TEST(RocAuc, NeedsBothClasses) {
  try {
    CalcRocAuc({1, 2}, {true, true});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least one success and one failure"),
              std::string::npos);
  }
}

TEST(FitThreshold, SeparatesSeparableDataWithAFiniteModel) {
  // failures at C ≤ 2, successes at C ≥ 8 (the paper's 9 replays: 6 good, 3 bad)
  const std::vector<double> c = {0.5, 1.2, 2.0, 8.0, 10.0, 15.0, 30.0, 60.0, 100.0};
  const std::vector<bool> y = {false, false, false, true, true, true, true, true, true};
  const ConfidenceThreshold t = FitThreshold(c, y);
  EXPECT_TRUE(std::isfinite(t.intercept));
  EXPECT_TRUE(std::isfinite(t.slope));
  EXPECT_GT(t.slope, 0);
  EXPECT_GT(t.delta, 2.0);
  EXPECT_LT(t.delta, 8.0);
  for (size_t i = 0; i < c.size(); ++i) EXPECT_EQ(t.Accepts(c[i]), y[i]) << c[i];
  EXPECT_NEAR(t.CalcProbability(t.delta), 0.5, 1e-9);
  EXPECT_EQ(t.auc, 1.0);
  EXPECT_EQ(t.youden_j, 1.0);
  EXPECT_GT(t.youden_threshold, 2.0);
  EXPECT_LT(t.youden_threshold, 8.0);
  EXPECT_EQ(t.num_success, 6);
  EXPECT_EQ(t.num_failure, 3);
  EXPECT_LT(t.iterations, 100);
}

TEST(FitThreshold, AStrongerPenaltyGivesAFlatterSlope) {
  const std::vector<double> c = {0.5, 1.2, 2.0, 8.0, 10.0, 15.0};
  const std::vector<bool> y = {false, false, false, true, true, true};
  ThresholdOptions weak, strong;
  weak.l2 = 1e-3;
  strong.l2 = 1.0;
  EXPECT_GT(FitThreshold(c, y, weak).slope, FitThreshold(c, y, strong).slope);
}

TEST(FitThreshold, OverlappingDataGivesAnOperatingPointInsideTheOverlap) {
  const std::vector<double> c = {1, 2, 3, 4, 5, 6, 7, 8};
  const std::vector<bool> y = {false, false, true, false, true, false, true, true};
  const ConfidenceThreshold t = FitThreshold(c, y);
  EXPECT_GT(t.delta, 1.0);
  EXPECT_LT(t.delta, 8.0);
  EXPECT_LT(t.auc, 1.0);
  EXPECT_GT(t.auc, 0.5);
}

TEST(FitThreshold, IsBitIdenticalOnTheSameInputs) {
  const std::vector<double> c = {0.5, 1.2, 2.0, 8.0, 10.0, 15.0};
  const std::vector<bool> y = {false, true, false, true, false, true};
  EXPECT_TRUE(FitThreshold(c, y) == FitThreshold(c, y));
}

TEST(FitThreshold, ZeroConfidencesAreFlooredNotFatal) {
  const std::vector<double> c = {0.0, 0.0, 5.0, 6.0};
  const std::vector<bool> y = {false, false, true, true};
  const ConfidenceThreshold t = FitThreshold(c, y);
  EXPECT_TRUE(std::isfinite(t.delta));
  EXPECT_TRUE(t.Accepts(5.0));
  EXPECT_FALSE(t.Accepts(0.0));
}

TEST(FitThreshold, RefusesANegativeSlopeWithAMessage) {
  // confidence falls with success: no operating point to trust
  const std::vector<double> c = {1, 2, 3, 4, 5, 6};
  const std::vector<bool> y = {true, true, false, true, false, false};
  try {
    FitThreshold(c, y);
    FAIL() << "a negative slope was fitted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("is not positive"), std::string::npos) << what;
    EXPECT_NE(what.find("refusing to fit delta"), std::string::npos) << what;
    EXPECT_NE(what.find("3 successes, 3 failures"), std::string::npos) << what;
  }
}

TEST(AucInterval, BracketsTheAucAndIsDeterministic) {
  std::vector<double> c;
  std::vector<bool> y;
  for (int i = 0; i < 20; ++i) {
    c.push_back(i);
    y.push_back(i % 3 != 0 && i > 4);  // mostly ordered, not perfectly
  }
  const double auc = CalcRocAuc(c, y);
  double low = 0, high = 0, low2 = 0, high2 = 0;
  CalcAucInterval(c, y, 1000, 0.95, 7, &low, &high);
  CalcAucInterval(c, y, 1000, 0.95, 7, &low2, &high2);
  EXPECT_LE(low, auc);
  EXPECT_GE(high, auc);
  EXPECT_LT(low, high);
  EXPECT_EQ(low, low2);
  EXPECT_EQ(high, high2);
  // a perfect ranking stays perfect in every resample
  CalcAucInterval({1, 2, 3, 4}, {false, false, true, true}, 200, 0.95, 1, &low, &high);
  EXPECT_EQ(low, 1.0);
  EXPECT_EQ(high, 1.0);
}

TEST(FitThreshold, StoresTheAucInterval) {
  const std::vector<double> c = {0.1, 0.2, 0.3, 0.35, 0.5, 0.6, 0.7, 0.8};
  const std::vector<bool> y = {false, false, true, false, true, false, true, true};
  const ConfidenceThreshold t = FitThreshold(c, y);
  EXPECT_LE(t.auc_low, t.auc);
  EXPECT_GE(t.auc_high, t.auc);
  EXPECT_GT(t.slope, 0);
}

TEST(FitThreshold, OneClassOrBadInputIsAnInputError) {
  EXPECT_THROW(FitThreshold({1, 2}, {true, true}), InputError);
  EXPECT_THROW(FitThreshold({1, 2}, {true}), InputError);
  EXPECT_THROW(FitThreshold({-1, 2}, {true, false}), InputError);
  ThresholdOptions bad;
  bad.l2 = -1;
  EXPECT_THROW(FitThreshold({1, 2}, {true, false}, bad), InputError);
}

}  // namespace
}  // namespace sagat::assessment
