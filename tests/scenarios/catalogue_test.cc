#include "sagat/scenarios/catalogue.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/trajectory.h"
#include "sagat/physics/liquid.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/rollout.h"
#include "tests/scenarios/hold_liquid.h"
#include "tests/test_util.h"

namespace sagat::scenarios {
namespace {

const std::string kObjects = std::string(SAGAT_SOURCE_DIR) + "/scenarios/objects";

using test::ErrorOf;
using test::Write;

std::vector<std::string> CatalogueNames() {
  std::vector<std::string> names;
  for (const std::string& f : ListObjectFiles(kObjects))
    names.push_back(std::filesystem::path(f).stem().string());
  return names;
}

TEST(Catalogue, ShipsTheTrainingMugThePapersNovelObjectsAndMore) {
  const std::vector<std::string> names = CatalogueNames();
  for (const char* wanted : {"blue_mug", "travel_mug", "measuring_spoon", "glass", "ashtray",
                             "bowl", "cup", "pitcher", "bottle", "wine_glass", "mujoco_mug"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), wanted), names.end()) << wanted;
  }
}

class EveryObject : public ::testing::TestWithParam<std::string> {
 protected:
  std::shared_ptr<const ObjectModel> Load() const {
    return LoadObject(ResolveObjectFile(GetParam(), kObjects));
  }
};

TEST_P(EveryObject, HasPositiveMassAndPositiveDefiniteInertia) {
  const auto model = Load();
  EXPECT_GT(model->mass.mass, 0.01);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(model->mass.inertia_O);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0);
  EXPECT_LT((model->mass.inertia_O - model->mass.inertia_O.transpose()).norm(), 1e-12);
  // the triangle inequality of principal moments
  const Eigen::Vector3d I = eig.eigenvalues();
  EXPECT_LE(I.maxCoeff(), I.sum() - I.maxCoeff() + 1e-12);
}

TEST_P(EveryObject, NamesAnActionRegionPartAndAGStarForEveryTask) {
  const auto model = Load();
  const ObjectSpec& s = model->spec;
  const Eigen::AlignedBox3d bounds = model->geometry.solid.CalcBounds();
  for (const std::string& task : KnownTasks()) {
    SCOPED_TRACE(task);
    EXPECT_NO_THROW(s.ActionRegionPart(task));
    // a handover needs room for the receiver below the robot's band (object.h); only the
    // ashtray, 3 cm tall, has none
    if (task == "handover" && s.name == "ashtray") {
      EXPECT_EQ(s.grasp_region.count(task), 0u);
      continue;
    }
    const OrientedBox& g = s.GraspRegion(task);
    EXPECT_TRUE((g.half_size.array() > 0).all());
    // G* overlaps the object's bounds
    EXPECT_TRUE(
        bounds.contains(g.X_OB.translation()) ||
        Eigen::AlignedBox3d(g.X_OB.translation() - g.half_size, g.X_OB.translation() + g.half_size)
            .intersects(bounds));
  }
  EXPECT_EQ(s.action_region.at("pour"), "opening");
}

// Points 3 mm deep in the cavity (less than a particle's 4 mm radius) are in no wall box:
// the revolved walls are polygons of slanted boxes, which intrude up to ~1.5 mm into the
// cavity's round boundary on steep flares (the bowl); particles spawn 4.6 mm from it.
TEST_P(EveryObject, CavityPointsLieOutsideEveryWall) {
  const auto model = Load();
  const physics::Cavity& cavity = model->geometry.cavity;
  ASSERT_FALSE(cavity.empty());
  std::mt19937_64 rng(1);
  const Eigen::AlignedBox3d& b = cavity.bounds();
  std::uniform_real_distribution<double> u(0, 1);
  int inside = 0;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d p =
        b.min() + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(b.sizes());
    bool deep = cavity.Contains(p);
    for (int k = 0; k < 3 && deep; ++k) {
      deep = cavity.Contains(p + 3e-3 * Eigen::Vector3d::Unit(k)) &&
             cavity.Contains(p - 3e-3 * Eigen::Vector3d::Unit(k));
    }
    if (!deep) continue;
    ++inside;
    for (const physics::BoxPiece& box : model->geometry.collision) {
      ASSERT_FALSE(box.Contains(p)) << "cavity point in a wall box at " << p.transpose();
    }
  }
  EXPECT_GT(inside, 100);
}

TEST_P(EveryObject, HasSampledCandidatesInsideGStarForEveryTask) {
  const auto model = Load();
  TaskSpec task = DefaultPourTask();
  CandidateOptions options;
  options.num_candidates = 40;
  options.max_surface_points = 8000;  // the spoon is small: most of its surface points are refused
  const auto candidates = SampleAntipodalCandidates(*model, task, options, 1);
  ASSERT_FALSE(candidates.empty());
  for (const std::string& name : KnownTasks()) {
    if (model->spec.grasp_region.count(name) == 0) continue;  // the ashtray's handover
    EXPECT_TRUE(FindBaseline(candidates, model->spec.GraspRegion(name)).has_value()) << name;
  }
}

