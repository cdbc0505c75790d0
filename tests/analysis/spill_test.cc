// The spill analysis on real pours (Bullet, the blue mug's handle pinch, the demonstrated
// pour): bookkeeping, volumes, a wide target, a target moved aside, plots, determinism.
#include "sagat/analysis/spill.h"

#include <cmath>
#include <filesystem>
#include <numeric>
#include <string>

#include <gtest/gtest.h>

#include "sagat/common/trajectory.h"
#include "sagat/rendering/media.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/task.h"
#include "tests/test_util.h"

namespace sagat::analysis {
namespace {

using scenarios::DefaultPourTask;
using scenarios::GraspCandidate;
using scenarios::LoadGraspFile;
using scenarios::LoadObject;
using scenarios::ObjectModel;
using scenarios::RolloutStatus;
using scenarios::TaskSpec;

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";
constexpr int kParticles = 100;  // fewer than the task's 300: every claim holds with 100

struct Pour {
  std::shared_ptr<const ObjectModel> object;
  TaskSpec task;
  GraspCandidate grasp;
  SpillMotion motion;
};

Pour StandardPour() {
  Pour p;
  p.object = LoadObject(kScenarios + "objects/blue_mug.yaml");
  p.task = DefaultPourTask();
  p.task.particles = kParticles;
  p.grasp = LoadGraspFile(kScenarios + "grasps/blue_mug_handle.yaml");
  p.motion.trajectory = ReadTrajectoryCsv(kScenarios + "demos/pour.csv");
  return p;
}

class SpillTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    pour_ = new Pour(StandardPour());
    report_ =
        new SpillReport(RunSpill(*pour_->object, pour_->task, pour_->grasp, pour_->motion, 1));
  }
  static void TearDownTestSuite() {
    delete report_;
    delete pour_;
  }
  static Pour* pour_;
  static SpillReport* report_;
};
Pour* SpillTest::pour_ = nullptr;
SpillReport* SpillTest::report_ = nullptr;

TEST_F(SpillTest, FractionsSumToOneAtEveryFrame) {
  const SpillReport& r = *report_;
  ASSERT_EQ(r.status, RolloutStatus::kOk) << r.message;
  ASSERT_GT(r.frames.size(), 100u);
  for (const SpillFrame& f : r.frames) {
    EXPECT_EQ(std::accumulate(f.fates.begin(), f.fates.end(), 0), kParticles) << "t = " << f.t;
  }
  // and the stacked plot's layers add up to 1 at every sample
  const plot::Plot plot = MakeFatePlot(r);
  const plot::StackedArea& area = plot.areas.at(0);
  for (size_t i = 0; i < area.x.size(); ++i) {
    double total = 0;
    for (const auto& layer : area.layers) total += layer[i];
    EXPECT_NEAR(total, 1.0, 1e-12);
  }
  EXPECT_NEAR(std::accumulate(r.final_fractions.begin(), r.final_fractions.end(), 0.0), 1.0, 1e-12);
}

