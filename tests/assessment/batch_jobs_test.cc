// Planning a batch: jobs that name the same files share what was loaded from them.
#include "sagat/assessment/batch_jobs.h"

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sagat/common/error.h"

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

// A jobs file of these lines in the test's folder.
std::string WriteJobs(const std::string& name, const std::vector<std::string>& lines) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream out(path);
  for (const std::string& line : lines) out << line << "\n";
  return path;
}

// The start of a job line naming the shipped library.
std::string JobStart(const std::string& id) {
  return R"({"id": ")" + id + R"(", "object": "blue_mug", "task": "pour", "library": ")" +
         kScenarios + R"(libraries/blue_mug.json", )";
}

std::string ErrorOfJobs(const std::string& path) {
  try {
    ReadJobs(path, {kScenarios + "objects", kScenarios + "tasks"});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadJobs, SeedsExpandToOneJobPerSeed) {
  const std::string path = WriteJobs(
      "seeds.jsonl", {JobStart("pour") + R"("candidates": {"sample": 2}, "seeds": [3, 1, 7]})"});
  const std::vector<BatchJob> jobs = ReadJobs(path, {kScenarios + "objects", kScenarios + "tasks"});
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs[0].id, "pour-s3");
  EXPECT_EQ(jobs[0].seed, 3u);
  EXPECT_EQ(jobs[1].id, "pour-s1");
  EXPECT_EQ(jobs[2].seed, 7u);
  EXPECT_EQ(jobs[2].candidates.sample, 2);
  const std::string duplicate = ErrorOfJobs(
      WriteJobs("seeds_dup.jsonl",
                {JobStart("pour") + R"("candidates": {"sample": 2}, "seeds": [3, 1, 3]})"}));
  EXPECT_NE(duplicate.find("line 1: seeds[2]"), std::string::npos) << duplicate;
  EXPECT_NE(duplicate.find("duplicate seed 3"), std::string::npos) << duplicate;
  const std::string both = ErrorOfJobs(
      WriteJobs("seeds_both.jsonl",
                {JobStart("pour") + R"("candidates": {"sample": 2}, "seed": 1, "seeds": [2]})"}));
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
  const std::string bad = ErrorOfJobs(
      WriteJobs("seeds_bad.jsonl",
                {JobStart("pour") + R"("candidates": {"sample": 2}, "seeds": [1, "2"]})"}));
  EXPECT_NE(bad.find("seeds[1]"), std::string::npos) << bad;
  EXPECT_NE(bad.find("\"2\""), std::string::npos) << bad;
  // an expanded id that another job has is a duplicate id
  const std::string clash = ErrorOfJobs(WriteJobs(
      "seeds_clash.jsonl", {JobStart("pour") + R"("candidates": {"sample": 2}, "seeds": [1]})",
                            JobStart("pour-s1") + R"("candidates": {"sample": 2}})"}));
  EXPECT_NE(clash.find("duplicate job id 'pour-s1'"), std::string::npos) << clash;
}

TEST(ReadJobs, DetectorConventionsOfACandidatesFile) {
  const std::string candidates = kScenarios + "../tests/data/scenarios/contact_graspnet_two.txt";
  const std::string path = WriteJobs(
      "detector.jsonl",
      {JobStart("cgn") + R"("candidates": {"file": ")" + candidates +
       R"(", "format": "contact_graspnet", "tool_offset": 0.02, "detector_frame": [1, 0, 0, 0, 0, 0, 1], "closing_axis": "y"}})"});
  const std::vector<BatchJob> jobs = ReadJobs(path, {kScenarios + "objects", kScenarios + "tasks"});
  ASSERT_EQ(jobs.size(), 1u);
  const scenarios::DetectorImport& import = jobs[0].candidates.import;
  EXPECT_EQ(import.tool_offset, 0.02);
  EXPECT_EQ(import.closing_axis, 'y');
  EXPECT_TRUE(import.X_OD.translation().isApprox(Eigen::Vector3d(1, 0, 0)));
  // the plan reads the file with them
  const BatchPlan plan = PlanBatch(path, jobs);
  ASSERT_EQ(plan.jobs[0].candidates.size(), 2u);
  EXPECT_TRUE(
      plan.jobs[0].candidates[0].X_OG.translation().isApprox(Eigen::Vector3d(1, 0, 0.02), 1e-12));
  EXPECT_TRUE(plan.jobs[0].candidates[0].X_OG.linear().isIdentity(1e-12));
  const std::string axis = ErrorOfJobs(WriteJobs(
      "detector_axis.jsonl", {JobStart("cgn") + R"("candidates": {"file": ")" + candidates +
                              R"(", "format": "contact_graspnet", "closing_axis": "z"}})"}));
  EXPECT_NE(axis.find("line 1: candidates.closing_axis"), std::string::npos) << axis;
  EXPECT_NE(axis.find("\"z\""), std::string::npos) << axis;
  const std::string frame = ErrorOfJobs(
      WriteJobs("detector_frame.jsonl", {JobStart("cgn") + R"("candidates": {"file": ")" +
                                         candidates + R"(", "detector_frame": [1, 0, 0]}})"}));
  EXPECT_NE(frame.find("candidates.detector_frame"), std::string::npos) << frame;
  const std::string sampled = ErrorOfJobs(
      WriteJobs("detector_sampled.jsonl",
                {JobStart("s") + R"("candidates": {"sample": 2, "tool_offset": 0.1}})"}));
  EXPECT_NE(sampled.find("candidates.tool_offset': only with 'file'"), std::string::npos)
      << sampled;
}

}  // namespace
}  // namespace sagat::assessment
