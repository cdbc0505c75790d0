#include "sagat/scenarios/fill.h"

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "tests/test_util.h"

namespace sagat::scenarios {
namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

std::shared_ptr<const ObjectModel> Object(const std::string& name) {
  return LoadObject(kScenarios + "objects/" + name + ".yaml");
}

TaskSpec Task(const std::string& name) {
  return LoadTaskSpec(kScenarios + "tasks/" + name + ".yaml");
}

TEST(Fill, TrainingObjectGetsTheTasksFill) {
  const auto mug = Object("blue_mug");
  for (const char* name : {"pour", "shake", "handover"}) {
    const TaskSpec task = Task(name);
    const FillChoice fill = ChooseFill(*mug, task);
    EXPECT_EQ(fill.particles, task.particles) << name;
    EXPECT_EQ(fill.capacity, fill.training_capacity) << name;
  }
}

// A small container gets the task's fill scaled by its capacity, which it can hold: the
// measuring spoon holds far fewer than the pour's 300 particles.
TEST(Fill, SmallContainerGetsTheFillCarriedOverByCapacity) {
  const auto spoon = Object("measuring_spoon");
  const TaskSpec pour = Task("pour");
  const FillChoice fill = ChooseFill(*spoon, pour);
  EXPECT_EQ(fill.rule, "capacity");
  ASSERT_GT(fill.capacity, 0);
  EXPECT_LT(fill.capacity, pour.particles);
  EXPECT_EQ(fill.particles,
            std::max(1, static_cast<int>(std::lround(double(pour.particles) * fill.capacity /
                                                     fill.training_capacity))));
  EXPECT_LE(fill.particles, fill.capacity);
  // and the rollout can spawn it
  EXPECT_EQ(WithFill(*spoon, pour).particles, fill.particles);
}

// A shake fills by depth: a shallow, wide ashtray gets a shallow fill (the same fraction of its
// depth as the mug's), below what its capacity would give.
TEST(Fill, ShakeFillsByDepth) {
  const auto ashtray = Object("ashtray");
  const TaskSpec shake = Task("shake");
  const FillChoice fill = ChooseFill(*ashtray, shake);
  EXPECT_EQ(fill.rule, "depth");
  EXPECT_GE(fill.particles, kMinShakeParticles);
  EXPECT_LE(fill.particles, shake.particles);
  const double by_capacity = double(shake.particles) * fill.capacity / fill.training_capacity;
  EXPECT_LE(fill.particles, by_capacity);
}

TEST(Fill, RequestsAreHonouredOrRefusedNamingTheObjectFile) {
  const auto glass = Object("glass");
  const TaskSpec pour = Task("pour");
  EXPECT_EQ(ChooseFill(*glass, pour, {42, 0}).particles, 42);
  const FillChoice half = ChooseFill(*glass, pour, {-1, 0.5});
  EXPECT_EQ(half.particles, static_cast<int>(std::lround(0.5 * half.capacity)));
  const std::string error = test::ErrorOf([&] { ChooseFill(*glass, pour, {100000, 0}); });
  EXPECT_NE(error.find("objects/glass.yaml"), std::string::npos) << error;
  EXPECT_NE(error.find("asked for 100000"), std::string::npos) << error;
  EXPECT_NE(test::ErrorOf([&] {
              ChooseFill(*glass, pour, {-1, 1.5});
            }).find("fill"),
            std::string::npos);
}

}  // namespace
}  // namespace sagat::scenarios
