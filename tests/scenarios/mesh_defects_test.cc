// Meshes as users bring them, each with one defect of real-world models, built here small and
// exactly: loaded as object files, they must stand on the table and hold water (physics).
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/mesh.h"
#include "sagat/scenarios/object.h"
#include "tests/scenarios/hold_liquid.h"
#include "tests/test_util.h"

namespace sagat::scenarios {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadius = 0.04, kWall = 0.005, kHeight = 0.09, kBase = 0.006;
constexpr int kSegments = 126;  // 2 mm of outer wall per segment

// A cup, revolved from its wall's (r, z) cross-section: one closed outward shell. The profile
// has rows 2 mm apart on both walls between z = 3 and 3.2 cm, where the holes go.
struct RevolvedCup {
  TriangleMesh mesh;
  std::vector<std::pair<int, int>> hole_triangles;  // (outer, inner) wall quads at z = 3 cm
};

RevolvedCup MakeCup() {
  const std::vector<Eigen::Vector2d> profile = {{0, 0},
                                                {kRadius, 0},
                                                {kRadius, 0.03},
                                                {kRadius, 0.032},
                                                {kRadius, kHeight},
                                                {kRadius - kWall, kHeight},
                                                {kRadius - kWall, 0.032},
                                                {kRadius - kWall, 0.03},
                                                {kRadius - kWall, kBase},
                                                {0, kBase}};
  RevolvedCup cup;
  TriangleMesh& m = cup.mesh;
  const int n = static_cast<int>(profile.size());
  std::vector<int> first(n);
  for (int i = 0; i < n; ++i) {
    first[i] = static_cast<int>(m.vertices.size());
    if (profile[i].x() == 0) {
      m.vertices.emplace_back(0, 0, profile[i].y());
      continue;
    }
    for (int k = 0; k < kSegments; ++k) {
      const double phi = 2 * kPi * (k + 0.5) / kSegments;
      m.vertices.emplace_back(profile[i].x() * std::cos(phi), profile[i].x() * std::sin(phi),
                              profile[i].y());
    }
  }
  auto at = [&](int i, int k) {
    return profile[i].x() == 0 ? first[i] : first[i] + (k % kSegments);
  };
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if (profile[i].x() == 0 && profile[j].x() == 0) continue;
    for (int k = 0; k < kSegments; ++k) {
      if (k == 0 && (i == 2 || i == 6)) {
        cup.hole_triangles.emplace_back(i, static_cast<int>(m.triangles.size()));
      }
      // the profile runs counter-clockwise in (r, z): these triangles face outward
      if (profile[i].x() != 0) m.triangles.emplace_back(at(i, k), at(i, k + 1), at(j, k + 1));
      if (profile[j].x() != 0) m.triangles.emplace_back(at(i, k), at(j, k + 1), at(j, k));
    }
  }
  return cup;
}

// A handle: a tube along a half circle in the xz plane, open at both ends, the ends pushed
// halfway into the cup's wall (as handles of downloaded mugs are modelled).
TriangleMesh MakeOpenTubeHandle() {
  const double x0 = kRadius - 0.5 * kWall, zc = 0.05, path = 0.025, tube = 0.004;
  const int rings = 24, around = 12;
  TriangleMesh m;
  for (int i = 0; i <= rings; ++i) {
    const double theta = kPi * i / rings;
    const Eigen::Vector3d c(x0 + path * std::sin(theta), 0, zc + path * std::cos(theta));
    const Eigen::Vector3d out(std::sin(theta), 0, std::cos(theta));
    for (int k = 0; k < around; ++k) {
      const double phi = 2 * kPi * k / around;
      m.vertices.push_back(c +
                           tube * (std::cos(phi) * out + std::sin(phi) * Eigen::Vector3d::UnitY()));
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int k = 0; k < around; ++k) {
      const int a = i * around + k, b = i * around + (k + 1) % around;
      m.triangles.emplace_back(a, a + around, b + around);
      m.triangles.emplace_back(a, b + around, b);
    }
  }
  // face outward: away from the tube's centre line at its first quad
  const Eigen::Vector3d& p0 = m.vertices[m.triangles[0][0]];
  const Eigen::Vector3d n =
      (m.vertices[m.triangles[0][1]] - p0).cross(m.vertices[m.triangles[0][2]] - p0);
  const Eigen::Vector3d centre(x0, 0, zc + path);
  if (n.dot(p0 - centre) < 0) {
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  }
  return m;
}

