#include "sagat/physics/mesh_solid.h"

#include <random>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/mesh_repair.h"
#include "sagat/common/rng.h"
#include "sagat/physics/geometry.h"

namespace sagat::physics {
namespace {

TriangleMesh Box(const Eigen::Vector3d& half, const Eigen::Vector3d& centre) {
  BoxPiece b;
  b.X_OB.translation() = centre;
  b.half_extents = half;
  return b.ToMesh();
}

// MeshSolid's winding number equals the direct sum of solid angles.
void ExpectExactWindingNumbers(const TriangleMesh& mesh, int samples) {
  const MeshSolid solid(std::make_shared<const TriangleMesh>(mesh));
  std::mt19937_64 rng = MakeGenerator(7);
  const Eigen::AlignedBox3d b = mesh.CalcBounds();
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector3d s(u(rng), u(rng), u(rng));
    const Eigen::Vector3d p = b.min() - 0.2 * b.sizes() + 1.4 * b.sizes().cwiseProduct(s);
    EXPECT_NEAR(solid.WindingNumber(p), CalcWindingNumber(mesh, p), 1e-9) << p.transpose();
  }
}

TEST(MeshSolid, WindingNumberOfAClosedBoxIsExact) {
  ExpectExactWindingNumbers(Box(Eigen::Vector3d(0.03, 0.02, 0.01), Eigen::Vector3d::Zero()), 400);
}

TEST(MeshSolid, WindingNumberOfAnOpenBoxIsExact) {
  TriangleMesh open = Box(Eigen::Vector3d(0.03, 0.02, 0.01), Eigen::Vector3d::Zero());
  open.triangles.erase(open.triangles.begin() + 4, open.triangles.begin() + 6);  // one side
  const MeshSolid solid(std::make_shared<const TriangleMesh>(open));
  EXPECT_FALSE(solid.closed());
  ExpectExactWindingNumbers(open, 400);
  // deep inside, the missing side leaves the winding number well above 1/2
  EXPECT_TRUE(solid.Contains(Eigen::Vector3d(0.01, 0, 0)));
}

TEST(MeshSolid, OverlappingShellsAddUp) {
  TriangleMesh two = Box(Eigen::Vector3d::Constant(0.02), Eigen::Vector3d::Zero());
  two.Append(Box(Eigen::Vector3d::Constant(0.02), Eigen::Vector3d(0.02, 0, 0)));
  const MeshSolid solid(std::make_shared<const TriangleMesh>(two));
  EXPECT_NEAR(solid.WindingNumber(Eigen::Vector3d(0.01, 0.001, 0.002)), 2.0, 1e-9);
  EXPECT_NEAR(solid.WindingNumber(Eigen::Vector3d(-0.01, 0.001, 0.002)), 1.0, 1e-9);
}

TEST(MeshSolid, OverlappingShellsUniteInMassAndBoxes) {
  auto two =
      std::make_shared<TriangleMesh>(Box(Eigen::Vector3d::Constant(0.02), Eigen::Vector3d::Zero()));
  two->Append(Box(Eigen::Vector3d::Constant(0.02), Eigen::Vector3d(0.02, 0, 0)));
  VoxelOptions options;
  options.voxel = 2e-3;
  options.find_cavity = false;
  const ObjectGeometry g = DecomposeMesh(two, options, "two boxes");
  EXPECT_FALSE(g.solid.mesh_is_simple);
  EXPECT_NEAR(g.solid.mesh_max_winding, 2.0, 1e-9);  // the overlap is seen
  const RigidMassProperties m = CalcMassProperties(g.solid, 1000.0, 1e-3);
  const double union_volume = 0.06 * 0.04 * 0.04;  // not the sum, 2 × 0.04³
  EXPECT_NEAR(m.mass, 1000.0 * union_volume, 0.02 * 1000.0 * union_volume);
  EXPECT_NEAR(m.com_O.x(), 0.01, 5e-4);
}

TEST(MeshSolid, ASmallMissingTriangleIsClosedAndALargeOneRefused) {
  // a missing triangle 8 mm across closes: the box keeps its volume
  auto small = std::make_shared<TriangleMesh>(
      Box(Eigen::Vector3d(0.004, 0.003, 0.002), Eigen::Vector3d::Zero()));
  small->triangles.pop_back();
  VoxelOptions options;
  options.voxel = 1e-3;
  const ObjectGeometry g = DecomposeMesh(small, options, "small box");
  const RigidMassProperties m = CalcMassProperties(g.solid, 1000.0, 0.25e-3);
  const double volume = 0.008 * 0.006 * 0.004;
  EXPECT_NEAR(m.mass, 1000.0 * volume, 0.05 * 1000.0 * volume);
  // one 6 cm across is no seam: refused, saying why
  auto large = std::make_shared<TriangleMesh>(
      Box(Eigen::Vector3d(0.03, 0.02, 0.01), Eigen::Vector3d::Zero()));
  large->triangles.pop_back();
  try {
    DecomposeMesh(large, VoxelOptions{}, "large box");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("open boundary loop"), std::string::npos) << e.what();
  }
}

TEST(MeshSolid, ASingleSurfaceEnclosesNoSolid) {
  // one square sheet: no thickness, winding number at most 1/2 anywhere off it
  auto sheet = std::make_shared<TriangleMesh>();
  sheet->vertices = {{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}, {0, 0.1, 0}};
  sheet->triangles = {{0, 1, 2}, {0, 2, 3}};
  try {
    DecomposeMesh(sheet, VoxelOptions{}, "sheet.obj");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sheet.obj"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("without wall thickness"), std::string::npos);
  }
}

}  // namespace
}  // namespace sagat::physics
