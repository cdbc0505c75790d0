// `sagat experiment` end to end on the quick configuration (real rollouts), the report against
// its raw records, the perturbed trials' seeds and parameters, reproducibility, and config errors.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "sagat/assessment/threshold.h"
#include "sagat/common/error.h"
#include "sagat/experiments/config.h"
#include "sagat/experiments/report.h"
#include "sagat/experiments/runner.h"
#include "sagat/rendering/media.h"
#include "tests/test_util.h"

namespace sagat::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios";

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<json> ReadLines(const std::string& path) {
  std::vector<json> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) lines.push_back(json::parse(line));
  return lines;
}

struct CommandRun {
  int code;
  std::string output;
};

CommandRun RunSagat(const std::string& args) {
  const std::string log = ::testing::TempDir() + "experiment_output.txt";
  const int status =
      std::system((std::string(SAGAT_BINARY) + " " + args + " > " + log + " 2>&1").c_str());
  return {WEXITSTATUS(status), Read(log)};
}

// the quick experiment, run once for the tests that read its output
const std::string& QuickDir() {
  static const std::string dir = [] {
    const std::string out = ::testing::TempDir() + "experiment_quick";
    fs::remove_all(out);
    const CommandRun r = RunSagat("experiment --config " + kScenarios +
                                  "/experiments/quick.yaml --out " + out + " --quiet");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("Table I"), std::string::npos) << r.output;
    return out;
  }();
  return dir;
}

TEST(Experiment, QuickRunsEndToEndAndWritesEveryOutput) {
  const std::string& dir = QuickDir();
  for (const char* name : {"report.md", "table1.csv", "rejection.csv", "spatial.csv",
                           "efficiency.csv", "roc_pour.csv", "roc_pour.png", "table1.png",
                           "selection.jsonl", "trials.jsonl", "cells.jsonl", "timing.json"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + name)) << name;
  }
  const std::string report = Read(dir + "/report.md");
  for (const char* section : {"## Table I", "## Rejection rate", "## Spatial similarity d_h",
                              "## One-shot efficiency", "## ROC", "## Pictures"}) {
    EXPECT_NE(report.find(section), std::string::npos) << section;
  }
  // it opens with the headline and its table of paired intervals
  EXPECT_EQ(report.find("**Headline.**"), report.find('\n') + 2);
  EXPECT_LT(report.find("| task | cells | stand-alone | +sagat − stand-alone"),
            report.find("## Table I"));
  // sheets of the two picks where they differ, captioned above the 3 x 4 frames
  for (const json& cell : ReadLines(dir + "/cells.jsonl")) {
    for (const char* arm : {"stand_alone", "sagat"}) {
      const std::string sheet = cell[arm]["contact_sheet"];
      if (cell["same_pick"].get<bool>()) {
        EXPECT_EQ(sheet, "") << "one pick for both arms";
      }
      if (sheet.empty()) continue;  // a pick without task frames (unreachable) draws none
      ASSERT_TRUE(fs::exists(dir + "/pictures/" + sheet)) << sheet;
      EXPECT_NE(report.find("pictures/" + sheet), std::string::npos);
      const RgbImage picture = rendering::ReadImage(dir + "/pictures/" + sheet);
      EXPECT_EQ(picture.height, 3 * 240 + 2 * 2 + 3 * 18) << sheet;
    }
  }
}

