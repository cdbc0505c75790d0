// `sagat spill` as a user runs it: the files of one pour, a sweep, candidates, bad input.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sagat/rendering/media.h"
#include "tests/test_util.h"

namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

sagat::test::CommandResult RunSagat(const std::string& args) {
  return sagat::test::RunCommand(std::string(SAGAT_BINARY) + " " + args);
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int Lines(const std::string& text) {
  int n = 0;
  for (const char c : text) n += c == '\n';
  return n;
}

TEST(SpillCli, HelpNamesTheOptions) {
  const auto r = RunSagat("spill --help");
  EXPECT_EQ(r.code, 0);
  for (const char* option : {"--object", "--candidates", "--sweep", "--trajectory", "--out"}) {
    EXPECT_NE(r.output.find(option), std::string::npos) << option;
  }
}

TEST(SpillCli, OnePourWritesTheReportPlotsVideoAndASweep) {
  const std::string out = ::testing::TempDir() + "spill_one";
  std::filesystem::remove_all(out);
  const auto r = RunSagat("spill --object blue_mug --grasp " + kScenarios +
                          "grasps/blue_mug_handle.yaml --particles 50 --sweep target_dx=0,0.3 "
                          "--threads 2 --quiet --out " +
                          out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("status        ok"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("poured        "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sweep of target_dx over 2 values"), std::string::npos) << r.output;
  // the report
  const nlohmann::json report = nlohmann::json::parse(Read(out + "/spill.json"));
  EXPECT_EQ(report["format"], "sagat.spill/1");
  EXPECT_EQ(report["status"], "ok");
  double total = 0;
  for (const auto& [fate, share] : report["final_fractions"].items()) total += share.get<double>();
  EXPECT_NEAR(total, 1.0, 1e-9);
  EXPECT_NEAR(report["ml"]["poured"].get<double>(),
              report["final_fractions"]["in_target"].get<double>() *
                  report["volume"]["fill_ml"].get<double>(),
              1e-6);
  // the plots and the video (twice the task camera's 320 x 240, one frame per record frame)
  for (const char* png : {"fates.png", "outflow.png", "landing_map.png", "rim_exits.png",
                          "tilt.png", "sweep_target_dx.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + png)) << png;
  }
  const sagat::rendering::VideoInfo video = sagat::rendering::ReadVideoInfo(out + "/spill.mp4");
  EXPECT_EQ(video.width, 640);
  EXPECT_EQ(video.height, 480);
  EXPECT_EQ(video.frame_count, static_cast<int>(report["series"]["t"].size()));
  // the sweep: a row per value; moving the target 30 cm aside spills what it poured before
  const std::string csv = Read(out + "/sweep_target_dx.csv");
  EXPECT_EQ(Lines(csv), 3) << csv;
  const nlohmann::json sweep = nlohmann::json::parse(Read(out + "/sweep_target_dx.json"));
  ASSERT_EQ(sweep.size(), 2u);
  EXPECT_EQ(sweep[0]["label"], "target_dx=0");
  EXPECT_GT(sweep[0]["ml"]["poured"].get<double>(), sweep[1]["ml"]["poured"].get<double>());
  EXPECT_GT(sweep[1]["ml"]["spilled"].get<double>(), sweep[0]["ml"]["spilled"].get<double>());
}

TEST(SpillCli, CandidatesGiveATableAndABarChartWithFailuresAsRows) {
  const std::string file = ::testing::TempDir() + "spill_candidates.json";
  std::ofstream(file) << R"({"format": "sagat.candidates/1", "object": "blue_mug", "task": "pour",
    "candidates": [
      {"id": "handle", "pose": [0.07, 0, 0.0475, 0, -0.7071067811865476, 0, 0.7071067811865476],
       "width": 0.04, "score": 0.5},
      {"id": "too_wide", "pose": [0.07, 0, 0.0475, 0, -0.7071067811865476, 0, 0.7071067811865476],
       "width": 0.5, "score": 0.1}]})";
  const std::string out = ::testing::TempDir() + "spill_candidates";
  std::filesystem::remove_all(out);
  const auto r = RunSagat("spill --object blue_mug --candidates " + file +
                          " --particles 40 --quiet --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("invalid_candidate"), std::string::npos) << r.output;
  const std::string csv = Read(out + "/candidates.csv");
  EXPECT_EQ(Lines(csv), 3) << csv;
  EXPECT_NE(csv.find("\nhandle,handle,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\ntoo_wide,too_wide,invalid_candidate,"), std::string::npos) << csv;
  const sagat::RgbImage bars = sagat::rendering::ReadImage(out + "/candidates.png");
  EXPECT_EQ(bars.width, 1000);
  EXPECT_EQ(bars.height, 560);
}

TEST(SpillCli, BadSweepIsExitCode2AndWritesNothing) {
  const std::string out = ::testing::TempDir() + "spill_never";
  std::filesystem::remove_all(out);
  const auto r = RunSagat("spill --object blue_mug --grasp " + kScenarios +
                          "grasps/blue_mug_handle.yaml --sweep volume=1:2:1 --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--sweep"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto fill = RunSagat("spill --object blue_mug --grasp " + kScenarios +
                             "grasps/blue_mug_handle.yaml --fill 1.5 --out " + out);
  EXPECT_EQ(fill.code, 2) << fill.output;
  EXPECT_NE(fill.output.find("fill"), std::string::npos) << fill.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
