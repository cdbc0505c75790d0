#include "sagat/common/mesh.h"

#include <fstream>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "tests/test_util.h"

namespace sagat {
namespace {

// A 2a × 2b × 2c box centred at c0, outward-facing.
TriangleMesh Box(double a, double b, double c, const Eigen::Vector3d& c0) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back(c0 +
                         Eigen::Vector3d((i & 1) ? a : -a, (i & 2) ? b : -b, (i & 4) ? c : -c));
  }
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) m.triangles.emplace_back(f[0], f[1], f[2]);
  return m;
}

TEST(Mesh, BoxMassPropertiesMatchClosedForm) {
  const TriangleMesh box = Box(0.1, 0.2, 0.3, Eigen::Vector3d(1, 2, 3));
  ASSERT_TRUE(IsWatertight(box));
  const MassProperties p = CalcMassProperties(box);
  const double volume = 0.2 * 0.4 * 0.6;
  EXPECT_NEAR(p.volume, volume, 1e-12);
  EXPECT_TRUE(p.centroid.isApprox(Eigen::Vector3d(1, 2, 3), 1e-12));
  // I_xx = m/12 (h_y² + h_z²) with full edge lengths
  EXPECT_NEAR(p.inertia(0, 0), volume / 12 * (0.16 + 0.36), 1e-12);
  EXPECT_NEAR(p.inertia(1, 1), volume / 12 * (0.04 + 0.36), 1e-12);
  EXPECT_NEAR(p.inertia(2, 2), volume / 12 * (0.04 + 0.16), 1e-12);
  EXPECT_NEAR(p.inertia(0, 1), 0, 1e-12);
}

TEST(Mesh, InsideOutMeshIsRejected) {
  TriangleMesh box = Box(0.1, 0.1, 0.1, Eigen::Vector3d::Zero());
  for (auto& t : box.triangles) std::swap(t[1], t[2]);
  EXPECT_THROW(CalcMassProperties(box), InputError);
}

TEST(Mesh, OpenMeshIsNotWatertight) {
  TriangleMesh box = Box(0.1, 0.1, 0.1, Eigen::Vector3d::Zero());
  box.triangles.pop_back();
  EXPECT_FALSE(IsWatertight(box));
}

TEST(Mesh, ObjAndStlRoundTrip) {
  const TriangleMesh box = Box(0.5, 0.5, 0.5, Eigen::Vector3d::Zero());
  const std::string obj = ::testing::TempDir() + "box.obj";
  WriteObj(obj, box);
  const TriangleMesh read = LoadMesh(obj, 0.01);
  EXPECT_NEAR(CalcMassProperties(read).volume, 1e-6, 1e-15);

  const std::string stl = ::testing::TempDir() + "box.stl";
  {
    std::ofstream out(stl);
    out << "solid box\n";
    for (const auto& t : box.triangles) {
      out << "facet normal 0 0 0\nouter loop\n";
      for (int k = 0; k < 3; ++k) {
        const auto& v = box.vertices[t[k]];
        out << "vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
      }
      out << "endloop\nendfacet\n";
    }
    out << "endsolid box\n";
  }
  const TriangleMesh from_stl = LoadMesh(stl);
  EXPECT_EQ(from_stl.vertices.size(), 8u);
  EXPECT_TRUE(IsWatertight(from_stl));
  EXPECT_NEAR(CalcMassProperties(from_stl).volume, 1.0, 1e-12);
}

TEST(Mesh, PlyAndOffAreReadThroughAssimp) {
  const TriangleMesh box = Box(0.5, 0.5, 0.5, Eigen::Vector3d::Zero());
  const std::string ply = ::testing::TempDir() + "box.ply";
  {
    std::ofstream out(ply);
    out << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
           "property float z\nelement face 12\nproperty list uchar int vertex_indices\n"
           "end_header\n";
    for (const auto& v : box.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : box.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
  EXPECT_NEAR(CalcMassProperties(CleanMesh(LoadMesh(ply))).volume, 1.0, 1e-9);
  const std::string off = ::testing::TempDir() + "box.off";
  {
    std::ofstream out(off);
    out << "OFF\n8 12 0\n";
    for (const auto& v : box.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : box.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
  EXPECT_NEAR(CalcMassProperties(CleanMesh(LoadMesh(off, 0.1))).volume, 1e-3, 1e-12);
}

TEST(Mesh, ANodeOfTheSceneIsTakenAlone) {
  const std::string obj = ::testing::TempDir() + "two.obj";
  {
    std::ofstream out(obj);
    out << "o small\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
           "o large\nv 0 0 5\nv 3 0 5\nv 0 3 5\nv 3 3 5\nf 4 5 6\nf 5 7 6\n";
  }
  EXPECT_EQ(LoadMesh(obj).triangles.size(), 3u);
  EXPECT_EQ(LoadMesh(obj, 1.0, "large").triangles.size(), 2u);
  const std::string e = test::ErrorOf([&] { LoadMesh(obj, 1.0, "lid"); });
  EXPECT_NE(e.find("no node 'lid'"), std::string::npos) << e;
  EXPECT_NE(e.find("small"), std::string::npos) << e;  // the nodes there are are listed
}

TEST(Mesh, BadFilesAreRejectedWithTheirName) {
  const std::string empty = ::testing::TempDir() + "empty.obj";
  std::ofstream(empty) << "# nothing\n";
  std::string e = test::ErrorOf([&] { LoadMesh(empty); });
  EXPECT_NE(e.find("empty.obj"), std::string::npos) << e;
  const std::string lines = ::testing::TempDir() + "lines.obj";
  std::ofstream(lines) << "# a polyline is no surface\nv 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n";
  e = test::ErrorOf([&] { LoadMesh(lines); });
  EXPECT_NE(e.find("lines.obj"), std::string::npos) << e;
  EXPECT_NE(e.find("no triangles"), std::string::npos) << e;
  const std::string bad_index = ::testing::TempDir() + "bad.obj";
  std::ofstream(bad_index) << "v 0 0 0\nv 1 0 0\nf 1 2 3\n";
  e = test::ErrorOf([&] { LoadMesh(bad_index); });
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  e = test::ErrorOf([&] { LoadMesh(::testing::TempDir() + "missing.ply"); });
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;
  e = test::ErrorOf([&] { LoadMesh(::testing::TempDir()); });
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  const std::string unknown = ::testing::TempDir() + "box.xyz123";
  std::ofstream(unknown) << "x\n";
  e = test::ErrorOf([&] { LoadMesh(unknown); });
  EXPECT_NE(e.find("unknown mesh format"), std::string::npos) << e;
}

}  // namespace
}  // namespace sagat