// a run killed with SIGKILL during its trials resumes to the same report and records
TEST(Experiment, KilledRunResumesToTheSameReport) {
  const std::string& reference = QuickDir();
  const std::string out = ::testing::TempDir() + "experiment_killed";
  fs::remove_all(out);
  const std::string command = std::string(SAGAT_BINARY) + " experiment --config " + kScenarios +
                              "/experiments/quick.yaml --out " + out + " --quiet";
  // the header and 4 trials in the journal, then the kill
  ASSERT_TRUE(test::RunAndKillAtLines(command, out + "/trials.journal", 5));
  ASSERT_FALSE(fs::exists(out + "/report.md"));
  const CommandRun r = RunSagat(command.substr(std::string(SAGAT_BINARY).size() + 1) + " --resume");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("resumed: "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("resumed: 0 trials"), std::string::npos) << r.output;
  for (const char* name : {"report.md", "table1.csv", "efficiency.csv", "selection.jsonl",
                           "trials.jsonl", "cells.jsonl", "trials.journal"}) {
    EXPECT_EQ(Read(out + "/" + name), Read(reference + "/" + name)) << name;
  }
  // a journal of other inputs is refused, naming it
  std::string journal = Read(out + "/trials.journal");
  const size_t hash = journal.find("\"input_hash\":\"") + 14;
  journal[hash] = journal[hash] == '0' ? '1' : '0';
  std::ofstream(out + "/trials.journal") << journal;
  const CommandRun refused =
      RunSagat(command.substr(std::string(SAGAT_BINARY).size() + 1) + " --resume");
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("trials.journal"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("input_hash"), std::string::npos) << refused.output;
}

TEST(Experiment, TablesAgreeWithTheRawRecords) {
  const std::string& dir = QuickDir();
  const auto trials = ReadLines(dir + "/trials.jsonl");
  const auto cells = ReadLines(dir + "/cells.jsonl");
  const auto selection = ReadLines(dir + "/selection.jsonl");
  ASSERT_EQ(cells.size(), 2u);  // two objects, one task
  // a cell is infeasible when nothing in it succeeded; its trials stay out of the task's rates
  std::set<std::string> infeasible;
  for (const json& cell : cells) {
    bool any = cell["selection_successes"].get<int>() > 0;
    for (const char* arm : {"stand_alone", "sagat", "sagat_argmax"})
      any = any || cell[arm]["successes"].get<int>() > 0;
    EXPECT_EQ(cell["infeasible"].get<bool>(), !any) << cell.dump();
    if (!any)
      infeasible.insert(cell["task"].get<std::string>() + "/" + cell["object"].get<std::string>());
  }
  // successes per (task, object, arm) and per (task, arm), from the trials
  std::map<std::string, std::pair<int, int>> counts;
  for (const json& t : trials) {
    const std::string cell = t["task"].get<std::string>() + "/" + t["object"].get<std::string>();
    std::vector<std::string> keys = {cell + "/" + t["arm"].get<std::string>()};
    if (!infeasible.count(cell))
      keys.push_back(t["task"].get<std::string>() + "/all/" + t["arm"].get<std::string>());
    for (const std::string& key : keys) {
      counts[key].first += t["success"].get<bool>();
      counts[key].second += 1;
    }
  }
  const std::string table1 = Read(dir + "/table1.csv");
  std::istringstream rows(table1);
  std::string row;
  std::getline(rows, row);  // header
  int checked = 0;
  while (std::getline(rows, row)) {
    std::vector<std::string> f;
    std::stringstream s(row);
    for (std::string field; std::getline(s, field, ',');) f.push_back(field);
    if (f.size() == 9) f.push_back("");  // a task's row has an empty last field
    ASSERT_EQ(f.size(), 10u) << row;
    const auto& [successes, n] = counts[f[0] + "/" + f[1] + "/" + f[2]];
    EXPECT_EQ(std::stoi(f[4]), successes) << row;
    EXPECT_EQ(std::stoi(f[5]), n) << row;
    const double rate = std::stod(f[6]);
    EXPECT_NEAR(rate, n ? double(successes) / n : 0, 1e-5) << row;
    EXPECT_GE(rate, std::stod(f[7]) - 1e-9);
    EXPECT_LE(rate, std::stod(f[8]) + 1e-9);
    EXPECT_GE(std::stod(f[7]), 0);
    EXPECT_LE(std::stod(f[8]), 1);
    ++checked;
  }
  EXPECT_EQ(checked, 2 * 4 + 4);  // four arms per object, and per task
  // the report's Table I rows are those rates
  const std::string report = Read(dir + "/report.md");
  for (const char* arm : {"stand_alone", "sagat"}) {
    const auto& [s, n] = counts[std::string("pour/all/") + arm];
    EXPECT_EQ(n, (2 - static_cast<int>(infeasible.size())) * 3);  // feasible objects × 3 trials
    EXPECT_NE(report.find(FormatRate(CalcWilsonRate(s, n))), std::string::npos) << arm;
  }
  // rejection and one-shot counts from the selection rollouts
  for (const json& cell : cells) {
    int n = 0, rejected = 0, first_accepted = -1;
    for (const json& e : selection) {
      if (e["object"] != cell["object"]) continue;
      ++n;
      rejected += !e["accepted"].get<bool>();
      const int position = e["one_shot_position"];
      if (e["accepted"].get<bool>() && (first_accepted < 0 || position < first_accepted))
        first_accepted = position;
    }
    EXPECT_EQ(cell["candidates"].get<int>(), n);
    EXPECT_EQ(cell["rejected"].get<int>(), rejected);
    EXPECT_EQ(cell["one_shot"]["rollouts"].get<int>(), first_accepted < 0 ? n : first_accepted + 1);
    EXPECT_EQ(cell["one_shot"]["found"].get<bool>(), first_accepted >= 0);
    EXPECT_EQ(cell["exhaustive_rollouts"].get<int>(), n);
    EXPECT_GE(cell["random_order"]["mean_rollouts"].get<double>(), 1);
    EXPECT_LE(cell["random_order"]["mean_rollouts"].get<double>(), n);
    EXPECT_EQ(cell["stand_alone"]["trials"].get<int>(), 3);
    EXPECT_EQ(cell["sagat"]["trials"].get<int>(), 3);
    EXPECT_EQ(cell["sagat_argmax"]["trials"].get<int>(), 3);
    // the arg-max variant takes the highest confidence of the cell
    double best = 0;
    for (const json& e : selection) {
      if (e["object"] == cell["object"] && e["task"] == cell["task"])
        best = std::max(best, e["confidence"].get<double>());
    }
    EXPECT_EQ(cell["sagat_argmax"]["confidence"].get<double>(), best);
  }
}

