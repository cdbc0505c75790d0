#include "sagat/physics/geometry.h"

#include <memory>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/physics/shapes.h"

namespace sagat::physics {
namespace {

TEST(Geometry, CupMassMatchesTheAnalyticShell) {
  CupParams cup;  // 4 cm radius, 9.5 cm tall, 4 mm wall, 6 mm base, no handle
  const ObjectGeometry g = BuildCup(cup);
  const RigidMassProperties m = CalcMassProperties(g.solid, 1000.0, 0.5e-3);
  const double wall = M_PI * (0.04 * 0.04 - 0.036 * 0.036) * (0.095 - 0.006);
  const double base = M_PI * 0.04 * 0.04 * 0.006;
  EXPECT_NEAR(m.mass, 1000.0 * (wall + base), 0.02 * 1000.0 * (wall + base));
  EXPECT_NEAR(m.com_O.x(), 0, 1e-4);
  EXPECT_GT(m.com_O.z(), 0.03);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.inertia_O);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0);
}

TEST(Geometry, CupCavityIsTheInnerCylinder) {
  CupParams cup;
  const ObjectGeometry g = BuildCup(cup);
  EXPECT_NEAR(g.cavity.CalcVolume(), M_PI * 0.036 * 0.036 * 0.089, 1e-6);
  EXPECT_TRUE(g.cavity.Contains(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_FALSE(g.cavity.Contains(Eigen::Vector3d(0.038, 0, 0.05)));  // in the wall
  EXPECT_FALSE(g.cavity.Contains(Eigen::Vector3d(0, 0, 0.003)));     // in the base
}

TEST(Geometry, WallBoxesCoverTheWallWithoutGaps) {
  CupParams cup;
  const ObjectGeometry g = BuildCup(cup);
  // every point of the wall's mid-surface lies in some collision box
  for (int k = 0; k < 360; ++k) {
    const double phi = 2 * M_PI * k / 360;
    for (const double z : {0.01, 0.05, 0.09}) {
      const Eigen::Vector3d p(0.038 * std::cos(phi), 0.038 * std::sin(phi), z);
      bool covered = false;
      for (const BoxPiece& b : g.collision) covered = covered || b.Contains(p);
      EXPECT_TRUE(covered) << "gap at phi " << phi << " z " << z;
    }
  }
}

// The base's wedges reach past the axis. When they ended on it, the axis lay on every wedge's
// end face: a particle pressed into the base there was pushed sideways by all of them at once,
// never up, and sank through (a library pour's particle, 1 mm from the target's axis, stayed
// 4.4 mm deep in its base for 0.13 s). Now every point of the base near the axis is inside
// every wedge, well in from its end.
TEST(Geometry, BaseWedgesReachPastTheAxis) {
  CupParams cup;
  const ObjectGeometry g = BuildCup(cup);
  int wedges = 0;
  for (const BoxPiece& b : g.collision) {
    const Eigen::Vector3d axis_B = b.X_OB.inverse() * Eigen::Vector3d(0, 0, 0.5 * cup.base);
    if (!b.Contains(Eigen::Vector3d(0, 0, 0.5 * cup.base))) continue;
    ++wedges;
    // the axis is a quarter of the wedge's tangential half width or more in from its end face
    EXPECT_LT(std::abs(axis_B.z()), b.half_extents.z() - 0.25 * b.half_extents.y());
  }
  EXPECT_EQ(wedges, 8);  // RevolveOptions::disc_segments
}

TEST(Geometry, VisualComponentsAreClosed) {
  CupParams cup;
  cup.has_handle = true;
  const ObjectGeometry g = BuildCup(cup);
  for (const TriangleMesh& m : g.visual) EXPECT_TRUE(IsWatertight(m));
}

TEST(Geometry, DecomposeKeepsASolidBoxVolume) {
  auto box = std::make_shared<TriangleMesh>(
      BoxPiece{Pose::Identity(), Eigen::Vector3d(0.03, 0.02, 0.01)}.ToMesh());
  VoxelOptions options;
  options.voxel = 2e-3;
  options.supersampling = 1;
  const ObjectGeometry g = DecomposeMesh(box, options, "box");
  double volume = 0;
  for (const auto& b : g.collision) volume += 8 * b.half_extents.prod();
  EXPECT_NEAR(volume, 0.06 * 0.04 * 0.02, 0.15 * 0.06 * 0.04 * 0.02);
  EXPECT_LE(g.collision.size(), 4u);  // merged, not one box per voxel
  EXPECT_TRUE(g.cavity.empty() || g.cavity.CalcVolume() == 0);
}

TEST(Geometry, BadCupIsRejectedWithItsField) {
  CupParams cup;
  cup.wall = 0.05;
  try {
    BuildCup(cup, "mug.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mug.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("wall"), std::string::npos);
  }
}

}  // namespace
}  // namespace sagat::physics
