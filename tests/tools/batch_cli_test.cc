// `sagat batch` and `sagat merge` as a user runs them: identical results for any thread count,
// MPI rank count and sharding; kill -9 and resume; injected faults; bad input; a read-only
// folder and a full disk. Every run does real rollouts (30 particles to keep them short).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "tests/test_util.h"

namespace {

namespace fs = std::filesystem;
const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

using Result = sagat::test::CommandResult;
using sagat::test::RunCommand;

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// `prefix` goes before the binary (environment variables, mpirun).
Result Sagat(const std::string& args, const std::string& prefix = "") {
  return RunCommand(prefix + " " + SAGAT_BINARY + " " + args);
}

// The result lines of a results file (the header dropped).
std::vector<std::string> ResultLines(const std::string& path) {
  std::vector<std::string> lines;
  std::istringstream in(Read(path));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string Dir() {
  static const std::string dir = [] {
    const std::string d = ::testing::TempDir() + "batch_cli/";
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// Two jobs: four sampled candidates of the blue mug, and a candidates file for the travel mug
// with one malformed entry (a pose element that is not a number).
std::string JobsText(const std::string& faults_a = "", const std::string& faults_b = "") {
  const std::string candidates = Dir() + "travel.json";
  WriteText(candidates, R"({"format": "sagat.candidates/1", "object": "travel_mug", "candidates": [
    {"id": "side", "pose": [0.0, -0.045, 0.07, 0.7071068, 0, 0, 0.7071068], "width": 0.09},
    {"id": "nan_pose", "pose": [0.0, null, 0.07, 0.7071068, 0, 0, 0.7071068], "width": 0.09},
    {"id": "top", "pose": [0.0, 0.0, 0.16, 1, 0, 0, 0], "width": 0.08}]})");
  std::string text = "# two jobs\n";
  text +=
      R"({"id": "mug", "object": "blue_mug", "task": "pour", "library": ")" + kScenarios +
      R"(libraries/blue_mug.json", "candidates": {"sample": 4, "seed": 3}, "seed": 5, "particles": 30)" +
      (faults_a.empty() ? "" : ", \"faults\": {" + faults_a + "}") + "}\n";
  text += R"({"id": "travel", "object": "travel_mug", "task": "pour", "library": ")" + kScenarios +
          R"(libraries/blue_mug.json", "candidates": {"file": "travel.json"}, "particles": 30)" +
          (faults_b.empty() ? "" : ", \"faults\": {" + faults_b + "}") + "}\n";
  return text;
}

std::string JobsFile() {
  static const std::string path = [] {
    const std::string p = Dir() + "jobs.jsonl";
    WriteText(p, JobsText());
    return p;
  }();
  return path;
}

// Exit code of a batch whose work ran with failed rollouts (here: the malformed candidate).
constexpr int kRanWithFailures = 1;

// The uninterrupted single-thread run every other run is compared with.
const std::string& Reference() {
  static const std::string path = [] {
    const std::string out = Dir() + "reference.jsonl";
    const Result r =
        Sagat("batch --jobs " + JobsFile() + " --out " + out + " --threads 1 --log-interval 1");
    EXPECT_EQ(r.code, kRanWithFailures) << r.output;
    return out;
  }();
  return path;
}

TEST(BatchCli, HelpNamesTheOptions) {
  const Result r = Sagat("batch --help");
  EXPECT_EQ(r.code, 0);
  for (const char* option :
       {"--jobs", "--out", "--threads", "--resume", "--shard", "--timeout", "--quiet"}) {
    EXPECT_NE(r.output.find(option), std::string::npos) << option;
  }
  EXPECT_EQ(Sagat("merge --help").code, 0);
}

TEST(BatchCli, ReferenceRunRecordsEveryCandidateWithChecksums) {
  const auto lines = ResultLines(Reference());
  ASSERT_EQ(lines.size(), 7u);  // 4 sampled + 3 in the file
  std::vector<std::string> ids;
  for (const std::string& line : lines) {
    const auto j = nlohmann::json::parse(line);
    ids.push_back(j["id"]);
    EXPECT_TRUE(j.contains("checksum"));
    if (j["candidate"] == "nan_pose") {
      EXPECT_EQ(j["status"], "invalid_candidate");
      EXPECT_NE(j["message"].get<std::string>().find("travel.json"), std::string::npos) << line;
      EXPECT_NE(j["message"].get<std::string>().find("candidates[1].pose"), std::string::npos)
          << line;
    } else {
      EXPECT_NE(j["status"], "error") << line;
      EXPECT_EQ(j["liquid"]["particles"], 30) << line;
    }
  }
  EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
  EXPECT_EQ(ids.front().rfind("mug/", 0), 0u);
}