TEST(Experiment, TrialsRecordSeedsAndParametersThatDifferFromTheSelection) {
  const auto trials = ReadLines(QuickDir() + "/trials.jsonl");
  const auto selection = ReadLines(QuickDir() + "/selection.jsonl");
  std::map<std::string, uint64_t> selection_seed;
  for (const json& e : selection)
    selection_seed[e["object"].get<std::string>() + "/" + e["id"].get<std::string>()] = e["seed"];
  std::set<uint64_t> seeds;
  std::set<double> frictions;
  for (const json& t : trials) {
    const uint64_t seed = t["seed"];
    EXPECT_EQ(
        t["selection_seed"].get<uint64_t>(),
        selection_seed.at(t["object"].get<std::string>() + "/" + t["grasp"].get<std::string>()));
    EXPECT_NE(seed, t["selection_seed"].get<uint64_t>());
    seeds.insert(seed);
    const double mu = t["friction"];
    EXPECT_GE(mu, 0.6);
    EXPECT_LE(mu, 1.0);
    frictions.insert(mu);
    EXPECT_GT(t["particles"].get<int>(), 0);
    double offset = 0;
    for (const double v : t["position_offset_mm"]) offset += v * v;
    EXPECT_LE(std::sqrt(offset), 3.0 + 1e-9);
    EXPECT_LE(t["rotation_offset_deg"].get<double>(), 3.0 + 1e-9);
    ASSERT_FALSE(t["target_offset_mm"].is_null());  // pour has a target
  }
  // 2 objects × 3 trials, each drawn afresh; the arms of one trial share it (paired)
  EXPECT_EQ(seeds.size(), 6u);
  EXPECT_EQ(frictions.size(), 6u);
}