std::shared_ptr<const ObjectModel> LoadMeshObject(const std::string& name, const TriangleMesh& mesh,
                                                  const std::string& mesh_fields = "") {
  const std::string dir = ::testing::TempDir() + "mesh_defects/";
  std::filesystem::create_directories(dir);
  WriteObj(dir + name + ".obj", mesh);
  const std::string yaml =
      sagat::test::Write("mesh_defects/" + name + ".yaml",
                         "name: " + name + "\nmesh: {file: " + name + ".obj, voxel: 0.003" +
                             mesh_fields + "}\ndensity: 1200\n");
  return LoadObject(yaml);
}

TEST(MeshDefects, TheCleanCupHoldsWater) {
  const auto model = LoadMeshObject("clean_cup", MakeCup().mesh);
  EXPECT_TRUE(model->mesh_diagnosis.closed());
  EXPECT_EQ(model->mesh_diagnosis.shells, 1);
  test::ExpectHoldsLiquidAtRestFor10Seconds(*model);
}

TEST(MeshDefects, AnOpenTubeHandleThroughTheWallIsUnitedWithTheCup) {
  TriangleMesh mug = MakeCup().mesh;
  mug.Append(MakeOpenTubeHandle());
  const auto model = LoadMeshObject("tube_handle", mug);
  const MeshDiagnosis& d = model->mesh_diagnosis;
  EXPECT_EQ(d.shells, 2);
  EXPECT_EQ(d.boundary_loops, 2);  // the tube's two open ends
  // the handle is solid: its tube's centre line, halfway round, is inside
  EXPECT_TRUE(
      model->geometry.solid.Contains(Eigen::Vector3d(kRadius - 0.5 * kWall + 0.025, 0, 0.05)));
  test::ExpectHoldsLiquidAtRestFor10Seconds(*model);
}

TEST(MeshDefects, AnInsideOutShellAndFlippedTrianglesAreTurned) {
  TriangleMesh mug = MakeCup().mesh;
  for (auto& t : mug.triangles) std::swap(t[1], t[2]);  // the whole cup inside out
  TriangleMesh handle = MakeOpenTubeHandle();
  for (size_t t = 0; t < handle.triangles.size(); t += 5) {
    std::swap(handle.triangles[t][1], handle.triangles[t][2]);  // and a fifth of the handle
  }
  mug.Append(handle);
  const auto model = LoadMeshObject("flipped", mug);
  const MeshDiagnosis& d = model->mesh_diagnosis;
  EXPECT_EQ(d.inverted_shells, 1);
  EXPECT_EQ(d.flipped_triangles, static_cast<int>((handle.triangles.size() + 4) / 5));
  test::ExpectHoldsLiquidAtRestFor10Seconds(*model);
}

TEST(MeshDefects, ATwoMillimetreHoleThroughTheWallIsClosed) {
  RevolvedCup cup = MakeCup();
  // one 2 mm quad out of the outer wall and the one behind it out of the inner wall
  std::vector<int> drop;
  for (const auto& [row, first] : cup.hole_triangles) drop.insert(drop.end(), {first, first + 1});
  std::sort(drop.rbegin(), drop.rend());
  for (const int t : drop) cup.mesh.triangles.erase(cup.mesh.triangles.begin() + t);
  const auto model = LoadMeshObject("holed", cup.mesh);
  const MeshDiagnosis& d = model->mesh_diagnosis;
  EXPECT_EQ(d.boundary_loops, 2);
  EXPECT_LT(d.largest_loop_size, 0.0035);
  test::ExpectHoldsLiquidAtRestFor10Seconds(*model);
}

