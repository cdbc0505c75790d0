// Planning a batch: jobs that name the same files share what was loaded from them.
#include "assessment/batch_jobs.h"

#include <fstream>

#include <gtest/gtest.h>

namespace sagat::assessment {
namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

TEST(PlanBatch, JobsNamingOneFileShareWhatWasLoadedFromIt) {
  const std::string path = ::testing::TempDir() + "plan_jobs.jsonl";
  {
    std::ofstream out(path);
    const std::string library = kScenarios + "libraries/blue_mug.json";
    out << R"({"id": "a", "object": "travel_mug", "task": "pour", "library": ")" << library
        << R"(", "candidates": {"sample": 2, "seed": 1}, "seed": 1})"
        << "\n";
    out << R"({"id": "b", "object": "travel_mug", "task": "pour", "library": ")" << library
        << R"(", "candidates": {"sample": 2, "seed": 2}, "seed": 1, "particles": 40})"
        << "\n";
    out << R"({"id": "c", "object": "cup", "task": "handover", "library": ")" << library
        << R"(", "candidates": {"sample": 1, "seed": 1}, "seed": 3})"
        << "\n";
  }
  const CatalogueDirs catalogue{kScenarios + "objects", kScenarios + "tasks"};
  const BatchPlan plan = PlanBatch(path, ReadJobs(path, catalogue));
  ASSERT_EQ(plan.jobs.size(), 3u);
  EXPECT_EQ(plan.jobs[0].library.get(), plan.jobs[1].library.get());
  EXPECT_EQ(plan.jobs[0].library.get(), plan.jobs[2].library.get());
  EXPECT_EQ(plan.jobs[0].object.get(), plan.jobs[1].object.get());
  EXPECT_NE(plan.jobs[0].object.get(), plan.jobs[2].object.get());
  // a job's own settings stay its own
  EXPECT_EQ(plan.jobs[1].task.particles, 40);
  EXPECT_NE(plan.jobs[0].task.particles, 40);
  EXPECT_EQ(plan.jobs[2].task.name, "handover");
  EXPECT_EQ(plan.jobs[2].entry, &plan.jobs[2].library->task("handover"));
  EXPECT_EQ(plan.items.size(), 5u);
}

}  // namespace
}  // namespace sagat::assessment