// The hand-frame arm runs the stand-alone pick in the same trials with the taught hand path:
// same grasp and draws, its own rollouts (on the quick cells the hand path is mostly
// unreachable from grasps the object-centric policy pours from).
TEST(Experiment, HandFrameArmRunsTheStandAlonePickWithTheHandFramePolicy) {
  const auto trials = ReadLines(QuickDir() + "/trials.jsonl");
  std::map<std::string, json> stand_alone;
  const auto key = [](const json& t) {
    return t["object"].get<std::string>() + "/" + t["grasp"].get<std::string>() + "/" +
           std::to_string(t["trial"].get<int>());
  };
  for (const json& t : trials) {
    if (t["arm"] == "stand_alone") stand_alone[key(t)] = t;
  }
  int paired = 0, differ = 0;
  for (const json& t : trials) {
    if (t["arm"] != "stand_alone_hand") continue;
    ASSERT_TRUE(stand_alone.count(key(t))) << t.dump();
    const json& a = stand_alone.at(key(t));
    for (const char* field : {"seed", "friction", "particles", "position_offset_mm"})
      EXPECT_EQ(t[field], a[field]) << field;
    ++paired;
    differ +=
        t["status"] != a["status"] || t["success"] != a["success"] || t["liquid"] != a["liquid"];
  }
  EXPECT_EQ(paired, 2 * 3);
  EXPECT_GT(differ, 0) << "the hand-frame arm gave the object-centric policy's outcomes";
  const std::string report = Read(QuickDir() + "/report.md");
  EXPECT_NE(report.find("the stand-alone pick with the hand-frame policy"), std::string::npos);
}

// Two replicates (scene seeds) on one and on two threads: bit-identical outputs.
TEST(Experiment, SameConfigurationGivesTheSameReportOnAnyThreadCount) {
  const std::string config =
      test::Write("tiny_experiment.yaml",
                  "name: tiny\nlibrary: " + kScenarios +
                      "/libraries/blue_mug.json\n"
                      "objects: [travel_mug]\ntasks: [handover]\nseeds: [3, 4]\n"
                      "candidates: {in_region: 3, max_sample: 100}\ntrials: 2\nrandom_orders: 20\n"
                      "particle_scale: 0.3\npictures: false\n");
  std::string reports[2];
  for (int threads = 1; threads <= 2; ++threads) {
    const std::string out = ::testing::TempDir() + "experiment_tiny_" + std::to_string(threads);
    fs::remove_all(out);
    const CommandRun r = RunSagat("experiment --config " + config + " --out " + out +
                                  " --quiet --threads " + std::to_string(threads));
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* name : {"report.md", "table1.csv", "efficiency.csv", "selection.jsonl",
                             "trials.jsonl", "cells.jsonl"}) {
      reports[threads - 1] += Read(out + "/" + name);
    }
  }
  EXPECT_FALSE(reports[0].empty());
  EXPECT_NE(reports[0].find("\"seed\":4"), std::string::npos) << "the second replicate's cells";
  EXPECT_EQ(reports[0], reports[1]);
  // the report's per-object AUC pools the object's selection rollouts of both seeds
  const std::string out = ::testing::TempDir() + "experiment_tiny_1";
  std::vector<double> confidence;
  std::vector<bool> success;
  for (const json& e : ReadLines(out + "/selection.jsonl")) {
    confidence.push_back(e["confidence"].get<double>());
    success.push_back(e["success"]["ok"].get<bool>());
  }
  ASSERT_EQ(confidence.size(), 6u);
  const auto positives = std::count(success.begin(), success.end(), true);
  const bool both = positives > 0 && positives < 6;
  const std::string report = Read(out + "/report.md");
  // the particles are listed once per object and task, not once per seed
  const size_t particles = report.find("travel_mug/handover ");
  ASSERT_NE(particles, std::string::npos) << report;
  EXPECT_EQ(report.find("travel_mug/handover ", particles + 1), std::string::npos) << report;
  const size_t row = report.find("| handover | ", report.find("Within each object"));
  ASSERT_NE(row, std::string::npos) << report;
  const std::string line = report.substr(row, report.find('\n', row) - row);
  char auc[16];
  std::snprintf(auc, sizeof auc, " %.2f |", both ? assessment::CalcRocAuc(confidence, success) : 0);
  EXPECT_NE(line.find(both ? std::string(auc) : std::string(" – |")), std::string::npos) << line;
  EXPECT_NE(line.find(both ? " | 1 |" : " | 0 |"), std::string::npos) << line;
}

