// Shards of a batch (from --shard or a Slurm job array) and what resuming a results file skips.
#include "sagat/batch/shard.h"

#include <sched.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sagat/batch/results_file.h"
#include "sagat/common/error.h"
#include "tests/test_util.h"

namespace sagat::batch {
namespace {

namespace fs = std::filesystem;

using Variables = std::map<std::string, std::string>;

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

// Sets environment variables for its lifetime (and unsets every scheduler's others), restoring
// nothing: the test process has none of them set.
class ScopedEnvironment {
 public:
  explicit ScopedEnvironment(std::map<std::string, std::string> variables)
      : variables_(std::move(variables)) {
    for (const char* name : kSchedulerVariables) unsetenv(name);
    for (const auto& [name, value] : variables_) setenv(name.c_str(), value.c_str(), 1);
  }
  ~ScopedEnvironment() {
    for (const auto& [name, value] : variables_) unsetenv(name.c_str());
  }

  static constexpr const char* kSchedulerVariables[] = {
      "SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_COUNT", "SGE_TASK_ID",
      "SGE_TASK_FIRST",      "SGE_TASK_LAST",        "SGE_TASK_STEPSIZE",      "LSB_JOBINDEX",
      "PBS_ARRAY_INDEX",     "PBS_ARRAYID",          "JOB_COMPLETION_INDEX",   "SAGAT_SHARDS",
      "SLURM_CPUS_PER_TASK"};

