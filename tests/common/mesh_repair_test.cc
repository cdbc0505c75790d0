#include "sagat/common/mesh_repair.h"

#include <gtest/gtest.h>

#include "sagat/common/mesh.h"

namespace sagat {
namespace {

// An outward box of half extents h centred at c.
TriangleMesh Box(const Eigen::Vector3d& h, const Eigen::Vector3d& c) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back(c + Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                             (i & 4) ? h.z() : -h.z()));
  }
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) m.triangles.emplace_back(f[0], f[1], f[2]);
  return m;
}

TEST(MeshRepair, WindingNumberIsOneInsideAndZeroOutside) {
  const TriangleMesh box = Box(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero());
  EXPECT_NEAR(CalcWindingNumber(box, Eigen::Vector3d(0.3, -1.2, 2.5)), 1.0, 1e-12);
  EXPECT_NEAR(CalcWindingNumber(box, Eigen::Vector3d(1.3, 0, 0)), 0.0, 1e-12);
}

TEST(MeshRepair, InconsistentTrianglesAreTurnedToMatchTheirShell) {
  TriangleMesh box = Box(Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero());
  for (int t : {2, 3, 7}) std::swap(box.triangles[t][1], box.triangles[t][2]);
  ASSERT_FALSE(IsWatertight(box));
  MeshDiagnosis d;
  const TriangleMesh fixed = RepairMesh(box, 1e-9, &d);
  EXPECT_EQ(d.flipped_triangles, 3);
  EXPECT_EQ(d.shells, 1);
  EXPECT_TRUE(d.closed());
  EXPECT_TRUE(IsWatertight(fixed));
  EXPECT_NEAR(CalcMassProperties(fixed).volume, 8.0, 1e-12);
}

TEST(MeshRepair, AnInsideOutShellIsTurnedButAVoidIsKept) {
  TriangleMesh outer = Box(Eigen::Vector3d::Constant(2), Eigen::Vector3d::Zero());
  for (auto& t : outer.triangles) std::swap(t[1], t[2]);
  MeshDiagnosis d;
  EXPECT_NEAR(CalcMassProperties(RepairMesh(outer, 1e-9, &d)).volume, 64.0, 1e-9);
  EXPECT_EQ(d.inverted_shells, 1);
  // an outward box with an inward box inside it is a hollow box: the inner shell stays
  TriangleMesh hollow = Box(Eigen::Vector3d::Constant(2), Eigen::Vector3d::Zero());
  TriangleMesh inner = Box(Eigen::Vector3d::Constant(1), Eigen::Vector3d::Zero());
  for (auto& t : inner.triangles) std::swap(t[1], t[2]);
  hollow.Append(inner);
  EXPECT_NEAR(CalcMassProperties(RepairMesh(hollow, 1e-9, &d)).volume, 64.0 - 8.0, 1e-9);
  EXPECT_EQ(d.void_shells, 1);
  EXPECT_EQ(d.inverted_shells, 0);
  EXPECT_EQ(d.shells, 2);
}

TEST(MeshRepair, OpenEdgesAndTheirLoopsAreCounted) {
  TriangleMesh box = Box(Eigen::Vector3d::Constant(0.01), Eigen::Vector3d::Zero());
  box.triangles.erase(box.triangles.begin(), box.triangles.begin() + 2);  // the bottom face
  MeshDiagnosis d;
  RepairMesh(box, 1e-9, &d);
  EXPECT_EQ(d.open_edges, 4);
  EXPECT_EQ(d.boundary_loops, 1);
  EXPECT_NEAR(d.largest_loop_size, std::sqrt(2.0) * 0.02, 1e-12);
  EXPECT_NE(d.Describe().find("1 open boundary loops"), std::string::npos) << d.Describe();
}

TEST(MeshRepair, CoincidentVerticesAreWeldedAndDegenerateTrianglesDropped) {
  TriangleMesh box = Box(Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero());
  // split every triangle's corners apart, as exporters do at texture seams
  TriangleMesh split;
  for (const auto& t : box.triangles) {
    const int base = static_cast<int>(split.vertices.size());
    for (int k = 0; k < 3; ++k) split.vertices.push_back(box.vertices[t[k]]);
    split.triangles.emplace_back(base, base + 1, base + 2);
  }
  split.triangles.emplace_back(0, 0, 1);
  MeshDiagnosis d;
  const TriangleMesh fixed = RepairMesh(split, 1e-9, &d);
  EXPECT_EQ(d.welded_vertices, 36 - 8);
  EXPECT_EQ(d.degenerate_triangles, 1);
  EXPECT_TRUE(IsWatertight(fixed));
}

}  // namespace
}  // namespace sagat