// an object no grasp can serve counts against neither arm: Table I leaves it out and names it
TEST(ExperimentReport, InfeasibleCellsAreListedAndLeftOutOfTheRates) {
  auto arm = [](const char* name, int successes, int trials) {
    ArmResult a;
    a.arm = name;
    a.candidate = 0;
    for (int k = 0; k < trials; ++k) {
      TrialResult t;
      t.success = k < successes;
      a.trials.push_back(t);
    }
    return a;
  };
  ExperimentResult result;
  CellResult served, infeasible;
  served.object = "cup";
  infeasible.object = "bowl";
  for (CellResult* c : {&served, &infeasible}) c->task = "shake";
  served.stand_alone = arm("stand_alone", 2, 4);
  served.sagat = arm("sagat", 3, 4);
  served.sagat_argmax = arm("sagat_argmax", 4, 4);
  infeasible.stand_alone = arm("stand_alone", 0, 4);
  infeasible.sagat = arm("sagat", 0, 4);
  infeasible.sagat_argmax = arm("sagat_argmax", 0, 4);
  infeasible.infeasible = true;
  result.cells = {served, infeasible};
  const std::string table = FormatTableOne(result);
  EXPECT_NE(table.find("2/4 = 50.0 %"), std::string::npos) << table;  // not 2/8
  EXPECT_NE(table.find("3/4 = 75.0 %"), std::string::npos) << table;
  EXPECT_NE(
      table.find("infeasible (no grasp tried succeeded; left out of the rates): shake on bowl"),
      std::string::npos)
      << table;
  // with every cell of the task infeasible, the task has no rate and the mean has no term
  result.cells = {infeasible};
  EXPECT_NE(FormatTableOne(result).find("0/0 = 0.0 %"), std::string::npos);
}

// a cell not evaluated in every seed is said once, with every seed it was skipped in
TEST(ExperimentReport, SkippedCellsNameEverySeed) {
  ExperimentResult result;
  result.config.seeds = {1, 2, 3};
  const std::string no_region = "the object has no grasp region for the task";
  result.skipped = {{"ashtray", "handover", no_region, 1},
                    {"spoon", "handover", "no candidate in G* among the 8 the sampler found", 1},
                    {"ashtray", "handover", no_region, 2},
                    {"ashtray", "handover", no_region, 3}};
  EXPECT_EQ(
      FormatSkippedCells(result),
      (std::vector<std::string>{
          "handover on ashtray (" + no_region + ") in seeds 1, 2, 3",
          "handover on spoon (no candidate in G* among the 8 the sampler found) in seeds 1"}));
  result.config.seeds = {1};
  result.skipped.resize(2);
  const std::vector<std::string> single = FormatSkippedCells(result);
  ASSERT_EQ(single.size(), 2u);
  for (const std::string& line : single) EXPECT_EQ(line.find("in seeds"), std::string::npos);
}

