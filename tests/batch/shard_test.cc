// Shards of a batch (from --shard or a Slurm job array) and what resuming a results file skips.
#include "batch/shard.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "batch/results_file.h"
#include "common/error.h"
#include "tests/test_util.h"

namespace sagat::batch {
namespace {

namespace fs = std::filesystem;

// An environment of the given variables only.
EnvironmentReader Environment(std::map<std::string, std::string> variables) {
  return [variables = std::move(variables)](const char* name) -> const char* {
    const auto it = variables.find(name);
    return it == variables.end() ? nullptr : it->second.c_str();
  };
}

TEST(Shard, ParsedFromTheOptionOrASlurmArray) {
  const Shard s = ParseShard("2/8");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 8);
  for (const char* bad : {"8/8", "-1/4", "1", "a/4", "1/4x", "1/0", ""}) {
    const std::string message = test::ErrorOf([&] { ParseShard(bad); });
    EXPECT_NE(message.find("--shard"), std::string::npos) << bad << ": " << message;
  }
  // the option wins over the environment
  const auto slurm = Environment({{"SLURM_ARRAY_TASK_ID", "13"},
                                  {"SLURM_ARRAY_TASK_MIN", "10"},
                                  {"SLURM_ARRAY_TASK_COUNT", "4"}});
  EXPECT_EQ(FindShard("1/2", slurm).index, 1);
  const Shard array = FindShard("", slurm);
  EXPECT_EQ(array.index, 3);  // 13 − 10
  EXPECT_EQ(array.count, 4);
  EXPECT_EQ(array.origin, "SLURM_ARRAY_TASK_ID/COUNT");
  EXPECT_EQ(FindShard("", Environment({{"SLURM_ARRAY_TASK_ID", "0"}})).count, 1);  // no count
  const std::string message = test::ErrorOf([&] {
    FindShard("", Environment({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  });
  EXPECT_NE(message.find("SLURM_ARRAY_TASK_ID"), std::string::npos) << message;
  EXPECT_NE(message.find("'x'"), std::string::npos) << message;
  EXPECT_FALSE(
      test::ErrorOf([&] {
        FindShard("", Environment({{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
      }).empty());
}

TEST(Shard, PathNamesTheShard) {
  EXPECT_EQ(ShardPath("out/results.jsonl", {2, 8, "--shard"}), "out/results.shard-2-of-8.jsonl");
  EXPECT_EQ(ShardPath("out/results.jsonl", {}), "out/results.jsonl");
}

TEST(Shard, ResumeSkipsTheFinishedItemsAndRefusesOtherInputs) {
  const std::string out = ::testing::TempDir() + "shard_resume.jsonl";
  fs::remove(out);
  const std::vector<WorkItem> work = {{0, "a"}, {1, "b"}, {2, "c"}};
  // nothing written yet: everything to do
  ResumeState fresh = PrepareResume(out, "h1", work, false, false);
  EXPECT_FALSE(fresh.existing.exists);
  EXPECT_EQ(fresh.todo.size(), 3u);
  {
    ResultsAppender appender(out, R"({"format":"sagat.results/1","input_hash":"h1","meta":{}})");
    appender.Append(R"({"id":"b","x":1})");
  }
  const std::string exists = test::ErrorOf([&] { PrepareResume(out, "h1", work, false, false); });
  EXPECT_NE(exists.find("--resume"), std::string::npos) << exists;
  const ResumeState resumed = PrepareResume(out, "h1", work, true, false);
  EXPECT_EQ(resumed.already, 1u);
  ASSERT_EQ(resumed.todo.size(), 2u);
  EXPECT_EQ(resumed.todo[0].id, "a");
  EXPECT_EQ(resumed.todo[1].id, "c");
  const std::string changed = test::ErrorOf([&] { PrepareResume(out, "h2", work, true, false); });
  EXPECT_NE(changed.find("input_hash"), std::string::npos) << changed;
  EXPECT_NE(changed.find(out), std::string::npos) << changed;
  EXPECT_EQ(PrepareResume(out, "h2", work, true, true).todo.size(), 2u);
  fs::remove(out);
}

}  // namespace
}  // namespace sagat::batch
