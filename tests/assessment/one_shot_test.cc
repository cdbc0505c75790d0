#include "sagat/assessment/one_shot.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sagat/common/error.h"

namespace sagat::assessment {
namespace {

constexpr double kPi = 3.14159265358979323846;

Pose At(double x, double y, double z,
        const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return MakePose(Eigen::Vector3d(x, y, z), q);
}

Eigen::Quaterniond About(const Eigen::Vector3d& axis, double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

scenarios::GraspCandidate Candidate(const std::string& id, const Pose& X_OG) {
  scenarios::GraspCandidate c;
  c.id = id;
  c.X_OG = X_OG;
  return c;
}

TEST(RegionTransform, IsTheGraspInTheRegionFrame) {
  scenarios::OrientedBox region;
  region.X_OB = At(0.07, 0, 0.05, About(Eigen::Vector3d::UnitZ(), kPi / 2));
  const Pose X_OG = At(0.07, 0.01, 0.05);
  const Pose X_RG = CalcRegionTransform(region, X_OG);
  // +y_O is +x_R after a quarter turn about z
  EXPECT_TRUE(X_RG.translation().isApprox(Eigen::Vector3d(0.01, 0, 0), 1e-12));
  EXPECT_TRUE((region.X_OB * X_RG).isApprox(X_OG, 1e-12));
  EXPECT_TRUE(region.Contains(X_OG.translation()));
  EXPECT_FALSE(region.Contains(Eigen::Vector3d(0.07, 0.05, 0.05)));
}

TEST(TransformDistance, NormalisesPositionByTheRegionHalfSizes) {
  const Eigen::Vector3d h(0.01, 0.02, 0.04);
  // one half-size away along any axis is a distance of 1
  EXPECT_NEAR(CalcTransformDistance(At(0, 0, 0), At(0.01, 0, 0), h), 1.0, 1e-12);
  EXPECT_NEAR(CalcTransformDistance(At(0, 0, 0), At(0, 0.02, 0), h), 1.0, 1e-12);
  EXPECT_NEAR(CalcTransformDistance(At(0, 0, 0), At(0, 0, 0.04), h), 1.0, 1e-12);
  EXPECT_NEAR(CalcTransformDistance(At(0, 0, 0), At(0.01, 0.02, 0), h), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(CalcTransformDistance(At(0.1, 0.2, 0.3), At(0.1, 0.2, 0.3), h), 0.0);
}

TEST(TransformDistance, WeighsTheAngleOverPi) {
  const Eigen::Vector3d h(0.01, 0.01, 0.01);
  const Pose a = At(0, 0, 0);
  EXPECT_NEAR(CalcTransformDistance(a, At(0, 0, 0, About(Eigen::Vector3d::UnitX(), kPi / 2)), h),
              0.5, 1e-12);
  OneShotOptions w2;
  w2.rotation_weight = 2;
  EXPECT_NEAR(
      CalcTransformDistance(a, At(0, 0, 0, About(Eigen::Vector3d::UnitX(), kPi / 2)), h, w2), 1.0,
      1e-12);
}

TEST(TransformDistance, ARollByPiAboutTheApproachAxisIsTheSameGrasp) {
  const Eigen::Vector3d h(0.01, 0.01, 0.01);
  // the shipped handle pinch and its flipped twin (rolled by π about z_G)
  const Pose handle =
      At(0.07, 0, 0.0475, QuaternionFromXyzw(0, -0.7071067811865476, 0, 0.7071067811865476));
  const Pose flipped =
      At(0.07, 0, 0.0475, QuaternionFromXyzw(-0.7071067811865476, 0, 0.7071067811865476, 0));
  EXPECT_NEAR(CalcTransformDistance(handle, flipped, h), 0.0, 1e-9);
  OneShotOptions strict;
  strict.roll_symmetric = false;
  EXPECT_NEAR(CalcTransformDistance(handle, flipped, h, strict), 1.0, 1e-9);
  // a roll of π/2 is not symmetric: a quarter turn either way
  const Pose quarter = handle * At(0, 0, 0, About(Eigen::Vector3d::UnitZ(), kPi / 2));
  EXPECT_NEAR(CalcTransformDistance(handle, quarter, h), 0.5, 1e-9);
  // π about another axis is not the symmetry
  const Pose pitched = handle * At(0, 0, 0, About(Eigen::Vector3d::UnitX(), kPi));
  EXPECT_NEAR(CalcTransformDistance(handle, pitched, h), 1.0, 1e-9);
}

TEST(TransformDistance, RefusesANonPositiveHalfSize) {
  EXPECT_THROW(CalcTransformDistance(At(0, 0, 0), At(0, 0, 0), Eigen::Vector3d(0.01, 0, 0.01)),
               InputError);
}

TEST(RankExperiences, PutsSuccessesFirstThenConfidenceThenId) {
  const std::vector<ExperiencedGrasp> ranked = RankExperiences({{"c", Pose::Identity(), 50, false},
                                                                {"b", Pose::Identity(), 5, true},
                                                                {"a", Pose::Identity(), 5, true},
                                                                {"d", Pose::Identity(), 9, true}});
  ASSERT_EQ(ranked.size(), 4u);
  EXPECT_EQ(ranked[0].id, "d");
  EXPECT_EQ(ranked[1].id, "a");
  EXPECT_EQ(ranked[2].id, "b");
  EXPECT_EQ(ranked[3].id, "c");
}

TEST(OrderCandidates, PutsTheCandidateNearestTheBestExperienceFirst) {
  scenarios::OrientedBox region;
  region.half_size << 0.01, 0.01, 0.01;
  const std::vector<ExperiencedGrasp> R = {{"best", At(0.005, 0, 0), 20, true},
                                           {"second", At(-0.005, 0, 0), 10, true},
                                           {"failed", At(0, 0.008, 0), 0.1, false}};
  const std::vector<scenarios::GraspCandidate> candidates = {
      Candidate("near_second", At(-0.004, 0, 0)), Candidate("near_best", At(0.004, 0, 0)),
      Candidate("near_failed", At(0, 0.008, 0)),
      Candidate("rotated_best", At(0.005, 0, 0, About(Eigen::Vector3d::UnitX(), 1.0)))};
  const std::vector<OrderedCandidate> order = OrderCandidates(candidates, region, R);
  ASSERT_EQ(order.size(), 4u);
  EXPECT_EQ(order[0].grasp.id, "near_best");
  EXPECT_EQ(order[0].index, 1);
  ASSERT_EQ(order[0].distances.size(), 2u);  // the two successful entries only
  EXPECT_NEAR(order[0].distances[0], 0.1, 1e-9);
  EXPECT_EQ(order[1].grasp.id, "rotated_best");  // 1/π ≈ 0.32 from the best
  EXPECT_EQ(order[2].grasp.id, "near_second");   // 0.9 from the best
  EXPECT_EQ(order[3].grasp.id, "near_failed");   // √(0.5² + 0.8²) ≈ 0.94 from the best
}

TEST(OrderCandidates, BreaksTiesByIdThenInputPosition) {
  scenarios::OrientedBox region;  // the default box: 2 cm half sizes at O
  const std::vector<ExperiencedGrasp> R = {{"best", At(0, 0, 0), 20, true}};
  const std::vector<scenarios::GraspCandidate> candidates = {Candidate("b", At(0.01, 0, 0)),
                                                             Candidate("a", At(0, 0.01, 0)),
                                                             Candidate("a", At(0, 0, 0.01))};
  const std::vector<OrderedCandidate> order = OrderCandidates(candidates, region, R);
  EXPECT_EQ(order[0].grasp.id, "a");
  EXPECT_EQ(order[0].index, 1);
  EXPECT_EQ(order[1].index, 2);
  EXPECT_EQ(order[2].grasp.id, "b");
}

TEST(OrderCandidates, RefusesAnInvalidRegion) {
  scenarios::OrientedBox region;
  region.half_size << 0.01, 0, 0.01;
  try {
    OrderCandidates({Candidate("a", At(0, 0, 0))}, region, {});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grasp region: field 'half_size'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sagat::assessment