// hand-computed cases of the exact sign test and the paired bootstrap
TEST(ExperimentStatistics, SignTestAndPairedDifference) {
  EXPECT_DOUBLE_EQ(CalcSignTestP(0, 0), 1.0);
  EXPECT_NEAR(CalcSignTestP(5, 0), 2.0 / 32, 1e-12);         // 2 · (1/2)^5
  EXPECT_NEAR(CalcSignTestP(1, 9), 2 * 11.0 / 1024, 1e-12);  // 2 · (C(10,0) + C(10,1)) / 2^10
  EXPECT_DOUBLE_EQ(CalcSignTestP(3, 3), 1.0);
  // every cell +4 of 16: the difference is 25 points whatever the resample
  std::vector<PairedCell> same(6, PairedCell{0, 8, 12, 16});
  const PairedDifference d = CalcPairedDifference(same);
  EXPECT_DOUBLE_EQ(d.difference, 0.25);
  EXPECT_DOUBLE_EQ(d.low, 0.25);
  EXPECT_DOUBLE_EQ(d.high, 0.25);
  EXPECT_EQ(d.better, 6);
  EXPECT_FALSE(d.contains_zero());
  // two groups (tasks): the mean of their pooled differences, +0.5 and −0.25
  const PairedDifference m =
      CalcPairedDifference({{0, 0, 16, 16}, {0, 8, 8, 16}, {1, 16, 12, 16}, {1, 16, 12, 16}});
  EXPECT_DOUBLE_EQ(m.difference, 0.5 * (16.0 / 32 - 8.0 / 32));
  EXPECT_LE(m.low, m.difference);
  EXPECT_GE(m.high, m.difference);
  EXPECT_EQ(m.better, 1);
  EXPECT_EQ(m.worse, 2);
  // a mixed set straddles zero; the same seed gives the same interval
  const std::vector<PairedCell> mixed = {{0, 0, 16, 16}, {0, 16, 0, 16}, {0, 8, 9, 16}};
  const PairedDifference a = CalcPairedDifference(mixed), b = CalcPairedDifference(mixed);
  EXPECT_TRUE(a.contains_zero());
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
}

