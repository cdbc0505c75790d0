// `sagat dmp fit` and `sagat dmp run` end to end: what they print, their exit codes, and that
// bad input writes nothing.
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "sagat/common/trajectory.h"
#include "tests/dmp/synthetic_demos.h"

namespace sagat {
namespace {

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

Result Sagat(const std::string& arguments) {
  const std::string command = std::string(SAGAT_BINARY) + " " + arguments + " 2>&1";
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

std::string Dir() { return ::testing::TempDir(); }

std::string PourCsv() {
  const std::string path = Dir() + "cli_pour.csv";
  WriteTrajectoryCsv(path, dmp::testing::PourDemo());
  return path;
}

TEST(DmpCli, FitPrintsTheReproductionError) {
  const std::string out = Dir() + "cli_policy.json";
  std::remove(out.c_str());
  const Result r = Sagat("dmp fit --demo " + PourCsv() + " --basis 30 --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fitted a discrete DMP with 30 basis functions"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("reproduction error: position RMS "), std::string::npos);
  // the largest error beside the RMS
  EXPECT_NE(r.output.find("% of the 403.8 mm path), max "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" mm; orientation RMS "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" deg, max "), std::string::npos) << r.output;
  // the fitted policy ends at its goal
  EXPECT_NE(r.output.find("final pose error: position 0.000"), std::string::npos) << r.output;
  EXPECT_TRUE(Exists(out));
}

TEST(DmpCli, RunWritesTheTrajectoryAndPrintsTheGoalError) {
  const std::string policy = Dir() + "cli_run_policy.json";
  ASSERT_EQ(Sagat("dmp fit --demo " + PourCsv() + " --out " + policy).exit_code, 0);
  const std::string out = Dir() + "cli_traj.csv";
  const Result r = Sagat("dmp run --policy " + policy +
                         " --goal-offset \"0.3 0 0 0 0 0.7071067811865476 0.7071067811865476\""
                         " --duration 3 --rate 100 --out " +
                         out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ran a discrete DMP for 3 s at 100 Hz with CVODE: 301 poses"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("final goal error: position 0.0"), std::string::npos) << r.output;
  const PoseTrajectory trajectory = ReadTrajectoryCsv(out);
  EXPECT_EQ(trajectory.size(), 301u);
  EXPECT_DOUBLE_EQ(trajectory.end_time(), 3.0);
}

TEST(DmpCli, RhythmicFitAndRun) {
  const std::string demo = Dir() + "cli_shake.csv";
  WriteTrajectoryCsv(demo, dmp::testing::ShakeDemo());
  const std::string policy = Dir() + "cli_shake.json";
  const Result fit = Sagat("dmp fit --rhythmic --basis 25 --demo " + demo + " --out " + policy);
  EXPECT_EQ(fit.exit_code, 0) << fit.output;
  EXPECT_NE(fit.output.find("fitted a rhythmic DMP with 25 basis functions"), std::string::npos);
  EXPECT_NE(fit.output.find("period 0.5 s"), std::string::npos) << fit.output;
  const Result run =
      Sagat("dmp run --policy " + policy + " --duration 2 --amplitude 1.5 --frequency 2 --out " +
            Dir() + "cli_shake_traj.csv");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("ran a rhythmic DMP for 2 s"), std::string::npos) << run.output;
}

TEST(DmpCli, BadDemoExitsWithTwoAndWritesNothing) {
  const std::string demo = Dir() + "cli_bad.csv";
  std::ofstream(demo) << "t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n0.1,0,0,zero,0,0,0,1\n";
  const std::string out = Dir() + "cli_bad_policy.json";
  std::remove(out.c_str());
  const Result r = Sagat("dmp fit --demo " + demo + " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(demo + ":3: field 'z': 'zero' is not a number"), std::string::npos)
      << r.output;
  EXPECT_FALSE(Exists(out));
}

TEST(DmpCli, BadPolicyOrPoseExitsWithTwoAndWritesNothing) {
  const std::string policy = Dir() + "cli_bad_policy_file.json";
  std::ofstream(policy) << "{\"format\": \"sagat-dmp-policy\", \"version\": 7}";
  const std::string out = Dir() + "cli_never.csv";
  std::remove(out.c_str());
  Result r = Sagat("dmp run --policy " + policy + " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(policy + ": field 'version': unsupported version 7"), std::string::npos)
      << r.output;
  const std::string good = Dir() + "cli_good_policy.json";
  ASSERT_EQ(Sagat("dmp fit --demo " + PourCsv() + " --out " + good).exit_code, 0);
  r = Sagat("dmp run --policy " + good + " --start \"1 2 3 0 0 0 0\" --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("field '--start'"), std::string::npos) << r.output;
  r = Sagat("dmp run --policy " + good +
            " --goal \"0 0 0 0 0 0 1\" --goal-offset \"0 0 0 0 0 0 1\" --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(Exists(out));
}

TEST(DmpCli, EverySubcommandHasHelp) {
  for (const char* sub : {"dmp", "dmp fit", "dmp run"}) {
    const Result r = Sagat(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.output.find("Usage:"), std::string::npos) << sub;
  }
}

}  // namespace
}  // namespace sagat