TEST(MeshDefects, AnOffCentreOriginIsStoodOnItsBase) {
  // as YCB and ShapeNet ship them: the origin at the centre, y up
  TriangleMesh mug = MakeCup().mesh;
  mug.Append(MakeOpenTubeHandle());
  mug.Transform(Pose(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ())));  // handle off +x
  Pose centre_y_up = Pose::Identity();
  centre_y_up.linear() = Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  centre_y_up.translation() = Eigen::Vector3d(0.011, -0.3 * kHeight, 0.02);
  mug.Transform(centre_y_up * Eigen::Translation3d(0, 0, -0.5 * kHeight));
  const auto model = LoadMeshObject("centred", mug);
  const Eigen::AlignedBox3d b = model->geometry.solid.CalcBounds();
  EXPECT_NEAR(b.min().z(), 0, 1e-9);
  EXPECT_NEAR(b.max().z(), kHeight, 1e-6);
  // the base's centre, not the handle's side, is at the origin
  EXPECT_NEAR(b.min().x(), -kRadius, 2e-3);
  EXPECT_NEAR(b.min().y(), -kRadius, 2e-3);
  EXPECT_GT(model->rest.open_volume, 0.8 * model->geometry.cavity.CalcVolume());
  // the parts were found, and the mug turned about its axis to put the handle along +x
  const ObjectPart* handle = model->spec.FindPart("handle");
  ASSERT_NE(handle, nullptr);
  EXPECT_GT(handle->X_OP.translation().x(), kRadius);
  EXPECT_NEAR(handle->X_OP.translation().y(), 0, 2e-3);
  const ObjectPart* body = model->spec.FindPart("body");
  ASSERT_NE(body, nullptr);
  EXPECT_NEAR(body->half_size.x(), kRadius, 3e-3);
  EXPECT_NEAR(body->X_OP.translation().head<2>().norm(), 0, 2e-3);
  test::ExpectHoldsLiquidAtRestFor10Seconds(*model);
  // placed by an explicit pose instead, it would sit half in the table: refused, naming why
  const std::string e =
      sagat::test::ErrorOf([&] { LoadMeshObject("centred_pose", mug, ", place: pose"); });
  EXPECT_NE(e.find("mesh.pose"), std::string::npos) << e;
  EXPECT_NE(e.find("below the base plane"), std::string::npos) << e;
}

TEST(MeshDefects, ACupWithoutWallThicknessIsRefusedSayingWhy) {
  // only the inside of the cup: one open surface, no solid between two faces
  TriangleMesh inside;
  const int segments = 48, rows = 10;
  const double r = 0.035;
  inside.vertices.emplace_back(0, 0, kBase);
  for (int i = 0; i < rows; ++i) {
    for (int k = 0; k < segments; ++k) {
      const double phi = 2 * kPi * k / segments;
      inside.vertices.emplace_back(r * std::cos(phi), r * std::sin(phi),
                                   kBase + (kHeight - kBase) * i / (rows - 1));
    }
  }
  for (int k = 0; k < segments; ++k)
    inside.triangles.emplace_back(0, 1 + (k + 1) % segments, 1 + k);
  for (int i = 0; i + 1 < rows; ++i) {
    for (int k = 0; k < segments; ++k) {
      const int a = 1 + i * segments + k, b = 1 + i * segments + (k + 1) % segments;
      inside.triangles.emplace_back(a, b, b + segments);
      inside.triangles.emplace_back(a, b + segments, a + segments);
    }
  }
  const std::string e = sagat::test::ErrorOf([&] { LoadMeshObject("sheet_cup", inside); });
  EXPECT_NE(e.find("sheet_cup"), std::string::npos) << e;
  EXPECT_NE(e.find("without wall thickness"), std::string::npos) << e;
}

}  // namespace
}  // namespace sagat::scenarios