 private:
  std::map<std::string, std::string> variables_;
};

// The shard the process environment gives (the default reader, std::getenv).
Shard FromEnvironment(std::map<std::string, std::string> variables, int shards = 0) {
  const ScopedEnvironment environment(std::move(variables));
  return FindShard("", nullptr, shards);
}

// The InputError FindShard throws for these variables.
std::string ErrorFromEnvironment(std::map<std::string, std::string> variables, int shards = 0) {
  const ScopedEnvironment environment(std::move(variables));
  return test::ErrorOf([&] { FindShard("", nullptr, shards); });
}

void ExpectShard(const Shard& shard, int index, int count, const std::string& origin) {
  EXPECT_EQ(shard.index, index) << origin;
  EXPECT_EQ(shard.count, count) << origin;
  EXPECT_EQ(shard.origin, origin);
}

void ExpectNames(const std::string& message, const std::string& variable,
                 const std::string& value) {
  EXPECT_NE(message.find(variable), std::string::npos) << message;
  EXPECT_NE(message.find(value), std::string::npos) << message;
}

TEST(ShardEnvironment, SlurmFromTheProcessEnvironment) {
  ExpectShard(FromEnvironment({{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_COUNT", "8"}}), 5,
              8, "SLURM_ARRAY_TASK_ID/COUNT");
  ExpectShard(FromEnvironment({}), 0, 1, "");
  ExpectNames(
      ErrorFromEnvironment({{"SLURM_ARRAY_TASK_ID", " 5"}, {"SLURM_ARRAY_TASK_COUNT", "8"}}),
      "SLURM_ARRAY_TASK_ID", "' 5'");
  ExpectNames(
      ErrorFromEnvironment({{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_COUNT", "8"}}, 4),
      "--shards", "8 shards SLURM_ARRAY_TASK_COUNT says");
}

TEST(ShardEnvironment, SgeIsOneBasedWithFirstLastAndStep) {
  ExpectShard(FromEnvironment({{"SGE_TASK_ID", "1"}, {"SGE_TASK_LAST", "4"}}), 0, 4,
              "SGE_TASK_ID of SGE_TASK_LAST");
  ExpectShard(FromEnvironment({{"SGE_TASK_ID", "4"}, {"SGE_TASK_LAST", "4"}}), 3, 4,
              "SGE_TASK_ID of SGE_TASK_LAST");
  // qsub -t 10-40:10 gives tasks 10, 20, 30, 40
  ExpectShard(FromEnvironment({{"SGE_TASK_ID", "30"},
                               {"SGE_TASK_FIRST", "10"},
                               {"SGE_TASK_LAST", "40"},
                               {"SGE_TASK_STEPSIZE", "10"}}),
              2, 4, "SGE_TASK_ID of SGE_TASK_LAST");
  // outside an array job SGE sets "undefined"
  ExpectShard(FromEnvironment({{"SGE_TASK_ID", "undefined"}}), 0, 1, "");
  ExpectShard(FromEnvironment({{"SGE_TASK_ID", "2"}}, 3), 1, 3, "SGE_TASK_ID of --shards");
  ExpectNames(ErrorFromEnvironment({{"SGE_TASK_ID", "0"}, {"SGE_TASK_LAST", "4"}}), "SGE_TASK_ID",
              "'0'");
  ExpectNames(ErrorFromEnvironment({{"SGE_TASK_ID", "25"},
                                    {"SGE_TASK_FIRST", "10"},
                                    {"SGE_TASK_LAST", "40"},
                                    {"SGE_TASK_STEPSIZE", "10"}}),
              "SGE_TASK_ID", "'25'");
  ExpectNames(ErrorFromEnvironment({{"SGE_TASK_ID", "1"}, {"SGE_TASK_LAST", "four"}}),
              "SGE_TASK_LAST", "'four'");
  ExpectNames(ErrorFromEnvironment({{"SGE_TASK_ID", "1"}}), "SGE_TASK_ID", "--shards");
}

TEST(ShardEnvironment, LsfIsOneBasedWithTheCountGiven) {
  ExpectShard(FromEnvironment({{"LSB_JOBINDEX", "1"}}, 4), 0, 4, "LSB_JOBINDEX of --shards");
  ExpectShard(FromEnvironment({{"LSB_JOBINDEX", "4"}, {"SAGAT_SHARDS", "4"}}), 3, 4,
              "LSB_JOBINDEX of SAGAT_SHARDS");
  ExpectShard(FromEnvironment({{"LSB_JOBINDEX", "0"}}), 0, 1, "");  // not an array job
  ExpectNames(ErrorFromEnvironment({{"LSB_JOBINDEX", "5"}}, 4), "LSB_JOBINDEX", "'5'");
  ExpectNames(ErrorFromEnvironment({{"LSB_JOBINDEX", "2"}}), "LSB_JOBINDEX", "SAGAT_SHARDS");
  ExpectNames(ErrorFromEnvironment({{"LSB_JOBINDEX", "2"}, {"SAGAT_SHARDS", "-4"}}), "SAGAT_SHARDS",
              "'-4'");
}

TEST(ShardEnvironment, PbsProAndTorqueAreZeroBased) {
  ExpectShard(FromEnvironment({{"PBS_ARRAY_INDEX", "0"}}, 2), 0, 2, "PBS_ARRAY_INDEX of --shards");
  ExpectShard(FromEnvironment({{"PBS_ARRAYID", "1"}, {"SAGAT_SHARDS", "2"}}), 1, 2,
              "PBS_ARRAYID of SAGAT_SHARDS");
  ExpectNames(ErrorFromEnvironment({{"PBS_ARRAY_INDEX", "2"}}, 2), "PBS_ARRAY_INDEX", "'2'");
  ExpectNames(ErrorFromEnvironment({{"PBS_ARRAYID", "1x"}}, 2), "PBS_ARRAYID", "'1x'");
}

TEST(ShardEnvironment, KubernetesIndexedJobs) {
  ExpectShard(FromEnvironment({{"JOB_COMPLETION_INDEX", "3"}, {"SAGAT_SHARDS", "5"}}), 3, 5,
              "JOB_COMPLETION_INDEX of SAGAT_SHARDS");
  ExpectShard(FromEnvironment({{"JOB_COMPLETION_INDEX", "3"}, {"SAGAT_SHARDS", "9"}}, 5), 3, 5,
              "JOB_COMPLETION_INDEX of --shards");  // the option wins
  ExpectNames(ErrorFromEnvironment({{"JOB_COMPLETION_INDEX", "+3"}}, 5), "JOB_COMPLETION_INDEX",
              "'+3'");
  ExpectNames(ErrorFromEnvironment({{"JOB_COMPLETION_INDEX", "0"}}), "JOB_COMPLETION_INDEX",
              "--shards");
}

TEST(ShardEnvironment, AmbiguousOrMisplacedCountsAreRefused) {
  ExpectNames(ErrorFromEnvironment({{"SLURM_ARRAY_TASK_ID", "0"},
                                    {"SLURM_ARRAY_TASK_COUNT", "2"},
                                    {"JOB_COMPLETION_INDEX", "0"}}),
              "JOB_COMPLETION_INDEX", "SLURM_ARRAY_TASK_ID");
  ExpectNames(ErrorFromEnvironment({}, 4), "--shards", "none is set");
  EXPECT_NE(test::ErrorOf([] { FindShard("0/2", nullptr, 2); }).find("not both"),
            std::string::npos);
  // SAGAT_SHARDS alone (no array) leaves the batch whole
  ExpectShard(FromEnvironment({{"SAGAT_SHARDS", "4"}}), 0, 1, "");
}

TEST(AvailableCpus, AffinityMaskOrASmallerSlurmAllocation) {
  cpu_set_t set;
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  const int mask = CPU_COUNT(&set);
  EXPECT_EQ(AvailableCpus(Environment({})), mask);
  EXPECT_EQ(AvailableCpus(Environment({{"SLURM_CPUS_PER_TASK", "1"}})), 1);
  EXPECT_EQ(AvailableCpus(Environment({{"SLURM_CPUS_PER_TASK", "4096"}})), mask);  // larger
  for (const char* bad : {"0", "two", "", "2 "}) {
    ExpectNames(test::ErrorOf([&] {
                  AvailableCpus(Environment({{"SLURM_CPUS_PER_TASK", bad}}));
                }),
                "SLURM_CPUS_PER_TASK", "'" + std::string(bad) + "'");
  }
  EXPECT_EQ(ResolveThreads(3), 3);
  {
    const ScopedEnvironment environment(Variables{{"SLURM_CPUS_PER_TASK", "1"}});
    EXPECT_EQ(ResolveThreads(0), 1);
  }
  EXPECT_EQ(ResolveThreads(0), mask);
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
