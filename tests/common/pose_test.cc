#include "sagat/common/pose.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sagat/common/error.h"

namespace sagat {
namespace {

TEST(Pose, QuaternionFromXyzwUsesRosOrder) {
  const Eigen::Quaterniond q = QuaternionFromXyzw(0.1, 0.2, 0.3, 0.9);
  EXPECT_EQ(q.x(), 0.1);
  EXPECT_EQ(q.y(), 0.2);
  EXPECT_EQ(q.z(), 0.3);
  EXPECT_EQ(q.w(), 0.9);
}

TEST(Pose, RoundTripThroughRosVector) {
  Vector7d v;
  const double s = std::sqrt(0.5);
  v << 0.1, -0.2, 0.3, 0.0, 0.0, s, s;
  const Pose X = PoseFromXyzQxyzw(v);
  EXPECT_TRUE(PoseToXyzQxyzw(X).isApprox(v, 1e-12));
  // 90° about z maps x onto y
  EXPECT_TRUE((X.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(Pose, ParseAcceptsSpacesAndCommas) {
  const Pose X = ParsePose("1, 2 3 0 0 0 1");
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(X.linear().isIdentity(1e-15));
}

TEST(Pose, ParseRejectsWrongCountWithValue) {
  try {
    ParsePose("1 2 3", "--grasp-pose");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--grasp-pose"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("got 3"), std::string::npos);
  }
}

TEST(Pose, RejectsQuaternionFarFromUnit) {
  EXPECT_THROW(ParsePose("0 0 0 0 0 0 2"), InputError);
  EXPECT_THROW(ParsePose("0 0 0 0 0 0 0"), InputError);
  EXPECT_THROW(ParsePose("0 0 nan 0 0 0 1"), InputError);
  EXPECT_THROW(ParsePose("0 0 x 0 0 0 1"), InputError);
  // within tolerance: normalised
  EXPECT_NO_THROW(ParsePose("0 0 0 0 0 0 1.0005"));
}

TEST(Pose, AngleBetweenIsGeodesic) {
  const Eigen::Quaterniond a = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond b(Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(AngleBetween(a, b), 2.5, 1e-12);
  Eigen::Quaterniond minus_b = b;
  minus_b.coeffs() = -b.coeffs();
  EXPECT_NEAR(AngleBetween(a, minus_b), 2.5, 1e-12);
}

}  // namespace
}  // namespace sagat