TEST_F(SpillTest, VolumesMatchTheCounts) {
  const SpillReport& r = *report_;
  const LiquidVolume& v = r.volume;
  EXPECT_GT(v.capacity, kParticles);
  EXPECT_NEAR(v.fill, double(kParticles) / v.capacity, 1e-12);
  // the settled liquid fills the cavity below its level; its spheres pack it like a granular
  // bed (packing fraction 0.35-0.7; a thin bed of 100 has a rough top)
  const physics::Cavity& cavity = pour_->object->geometry.cavity;
  EXPECT_GT(v.level, cavity.floor_z());
  EXPECT_LT(v.level, cavity.rim_z());
  EXPECT_NEAR(v.fill_ml, CalcCavityVolumeBelow(cavity, v.level), 1e-9);
  EXPECT_LT(v.fill_ml, v.cavity_ml);
  const double sphere_ml = 4.0 / 3.0 * M_PI * std::pow(pour_->task.liquid.radius, 3) * 1e6;
  EXPECT_GT(kParticles * sphere_ml / v.fill_ml, 0.35);
  EXPECT_LT(kParticles * sphere_ml / v.fill_ml, 0.7);
  EXPECT_NEAR(v.ml_per_particle * kParticles, v.fill_ml, 1e-9);
  EXPECT_NEAR(CalcCavityVolumeBelow(cavity, cavity.rim_z() + 0.01), v.cavity_ml, 1e-9);
  const physics::FateCounts& last = r.frames.back().fates;
  EXPECT_NEAR(r.poured_ml, last[1] * v.ml_per_particle, 1e-9);
  EXPECT_NEAR(r.spilled_table_ml, last[2] * v.ml_per_particle, 1e-9);
  EXPECT_NEAR(r.spilled_floor_ml, last[3] * v.ml_per_particle, 1e-9);
  EXPECT_NEAR(r.spilled_ml, (last[2] + last[3]) * v.ml_per_particle, 1e-9);
  EXPECT_NEAR(r.left_source_ml, r.poured_ml + r.spilled_ml + r.in_flight_ml, 1e-9);
  // every particle out of the source has one exit, and the outflow integrates to them
  EXPECT_EQ(static_cast<int>(r.exits.size()), kParticles - last[0]);
  double integral = 0;
  for (size_t k = 1; k < r.frames.size(); ++k) {
    integral += r.frames[k].outflow_ml_s * (r.frames[k].t - r.frames[k - 1].t);
  }
  EXPECT_NEAR(integral, r.left_source_ml, 0.05 * r.left_source_ml);
  int by_side = 0;
  for (const int n : r.left_by_side) by_side += n;
  EXPECT_EQ(by_side, static_cast<int>(r.exits.size()));
}

TEST_F(SpillTest, TheStandardPourPoursDuringTheTiltAndSpillsLittle) {
  const SpillReport& r = *report_;
  EXPECT_GT(r.poured_ml, 0.9 * r.volume.fill_ml);
  EXPECT_LT(r.spilled_ml, 0.05 * r.volume.fill_ml);
  ASSERT_GE(r.pour_start, 0);
  EXPECT_GT(r.pour_start, r.task_start);
  EXPECT_GT(r.pour_end, r.pour_start);
  EXPECT_GT(r.max_tilt * 180 / M_PI, 90);
  // the liquid leaves where the tilt has lowered the rim: at the start of the pour the mug
  // is tilted well past upright
  const auto at_start = std::find_if(r.frames.begin(), r.frames.end(),
                                     [&](const SpillFrame& f) { return f.t >= r.pour_start; });
  EXPECT_GT(at_start->tilt * 180 / M_PI, 45);
  EXPECT_GT(r.peak_outflow_ml_s, 0);
  EXPECT_GE(r.peak_outflow_time, r.pour_start - 0.2);
  EXPECT_LE(r.peak_outflow_time, r.pour_end + 0.2);
}

TEST_F(SpillTest, PlotsExistWithTheirSizeAndAreNotBlank) {
  const std::string dir = ::testing::TempDir() + "spill_plots";
  std::filesystem::remove_all(dir);
  WriteSpillPlots(*report_, *pour_->object, pour_->task, dir);
  const int sizes[][2] = {{1000, 520}, {900, 500}, {1000, 640}, {1000, 640}, {900, 500}};
  for (size_t i = 0; i < SpillPlotFiles().size(); ++i) {
    const std::string path = dir + "/" + SpillPlotFiles()[i];
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const RgbImage image = rendering::ReadImage(path);
    EXPECT_EQ(image.width, sizes[i][0]) << path;
    EXPECT_EQ(image.height, sizes[i][1]) << path;
    size_t ink = 0;
    for (size_t p = 0; p < image.num_pixels(); ++p) {
      ink +=
          image.data[3 * p] != 255 || image.data[3 * p + 1] != 255 || image.data[3 * p + 2] != 255;
    }
    EXPECT_GT(double(ink) / image.num_pixels(), 0.01) << path;
  }
}

TEST(Spill, PourIntoATargetWiderThanTheStreamSpillsAlmostNothing) {
  Pour p = StandardPour();
  p.task.target_shape.bottom_radius = 0.10;
  p.task.target_shape.top_radius = 0.12;
  const SpillReport r = RunSpill(*p.object, p.task, p.grasp, p.motion, 3);
  ASSERT_EQ(r.status, RolloutStatus::kOk) << r.message;
  EXPECT_GT(r.left_source_ml, 0.8 * r.volume.fill_ml);
  EXPECT_LE(r.spilled_ml, 0.02 * r.volume.fill_ml);
  EXPECT_GT(r.poured_ml, 0.95 * r.left_source_ml);
}