// Every shipped container holds its liquid at rest for 10 s (hold_liquid.h).
TEST_P(EveryObject, HoldsItsLiquidAtRestFor10Seconds) {
  test::ExpectHoldsLiquidAtRestFor10Seconds(*Load());
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryObject, ::testing::ValuesIn(CatalogueNames()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

const char* kCup =
    "name: c\nshape: {type: cup, radius: 0.04, height: 0.09, wall: 0.004, base: 0.006}\n";

TEST(Catalogue, ObjectFilesWithBadPartsOrRegionsAreRejected) {
  struct Case {
    std::string name, text;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"ptype.yaml",
       std::string(kCup) + "parts: [{name: body, type: sphere, center: [0, 0, 0]}]\n",
       {"ptype.yaml", "parts[0].type", "sphere"}},
      {"phalf.yaml",
       std::string(kCup) +
           "parts: [{name: body, type: box, center: [0, 0, 0], half_size: [0.1, -1, 0.1]}]\n",
       {"phalf.yaml", "parts[0].half_size", "-1"}},
      {"pdup.yaml",
       std::string(kCup) +
           "parts: [{name: a, type: cylinder, center: [0, 0, 0], radius: 0.1, half_height: 0.1},"
           " {name: a, type: cylinder, center: [0, 0, 0], radius: 0.1, half_height: 0.1}]\n",
       {"pdup.yaml", "parts[1].name", "duplicate"}},
      {"aregion.yaml",
       std::string(kCup) + "action_region: {pour: spout}\n",
       {"aregion.yaml", "action_region.pour", "'spout'", "body, opening"}},
      {"atask.yaml",
       std::string(kCup) + "action_region: {stir: body}\n",
       {"atask.yaml", "action_region.stir", "unknown task"}},
      {"gbox.yaml",
       std::string(kCup) +
           "grasp_region: {pour: {center: [0, 0, 0.05], half_size: [0.01, 0, 0.01]}}\n",
       {"gbox.yaml", "grasp_region.pour.half_size"}},
      {"gpart.yaml",
       std::string(kCup) + "grasp_region: {shake: {part: handle}}\n",
       {"gpart.yaml", "grasp_region.shake.part", "'handle'"}},
      {"gquat.yaml",
       std::string(kCup) + "grasp_region: {pour: {center: [0, 0, 0], half_size: [1, 1, 1], "
                           "orientation: [0, 0, 0, 5]}}\n",
       {"gquat.yaml", "grasp_region.pour.orientation"}},
      {"neck.yaml",
       "name: b\nshape: {type: cup, radius: 0.03, height: 0.1, wall: 0.003, base: 0.004, neck: "
       "{shoulder: 0.02, radius: 0.05, height: 0.02}}\n",
       {"neck.yaml", "neck", "top_radius"}},
  };
  for (const Case& c : cases) {
    const std::string path = Write(c.name, c.text);
    const std::string e = ErrorOf([&] { LoadObjectSpec(path); });
    for (const std::string& part : c.expected)
      EXPECT_NE(e.find(part), std::string::npos) << c.name << ": " << e;
  }
  EXPECT_NE(ErrorOf([] { ResolveObjectFile("teapot", kObjects); }).find("blue_mug"),
            std::string::npos);
}

TEST(Catalogue, FileRegionsOverrideTheDerivedOnes) {
  const std::string path =
      Write("override.yaml", std::string(kCup) +
                                 "action_region: {shake: opening}\n"
                                 "grasp_region: {pour: {part: opening, margin: 0.01}}\n");
  const ObjectSpec s = LoadObjectSpec(path);
  EXPECT_TRUE(s.parts_derived);
  EXPECT_EQ(s.action_region.at("shake"), "opening");
  EXPECT_EQ(s.action_region.at("handover"), "body");  // derived: no handle
  EXPECT_NEAR(s.GraspRegion("pour").half_size.x(), 0.04 - 0.004 + 0.01, 1e-12);
}

TEST(Catalogue, DerivedMugPartsCoverTheHandleAndTheRim) {
  const auto mug = LoadObject(kObjects + "/blue_mug.yaml");
  const ObjectPart* handle = mug->spec.FindPart("handle");
  ASSERT_NE(handle, nullptr);
  EXPECT_TRUE(handle->Contains(Eigen::Vector3d(0.07, 0, 0.0475)));  // the demonstrations' pinch
  EXPECT_FALSE(handle->Contains(Eigen::Vector3d(0, 0, 0.0475)));
  EXPECT_TRUE(mug->spec.FindPart("opening")->Contains(Eigen::Vector3d(0, 0, 0.093)));
  // the pour G* (around the handle) holds the demonstrations' pinch
  EXPECT_TRUE(mug->spec.GraspRegion("pour").Contains(Eigen::Vector3d(0.07, 0, 0.0475)));
  EXPECT_FALSE(mug->spec.GraspRegion("handover").Contains(Eigen::Vector3d(0.07, 0, 0.0475)));
}

}  // namespace
}  // namespace sagat::scenarios