// A job's results are what `sagat score` gives for the same candidates, scene seed and liquid:
// the batch is the same forward simulation, only spread out.
TEST(BatchCli, ResultsAreThoseOfSagatScore) {
  const std::string candidates = Dir() + "mug_candidates.json";
  const Result c =
      Sagat("candidates --object blue_mug --task pour --sample 4 --seed 3 --out " + candidates);
  ASSERT_EQ(c.code, 0) << c.output;
  const std::string scores = Dir() + "mug_scores.jsonl";
  const Result r = Sagat("score --quiet --library " + kScenarios +
                         "libraries/blue_mug.json --task pour "
                         "--object blue_mug --candidates " +
                         candidates + " --seed 5 --particles 30 --threads 2 --out " + scores);
  ASSERT_EQ(r.code, 0) << r.output;
  std::map<std::string, nlohmann::json> batch;
  for (const std::string& line : ResultLines(Reference())) {
    const auto j = nlohmann::json::parse(line);
    if (j["job"] == "mug") batch[j["candidate"]] = j;
  }
  std::istringstream in(Read(scores));
  std::string line;
  int compared = 0, with_divergence_by_feature = 0;
  while (std::getline(in, line)) {
    const auto s = nlohmann::json::parse(line);
    ASSERT_TRUE(batch.count(s["id"])) << line;
    const auto& b = batch[s["id"]];
    // the pose went through a candidates file (its quaternion renormalised on reading: 1 ulp)
    for (size_t k = 0; k < 7; ++k) {
      EXPECT_NEAR(s["pose"][k].get<double>(), b["pose"][k].get<double>(), 1e-12) << s["id"];
    }
    for (const char* field :
         {"confidence", "kl", "accepted", "status", "success", "liquid", "seed"}) {
      EXPECT_EQ(s[field], b[field]) << field << " of " << s["id"];
    }
    // the nearest α's divergence by feature, for the candidates that had an outcome
    const char* by_feature = "divergence_by_feature";
    ASSERT_EQ(s.contains(by_feature), b.contains(by_feature)) << s["id"];
    if (s.contains(by_feature)) {
      EXPECT_EQ(s[by_feature], b[by_feature]) << s["id"];
      EXPECT_EQ(s[by_feature].size(), 7u) << s["id"];
      ++with_divergence_by_feature;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 4);
  EXPECT_GT(with_divergence_by_feature, 0);
}

TEST(BatchCli, ThreadCountsAndMpiRanksGiveIdenticalFiles) {
  const std::string reference = Read(Reference());
  for (const int threads : {2, 4}) {
    const std::string out = Dir() + "threads" + std::to_string(threads) + ".jsonl";
    const Result r = Sagat("batch --quiet --jobs " + JobsFile() + " --out " + out + " --threads " +
                           std::to_string(threads));
    ASSERT_EQ(r.code, kRanWithFailures) << r.output;
    EXPECT_EQ(Read(out), reference) << threads << " threads";
  }
  for (const int ranks : {2, 3}) {
    const std::string out = Dir() + "ranks" + std::to_string(ranks) + ".jsonl";
    const Result r =
        Sagat("batch --quiet --jobs " + JobsFile() + " --out " + out,
              "mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(ranks));
    ASSERT_EQ(r.code, kRanWithFailures) << r.output;
    EXPECT_NE(r.output.find(std::to_string(ranks) + " MPI ranks"), std::string::npos) << r.output;
    EXPECT_EQ(Read(out), reference) << ranks << " ranks";
  }
  // resuming a finished batch under mpirun runs nothing and releases every rank
  const Result again =
      Sagat("batch --quiet --resume --jobs " + JobsFile() + " --out " + Dir() + "ranks3.jsonl",
            "timeout 120 mpirun --allow-run-as-root --oversubscribe -np 3");
  EXPECT_EQ(again.code, kRanWithFailures) << again.output;
  EXPECT_NE(again.output.find("7 done before, 0 to run"), std::string::npos) << again.output;
}

TEST(BatchCli, ShardsMergeIntoTheSameFile) {
  const std::string out = Dir() + "sharded.jsonl";
  const Result first =
      Sagat("batch --quiet --jobs " + JobsFile() + " --out " + out + " --shard 0/2");
  ASSERT_LE(first.code, kRanWithFailures) << first.output;
  // the second shard from a Slurm job array's variables
  const Result slurm =
      Sagat("batch --quiet --jobs " + JobsFile() + " --out " + out,
            "SLURM_ARRAY_TASK_ID=4 SLURM_ARRAY_TASK_MIN=3 SLURM_ARRAY_TASK_COUNT=2");
  ASSERT_LE(slurm.code, kRanWithFailures) << slurm.output;
  EXPECT_NE(slurm.output.find("shard 1/2 (SLURM"), std::string::npos) << slurm.output;
  const std::string a = Dir() + "sharded.shard-0-of-2.jsonl",
                    b = Dir() + "sharded.shard-1-of-2.jsonl";
  EXPECT_EQ(ResultLines(a).size() + ResultLines(b).size(), 7u);
  const std::string merged = Dir() + "merged.jsonl";
  const Result m = Sagat("merge " + a + " " + b + " --out " + merged);
  ASSERT_EQ(m.code, kRanWithFailures) << m.output;
  EXPECT_EQ(Read(merged), Read(Reference()));
  // shards of another batch (another input hash) do not merge
  std::string other = Read(b);
  other.replace(other.find("sha256:") + 7, 4, "0000");
  WriteText(Dir() + "other.jsonl", other);
  const Result mixed =
      Sagat("merge " + a + " " + Dir() + "other.jsonl --out " + Dir() + "bad.jsonl");
  EXPECT_EQ(mixed.code, 2) << mixed.output;
  EXPECT_NE(mixed.output.find("input_hash"), std::string::npos) << mixed.output;
  EXPECT_FALSE(fs::exists(Dir() + "bad.jsonl"));
  // a shard not given, and a torn one, are named and the merge exits 1
  const Result alone = Sagat("merge " + a + " --out " + Dir() + "alone.jsonl");
  EXPECT_EQ(alone.code, 1) << alone.output;
  EXPECT_NE(alone.output.find("INCOMPLETE"), std::string::npos) << alone.output;
  EXPECT_NE(alone.output.find("shard 1/2 is missing"), std::string::npos) << alone.output;
  std::string torn = Read(b);
  WriteText(Dir() + "torn.shard-1-of-2.jsonl", torn.substr(0, torn.size() - 20));
  const Result cut =
      Sagat("merge " + a + " " + Dir() + "torn.shard-1-of-2.jsonl --out " + Dir() + "cut.jsonl");
  EXPECT_EQ(cut.code, 1) << cut.output;
  EXPECT_NE(cut.output.find("torn.shard-1-of-2.jsonl: 1 torn or invalid lines"), std::string::npos)
      << cut.output;
  EXPECT_NE(cut.output.find("2 of 3 results, 1 missing"), std::string::npos) << cut.output;
}

size_t CountLines(const std::string& path) {
  const std::string text = Read(path);
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Starts a batch and kills it with SIGKILL once `new_lines` more lines have reached `out` and
// `extra` has passed (a moment during the work, whatever the machine's speed). Returns false
// if the batch finished first.
bool RunAndKill(const std::string& args, const std::string& out, size_t new_lines,
                std::chrono::milliseconds extra) {
  const size_t before = fs::exists(out) ? CountLines(out) : 0;
  const pid_t pid = fork();
  if (pid < 0) return false;
  if (pid == 0) {
    const std::string command =
        std::string("exec ") + SAGAT_BINARY + " " + args + " > /dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while ((fs::exists(out) ? CountLines(out) : 0) < before + new_lines &&
         std::chrono::steady_clock::now() < give_up) {
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(extra);
  if (waitpid(pid, &status, WNOHANG) == pid) return false;
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return true;
}

TEST(BatchCli, KillNineAtRandomMomentsThenResumeEqualsAnUninterruptedRun) {
  const std::string out = Dir() + "killed.jsonl";
  fs::remove(out);
  // one thread, so that each kill lands within a rollout or two of the previous one
  const std::string args =
      "batch --quiet --resume --threads 1 --jobs " + JobsFile() + " --out " + out;
  // seeded moments: after 0 or 1 new lines (0: during the start-up, or after the header), plus
  // up to 0.4 s
  std::mt19937 random(20261213);
  std::uniform_int_distribution<int> lines(0, 1), extra_ms(0, 400);
  int interrupted = 0;
  std::string progress;
  for (int kill = 0; kill < 6; ++kill) {
    interrupted +=
        RunAndKill(args, out, lines(random), std::chrono::milliseconds(extra_ms(random)));
    progress += std::to_string(fs::exists(out) ? ResultLines(out).size() : 0) + " ";
  }
  std::printf("result lines after each kill: %s\n", progress.c_str());
  EXPECT_GE(interrupted, 5) << "result lines after each kill: " << progress;
  const Result r = Sagat(args);
  ASSERT_EQ(r.code, kRanWithFailures) << r.output;
  EXPECT_EQ(Read(out), Read(Reference()));
  // a finished batch runs nothing again
  const Result again = Sagat(args);
  ASSERT_EQ(again.code, kRanWithFailures) << again.output;
  EXPECT_NE(again.output.find("7 done before, 0 to run"), std::string::npos) << again.output;
  EXPECT_EQ(Read(out), Read(Reference()));
}

TEST(BatchCli, ExistingResultsAreKeptUnlessResumedAndChangedInputsRefuse) {
  const std::string out = Dir() + "existing.jsonl";
  fs::copy_file(Reference(), out, fs::copy_options::overwrite_existing);
  const Result plain = Sagat("batch --quiet --jobs " + JobsFile() + " --out " + out);
  EXPECT_EQ(plain.code, 2);
  EXPECT_NE(plain.output.find("--resume"), std::string::npos) << plain.output;
  const std::string changed = Dir() + "changed.jsonl";
  std::string text = JobsText();
  text.replace(text.find("\"seed\": 5"), 9, "\"seed\": 6");
  WriteText(changed, text);
  const Result resumed = Sagat("batch --quiet --resume --jobs " + changed + " --out " + out);
  EXPECT_EQ(resumed.code, 2);
  EXPECT_NE(resumed.output.find("input_hash"), std::string::npos) << resumed.output;
  EXPECT_NE(resumed.output.find("--allow-changed-inputs"), std::string::npos) << resumed.output;
  EXPECT_EQ(Read(out), Read(Reference()));
}

// --allow-changed-inputs runs again only the results of the jobs whose inputs changed (here the
// blue mug's scene seed) and gives the file a fresh run of the new jobs gives; the results of a
// job no longer in the jobs file are moved aside, not lost.
TEST(BatchCli, ChangedInputsRunAgainOnlyTheJobsThatChanged) {
  std::string text = JobsText();
  text.replace(text.find("\"seed\": 5"), 9, "\"seed\": 6");
  const std::string changed = Dir() + "changed_seed.jsonl";
  WriteText(changed, text);
  const std::string fresh = Dir() + "changed_fresh.jsonl";
  fs::remove(fresh);
  ASSERT_EQ(Sagat("batch --quiet --jobs " + changed + " --out " + fresh).code, kRanWithFailures);
  const std::string out = Dir() + "changed_resumed.jsonl";
  fs::copy_file(Reference(), out, fs::copy_options::overwrite_existing);
  const Result r =
      Sagat("batch --quiet --resume --allow-changed-inputs --jobs " + changed + " --out " + out);
  ASSERT_EQ(r.code, kRanWithFailures) << r.output;
  EXPECT_NE(r.output.find("3 done before, 4 to run (4 of them again"), std::string::npos)
      << r.output;
  EXPECT_EQ(Read(out), Read(fresh));
  // only the mug's job left: the travel mug's three results go to OUT.stale
  const std::string mug_only = Dir() + "mug_only.jsonl";
  WriteText(mug_only, text.substr(0, text.find("{\"id\": \"travel\"")));
  fs::remove(out + ".stale");
  const Result fewer =
      Sagat("batch --quiet --resume --allow-changed-inputs --jobs " + mug_only + " --out " + out);
  ASSERT_EQ(fewer.code, 0) << fewer.output;
  EXPECT_NE(fewer.output.find("3 results of jobs no longer in the jobs file moved to"),
            std::string::npos)
      << fewer.output;
  EXPECT_EQ(ResultLines(out).size(), 4u);
  ASSERT_EQ(ResultLines(out + ".stale").size(), 3u);
  for (const std::string& line : ResultLines(out + ".stale"))
    EXPECT_EQ(nlohmann::json::parse(line)["job"], "travel") << line;
}

// A timed-out result is a wall-clock stop another run may not hit: --resume runs it again unless
// --keep-timeouts.
TEST(BatchCli, TimedOutResultsRunAgainOnResume) {
  std::string first;
  for (const std::string& line : ResultLines(Reference())) {
    const auto j = nlohmann::json::parse(line);
    if (j["job"] == "mug") {
      first = j["candidate"];
      break;
    }
  }
  const std::string jobs = Dir() + "timeouts.jsonl";
  WriteText(jobs, JobsText("\"" + first + "\": \"timeout\""));
  const std::string out = Dir() + "timeouts_out.jsonl";
  fs::remove(out);
  ASSERT_EQ(Sagat("batch --quiet --jobs " + jobs + " --out " + out).code, kRanWithFailures);
  const Result kept =
      Sagat("batch --quiet --resume --keep-timeouts --jobs " + jobs + " --out " + out);
  EXPECT_NE(kept.output.find("7 done before, 0 to run"), std::string::npos) << kept.output;
  const Result again = Sagat("batch --quiet --resume --jobs " + jobs + " --out " + out);
  EXPECT_NE(again.output.find("6 done before, 1 to run (1 of them again: timed out)"),
            std::string::npos)
      << again.output;
}

TEST(BatchCli, InjectedFaultsAreRecordedAndEveryOtherResultIsUnchanged) {
  // the ids of the first three sampled candidates of the blue mug
  std::vector<std::string> sampled;
  for (const std::string& line : ResultLines(Reference())) {
    const auto j = nlohmann::json::parse(line);
    if (j["job"] == "mug") sampled.push_back(j["candidate"]);
  }
  ASSERT_GE(sampled.size(), 3u);
  const std::string jobs = Dir() + "faults.jsonl";
  WriteText(jobs, JobsText("\"" + sampled[0] + "\": \"unstable\", \"" + sampled[1] +
                               "\": \"timeout\", \"" + sampled[2] + "\": \"integrator\"",
                           "\"top\": \"exception\""));
  const std::string out = Dir() + "faults_hash.jsonl";
  const Result r = Sagat("batch --quiet --threads 2 --jobs " + jobs + " --out " + out);
  EXPECT_EQ(r.code, kRanWithFailures) << r.output;
  int failed_before = 0;
  for (const std::string& line : ResultLines(Reference())) {
    const std::string status = nlohmann::json::parse(line)["status"];
    failed_before += status == "invalid_candidate" || status == "sim_unstable" || status == "error";
  }
  EXPECT_NE(r.output.find(std::to_string(failed_before + 4) + " failed rollouts"),
            std::string::npos)
      << r.output;
  const std::map<std::string, std::string> expected = {{"mug/" + sampled[0], "sim_unstable"},
                                                       {"mug/" + sampled[1], "timed_out"},
                                                       {"mug/" + sampled[2], "integrator_failed"},
                                                       {"travel/top", "error"},
                                                       {"travel/nan_pose", "invalid_candidate"}};
  const auto faulty = ResultLines(out), clean = ResultLines(Reference());
  ASSERT_EQ(faulty.size(), clean.size());
  for (size_t i = 0; i < clean.size(); ++i) {
    const auto j = nlohmann::json::parse(faulty[i]);
    const auto it = expected.find(j["id"]);
    if (it == expected.end() || it->second == "invalid_candidate") {
      // bit-identical to the clean run but for the job's hash (its line names the faults)
      const auto without_hash = [](const std::string& line) {
        auto result = nlohmann::json::parse(line);
        result.erase("job_hash");
        result.erase("checksum");
        return result.dump();
      };
      EXPECT_NE(faulty[i], clean[i]);
      EXPECT_EQ(without_hash(faulty[i]), without_hash(clean[i]));
    } else {
      EXPECT_EQ(j["status"], it->second) << faulty[i];
      EXPECT_FALSE(j["message"].get<std::string>().empty()) << faulty[i];
    }
  }
}

TEST(BatchCli, BadJobsNameTheFileLineFieldAndValue) {
  struct Case {
    std::string line, expect;
  };
  const std::string library = kScenarios + "libraries/blue_mug.json";
  const std::vector<Case> cases = {
      {R"({"id": "a", "task": "pour", "library": ")" + library +
           R"(", "candidates": {"sample": 2}})",
       "line 1: object"},
      {R"({"id": "a", "object": "blue_mug", "task": "pour", "library": ")" + library +
           R"(", "candidates": {"sample": 2}, "colour": 1})",
       "line 1: colour"},
      {R"({"id": "a", "object": "no_such_mug", "task": "pour", "library": ")" + library +
           R"(", "candidates": {"sample": 2}})",
       "'no_such_mug'"},
      {R"({"id": "a", "object": "blue_mug", "task": "pour", "library": ")" + library +
           R"(", "candidates": {"sample": 2}, "faults": {"x": "crash"}})",
       "'crash'"},
      {R"({"id": "a", "object": "blue_mug", "task": "pour", "library": ")" + library +
           R"(", "candidates": {"sample": 0}})",
       "candidates.sample"},
      {R"({"id": "a", "object": "blue_mug", "task": "pour", "library": ")" + library +
           R"(", "candidates": {"sample": 2}, "particles": 4294967297})",
       "line 1: particles': must be ≤ 2147483647, got 4294967297"},
      {R"({"id": "a", "object": "blue_mug", "task": "pour", "library": ")" + library +
           R"(", "candidates": {"sample": 2}, "seeds": [1, 18446744073709551615]})",
       "seeds[1]': must be ≤ 9223372036854775807, got 18446744073709551615"},
      {"{not json", "line 1"},
  };
  for (const Case& c : cases) {
    const std::string jobs = Dir() + "bad.jsonl";
    WriteText(jobs, c.line + "\n");
    const std::string out = Dir() + "bad_out.jsonl";
    fs::remove(out);
    const Result r = Sagat("batch --quiet --jobs " + jobs + " --out " + out);
    EXPECT_EQ(r.code, 2) << c.line << "\n" << r.output;
    EXPECT_NE(r.output.find("bad.jsonl"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.expect << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

// A read-only folder and a full disk, on a small tmpfs in a private mount namespace.
TEST(BatchCli, ReadOnlyFolderAndFullDiskGiveClearErrorsAndKeepEarlierResults) {
  if (RunCommand("unshare -rm true").code != 0)
    GTEST_SKIP() << "no user namespaces for a private tmpfs";
  // earlier results: the reference's header and first two results
  const auto lines = ResultLines(Reference());
  const std::string header = Read(Reference()).substr(0, Read(Reference()).find('\n') + 1);
  const std::string partial = Dir() + "partial.jsonl";
  WriteText(partial, header + lines[0] + "\n" + lines[1] + "\n");
  const std::string mnt = Dir() + "mnt";
  fs::create_directories(mnt);
  const std::string batch = std::string(SAGAT_BINARY) +
                            " batch --quiet --resume --threads 1 --jobs " + JobsFile() + " --out " +
                            mnt + "/results.jsonl";
  const std::string keep =
      " ; code=$? ; cp " + mnt + "/results.jsonl " + Dir() + "after.jsonl ; exit $code";
  // read-only
  Result r = RunCommand("unshare -rm sh -c 'mount -t tmpfs -o size=1m tmpfs " + mnt + " && cp " +
                        partial + " " + mnt + "/results.jsonl && mount -o remount,ro " + mnt +
                        " && " + batch + keep + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("results.jsonl"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Read-only file system"), std::string::npos) << r.output;
  EXPECT_EQ(Read(Dir() + "after.jsonl"), Read(partial));
  // full: the filler takes every byte left
  r = RunCommand("unshare -rm sh -c 'mount -t tmpfs -o size=64k tmpfs " + mnt + " && cp " +
                 partial + " " + mnt + "/results.jsonl && (dd if=/dev/zero of=" + mnt +
                 "/filler bs=1k 2>/dev/null; true) && " + batch + keep + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  const auto after = ResultLines(Dir() + "after.jsonl");
  ASSERT_GE(after.size(), 2u);
  EXPECT_EQ(after[0], lines[0]);
  EXPECT_EQ(after[1], lines[1]);
  // a finished file on read-only media resumes as nothing to do
  r = RunCommand("unshare -rm sh -c 'mount -t tmpfs -o size=1m tmpfs " + mnt + " && cp " +
                 Reference() + " " + mnt + "/results.jsonl && mount -o remount,ro " + mnt + " && " +
                 batch + keep + "'");
  EXPECT_EQ(r.code, kRanWithFailures) << r.output;
  EXPECT_NE(r.output.find("7 done before, 0 to run"), std::string::npos) << r.output;
  EXPECT_EQ(Read(Dir() + "after.jsonl"), Read(Reference()));
}

}  // namespace

// Jobs whose task files differ only in the contact breaking threshold, which Bullet keeps in a
// process-wide global: each world applies its own, so the batch runs, and gives the same file
// on one thread, two threads and when resumed.
TEST(BatchCli, JobsOfDifferentContactThresholdsRunInOneBatch) {
  const std::string pour = Read(kScenarios + "tasks/pour.yaml");
  const std::string key = "contact_breaking_threshold: 0.001";
  ASSERT_NE(pour.find(key), std::string::npos);
  // copies in the test's folder, their relative paths made absolute
  std::string tight = pour;
  for (size_t at = tight.find("../"); at != std::string::npos; at = tight.find("../", at)) {
    tight.replace(at, 3, kScenarios);
  }
  std::string loose = tight;
  loose.replace(loose.find(key), key.size(), "contact_breaking_threshold: 0.003");
  const std::string tight_task = Dir() + "tight_pour.yaml", loose_task = Dir() + "loose_pour.yaml";
  WriteText(tight_task, tight);
  WriteText(loose_task, loose);
  std::string jobs;
  for (const std::string& task : {tight_task, loose_task}) {
    jobs +=
        R"({"id": ")" + std::string(task == loose_task ? "loose" : "tight") +
        R"(", "object": "blue_mug", "task": ")" + task + R"(", "library": ")" + kScenarios +
        R"(libraries/blue_mug.json", "candidates": {"sample": 2, "seed": 3}, "particles": 30})" +
        "\n";
  }
  const std::string jobs_file = Dir() + "thresholds.jsonl";
  WriteText(jobs_file, jobs);
  const std::string one = Dir() + "thresholds1.jsonl", two = Dir() + "thresholds2.jsonl";
  const Result r1 = Sagat("batch --quiet --jobs " + jobs_file + " --out " + one + " --threads 1");
  const Result r2 = Sagat("batch --quiet --jobs " + jobs_file + " --out " + two + " --threads 2");
  ASSERT_LE(r1.code, 1) << r1.output;
  ASSERT_LE(r2.code, 1) << r2.output;
  EXPECT_EQ(Read(one), Read(two));
  const std::vector<std::string> lines = ResultLines(one);
  ASSERT_EQ(lines.size(), 4u);
  // resuming the finished file runs nothing and keeps it
  const Result again =
      Sagat("batch --quiet --resume --jobs " + jobs_file + " --out " + one + " --threads 2");
  EXPECT_LE(again.code, 1) << again.output;
  EXPECT_EQ(ResultLines(one), lines);
}

TEST(BatchCli, MergeRefusesADeviceAndJobsRefuseAKeyGivenTwice) {
  const Result device = Sagat("merge /dev/zero --out " + Dir() + "merged_zero.jsonl");
  EXPECT_EQ(device.code, 2) << device.output;
  EXPECT_NE(device.output.find("/dev/zero: the results file is not a regular file"),
            std::string::npos)
      << device.output;
  const std::string jobs = Dir() + "twice.jsonl";
  WriteText(jobs, R"({"id": "a", "object": "blue_mug", "task": "pour", "object": "travel_mug"})"
                  "\n");
  const Result twice = Sagat("batch --jobs " + jobs + " --out " + Dir() + "twice_out.jsonl");
  EXPECT_EQ(twice.code, 2) << twice.output;
  EXPECT_NE(twice.output.find("line 1: object"), std::string::npos) << twice.output;
  EXPECT_NE(twice.output.find("given twice"), std::string::npos) << twice.output;
  EXPECT_FALSE(fs::exists(Dir() + "twice_out.jsonl"));
}