TEST(Spill, PourBesideTheTargetSpillsAtLeast90PercentOfWhatLeft) {
  Pour p = StandardPour();
  p.task.X_WT.translation().x() += 0.30;  // the hand still pours where the target was
  const SpillReport r = RunSpill(*p.object, p.task, p.grasp, p.motion, 3);
  ASSERT_EQ(r.status, RolloutStatus::kOk) << r.message;
  EXPECT_GT(r.left_source_ml, 0.5 * r.volume.fill_ml);
  EXPECT_GE(r.spilled_share, 0.9);
  EXPECT_GE(r.spilled_ml, 0.9 * r.left_source_ml);
  EXPECT_EQ(r.poured_ml, 0);
}

TEST(Spill, CandidatesOnTwoThreadsEqualOneThreadAndBadOnesAreRows) {
  Pour p = StandardPour();
  p.task.particles = 40;
  GraspCandidate too_wide = p.grasp;
  too_wide.id = "too_wide";
  too_wide.width = 0.5;  // wider than the gripper opens
  const std::vector<GraspCandidate> candidates = {p.grasp, too_wide};
  const auto one = RunSpillCandidates(*p.object, p.task, candidates, p.motion, 7, {}, 1);
  const auto two = RunSpillCandidates(*p.object, p.task, candidates, p.motion, 7, {}, 2);
  ASSERT_EQ(one.size(), 2u);
  EXPECT_EQ(one[0].status, RolloutStatus::kOk) << one[0].message;
  EXPECT_EQ(one[1].status, RolloutStatus::kInvalidCandidate);
  EXPECT_NE(one[1].message.find("width"), std::string::npos) << one[1].message;
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(SpillReportToJson(one[i]), SpillReportToJson(two[i])) << candidates[i].id;
  }
  const std::string csv = SpillTableCsv(one);
  EXPECT_NE(csv.find("\ntoo_wide,too_wide,invalid_candidate,"), std::string::npos) << csv;
}

TEST(Spill, FillMapsToParticlesUpToTheCavitysCapacity) {
  const Pour p = StandardPour();
  const LiquidVolume v = CalcLiquidVolume(*p.object, p.task);
  TaskSpec task = p.task;
  ApplySweepValue("fill", 1.0, *p.object, &task, nullptr);
  EXPECT_EQ(task.particles, v.capacity);
  ApplySweepValue("fill", 0.6, *p.object, &task, nullptr);
  EXPECT_EQ(task.particles, static_cast<int>(std::lround(0.6 * v.capacity)));
  for (const double bad : {1.2, 0.0}) {
    EXPECT_NE(test::ErrorOf([&] {
                ApplySweepValue("fill", bad, *p.object, &task, nullptr);
              }).find("field 'fill': must be in (0, 1]"),
              std::string::npos)
        << bad;
  }
}

TEST(Spill, SweepsParse) {
  const SpillSweep fill = ParseSpillSweep("fill=0.3:0.9:0.1");
  EXPECT_EQ(fill.parameter, "fill");
  ASSERT_EQ(fill.values.size(), 7u);
  EXPECT_DOUBLE_EQ(fill.values.front(), 0.3);
  EXPECT_DOUBLE_EQ(fill.values.back(), 0.9);
  EXPECT_EQ(ParseSpillSweep("target_dx=0,0.05,0.1").values.size(), 3u);
  EXPECT_NE(test::ErrorOf([] { ParseSpillSweep("volume=1:2:1"); }).find("--sweep"),
            std::string::npos);
  EXPECT_NE(test::ErrorOf([] { ParseSpillSweep("fill=0.3:x:0.1"); }).find("'x' is not a number"),
            std::string::npos);
  EXPECT_NE(test::ErrorOf([] { ParseSpillSweep("fill=0.9:0.3:0.1"); }).find("TO >= FROM"),
            std::string::npos);
}

}  // namespace
}  // namespace sagat::analysis