TEST(ExperimentConfig, SeedsAndReplicatesAreRead) {
  const std::string dir = ::testing::TempDir() + "experiment_seeds/";
  fs::create_directories(dir);
  auto load = [&](const std::string& extra) {
    std::ofstream(dir + "c.yaml") << "library: " << kScenarios << "/libraries/blue_mug.json\n"
                                  << "objects: [travel_mug]\ntasks: [pour]\n"
                                  << extra;
    return LoadExperimentConfig(dir + "c.yaml", kScenarios);
  };
  EXPECT_EQ(load("").seeds, (std::vector<uint64_t>{1}));
  EXPECT_EQ(load("seed: 7\n").seeds, (std::vector<uint64_t>{7}));
  EXPECT_EQ(load("seeds: [3, 5]\n").seeds, (std::vector<uint64_t>{3, 5}));
  EXPECT_EQ(load("replicates: 3\n").seeds, (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(DescribeSeeds(load("seeds: [3, 5]\n")), "seeds 3, 5");
  for (const auto& [extra, field] :
       std::vector<std::pair<std::string, std::string>>{{"seeds: [3, 3]\n", "seeds[1]"},
                                                        {"seed: 1\nseeds: [2]\n", "seeds"},
                                                        {"replicates: 0\n", "replicates"}}) {
    try {
      load(extra);
      ADD_FAILURE() << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("field '" + field + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(MakeQuick(load("seeds: [3, 5]\n")).seeds, (std::vector<uint64_t>{3}));
}

TEST(ExperimentConfig, ErrorsNameTheFileTheFieldAndTheValue) {
  const std::string head = "library: " + kScenarios + "/libraries/blue_mug.json\ntasks: [pour]\n";
  struct Case {
    std::string text, field, value;
  };
  const std::vector<Case> cases = {
      {head + "objects: [travel_mug]\ntrials: -2\n", "'trials'", "-2"},
      {head + "objects: [travel_mug]\nperturbations: {friction: [1.0, 0.5]}\n",
       "'perturbations.friction'", "[1, 0.5]"},
      {head + "objects: [no_such_mug]\n", "'objects[0]'", "no_such_mug"},
      {head + "objects: [travel_mug]\ntrails: 3\n", "trails", "trails"},
      {"library: " + kScenarios + "/libraries/blue_mug.json\nobjects: novel\ntasks: [pour, stir]\n",
       "'tasks[1]'", "stir"},
      {"library: nowhere.json\nobjects: novel\ntasks: [pour]\n", "'library'", "nowhere.json"},
      {head + "objects: [travel_mug]\nperturbations: {position_noise_mm: 50}\n",
       "'perturbations.position_noise_mm'", "50"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string file =
        test::Write("bad_experiment_" + std::to_string(i) + ".yaml", cases[i].text);
    const std::string message = test::ErrorOf([&] { LoadExperimentConfig(file, kScenarios); });
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(cases[i].field), std::string::npos) << message;
    EXPECT_NE(message.find(cases[i].value), std::string::npos) << message;
  }
  // through the command: exit code 2, nothing written
  const std::string out = ::testing::TempDir() + "experiment_never";
  fs::remove_all(out);
  const CommandRun r = RunSagat(
      "experiment --config " +
      test::Write("bad.yaml", head + "objects: [travel_mug]\ntrials: 0\n") + " --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("'trials'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // a seed list given twice the same seed on the command line
  const CommandRun twice = RunSagat("experiment --config " + kScenarios +
                                    "/experiments/quick.yaml --seeds 4,4 --out " + out);
  EXPECT_EQ(twice.code, 2) << twice.output;
  EXPECT_NE(twice.output.find("--seeds"), std::string::npos) << twice.output;
  EXPECT_FALSE(fs::exists(out));
  // and in the file: the one rule (ExperimentConfig::IsValid) names the second entry
  const CommandRun listed_twice =
      RunSagat("experiment --config " +
               test::Write("twice.yaml", head + "objects: [travel_mug]\nseeds: [3, 5, 3]\n") +
               " --out " + out);
  EXPECT_EQ(listed_twice.code, 2) << listed_twice.output;
  EXPECT_NE(listed_twice.output.find("'seeds[2]'"), std::string::npos) << listed_twice.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ExperimentConfig, NovelIsEveryCatalogueObjectButTheTrainingMug) {
  const ExperimentConfig c =
      LoadExperimentConfig(kScenarios + "/experiments/paper.yaml", kScenarios);
  EXPECT_EQ(c.objects.size(), 10u);
  for (const std::string& name : c.objects) EXPECT_NE(name, "blue_mug");
  EXPECT_EQ(c.tasks, (std::vector<std::string>{"pour", "shake", "handover"}));
  const ExperimentConfig q = MakeQuick(c);
  EXPECT_EQ(q.objects.size(), 2u);
  EXPECT_EQ(q.tasks.size(), 1u);
  EXPECT_LE(q.trials, 3);
}

TEST(ExperimentStatistics, WilsonIntervalAndTrialDraws) {
  const Rate r = CalcWilsonRate(5, 20);
  EXPECT_NEAR(r.low, 0.1119, 1e-4);
  EXPECT_NEAR(r.high, 0.4687, 1e-4);
  EXPECT_EQ(FormatRate(r), "5/20 = 25.0 % [11.2, 46.9]");
  EXPECT_EQ(CalcWilsonRate(0, 10).low, 0);
  EXPECT_NEAR(CalcWilsonRate(10, 10).high, 1, 1e-12);
  ExperimentConfig c;
  c.objects = {"a"};
  c.tasks = {"pour"};
  const TrialParams a = DrawTrialParams(c, 1, "glass", "pour", 4, 100, 120, true);
  const TrialParams b = DrawTrialParams(c, 1, "glass", "pour", 4, 100, 120, true);
  const TrialParams other = DrawTrialParams(c, 1, "glass", "pour", 5, 100, 120, true);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.position_offset, b.position_offset);
  EXPECT_NE(a.seed, other.seed);
  EXPECT_GE(a.particles, 80);
  EXPECT_LE(a.particles, 100);
  EXPECT_FALSE(DrawTrialParams(c, 1, "glass", "shake", 4, 100, 120, false).moves_target);
}

}  // namespace
}  // namespace sagat::experiments
