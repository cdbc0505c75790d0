// The `sagat` command as a user runs it: exit codes, messages, and no output on bad input.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "sagat/common/version.h"
#include "sagat/rendering/media.h"

namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

struct Result {
  int code;
  std::string output;
};

Result RunSagat(const std::string& args) {
  const std::string log = ::testing::TempDir() + "cli_output.txt";
  const std::string command = std::string(SAGAT_BINARY) + " " + args + " > " + log + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WEXITSTATUS(status), text.str()};
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Cli, EveryCommandHasHelp) {
  for (const char* command : {"", "rollout", "demo"}) {
    const Result r = RunSagat(std::string(command) + " --help");
    EXPECT_EQ(r.code, 0) << command;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << command;
  }
}

TEST(Cli, VersionIsTheProjectVersion) {
  const Result r = RunSagat("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.output, std::string("sagat ") + sagat::kVersion + "\n");
}

TEST(Cli, RolloutWritesARecordAndASummary) {
  const std::string out = ::testing::TempDir() + "record.json";
  std::filesystem::remove(out);
  const Result r = RunSagat("rollout --object " + kScenarios + "objects/blue_mug.yaml --grasp " +
                            kScenarios + "grasps/blue_mug_handle.yaml --trajectory " + kScenarios +
                            "demos/pour.csv --particles 60 --out " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("status        ok"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(Cli, NonIncreasingTrajectoryIsExitCode2AndWritesNothing) {
  const std::string bad =
      Write("back.csv", "t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,1\n0,0,0,0.1,0,0,0,1\n");
  const std::string out = ::testing::TempDir() + "never.json";
  std::filesystem::remove(out);
  const Result r =
      RunSagat("rollout --object " + kScenarios +
               "objects/blue_mug.yaml --grasp-pose \"0.07 0 0.05 0 0 0 1\" --trajectory " + bad +
               " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("back.csv:3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("field 't'"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, BadGraspPoseIsExitCode2) {
  const Result r = RunSagat("rollout --object " + kScenarios +
                            "objects/blue_mug.yaml --grasp-pose \"0 0 0 0 0 0 3\" --trajectory " +
                            kScenarios + "demos/pour.csv --out /tmp/x.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--grasp-pose"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("norm 3"), std::string::npos) << r.output;
}

TEST(Cli, NegativeMassIsExitCode2) {
  const std::string object = Write("neg_mass.yaml",
                                   "name: m\nshape: {type: cup, radius: 0.04, height: 0.09, wall: "
                                   "0.004, base: 0.006}\nmass: -0.2\n");
  const Result r =
      RunSagat("rollout --object " + object + " --grasp-pose \"0 0 0 0 0 0 1\" --trajectory " +
               kScenarios + "demos/pour.csv --out /tmp/x.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("neg_mass.yaml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mass"), std::string::npos) << r.output;
}

TEST(Cli, ExistingRecordSurvivesAFailedRun) {
  const std::string out = Write("kept.json", "{\"kept\": true}\n");
  const Result r = RunSagat("rollout --object " + kScenarios +
                            "objects/blue_mug.yaml --grasp-pose \"0 0 0 0 0 0 9\" --trajectory " +
                            kScenarios + "demos/pour.csv --out " + out);
  EXPECT_EQ(r.code, 2);
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "{\"kept\": true}\n");
}

}  // namespace

namespace {

const std::string kLibrary = kScenarios + "libraries/blue_mug.json";

TEST(Cli, TransferFindsAPourGraspOnTheTravelMug) {
  const std::string out = ::testing::TempDir() + "decision.json";
  std::filesystem::remove(out);
  const Result r = RunSagat("transfer --library " + kLibrary +
                            " --task pour --object travel_mug --sample 30 --quiet --out " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("chosen"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ground truth: success"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST(Cli, CandidatesForAnotherObjectAreRefused) {
  const std::string candidates = Write(
      "glass_candidates.json",
      R"({"format": "sagat.candidates/1", "object": "glass", "candidates": [{"id": "g1", "pose": [0, 0, 0.05, 0, 0, 0, 1], "width": 0.05, "score": 0.5}]})");
  const Result r =
      RunSagat("score --library " + kLibrary + " --task pour --object blue_mug --candidates " +
               candidates + " --out /tmp/never.jsonl");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("'glass'"), std::string::npos) << r.output;
}

TEST(Cli, NoCandidateInTheRegionIsExitCode2) {
  const std::string candidates = Write(
      "far_candidates.json",
      R"({"format": "sagat.candidates/1", "object": "blue_mug", "candidates": [{"id": "far", "pose": [1.0, 1.0, 1.0, 0, 0, 0, 1], "width": 0.05, "score": 0.5}]})");
  const Result r = RunSagat("transfer --library " + kLibrary +
                            " --task pour --object blue_mug --candidates " + candidates);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("G*"), std::string::npos) << r.output;
}

TEST(Cli, LearnScoreAndTransferHaveHelp) {
  for (const char* command : {"learn", "score", "transfer"}) {
    const Result r = RunSagat(std::string(command) + " --help");
    EXPECT_EQ(r.code, 0) << command;
    EXPECT_NE(r.output.find(std::string(command) == "learn" ? "--demo" : "--library"),
              std::string::npos)
        << command;
  }
}

}  // namespace

namespace {

// The training mug pours from every reachable grasp at the task's pad friction, so δ would have
// no failure to learn from; at the next friction level the handle grasp slips and spills (the
// physics decides, and the replay keeps its outcome), and δ is fitted with it.
TEST(Cli, LearnReplaysAtTheNextFrictionLevelWhileAClassIsShort) {
  const std::string out = ::testing::TempDir() + "learn_friction.json";
  std::remove(out.c_str());
  const Result r = RunSagat(
      "learn --task pour --replicates 3 --min-per-class 1 --max-replays 3 "
      "--friction-levels 0.8,0.3 --threads 2 --quiet --out " +
      out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("handle_pinch@mu0.3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("note: 3 replays at pad friction 0.8; "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" of their reachable grasps again at 0.3 (ids @mu0.3)"),
            std::string::npos)
      << r.output;
  // the slipped handle grasp is a failure with an outcome (status ok, not unreachable)
  std::istringstream lines(r.output);
  bool slipped = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.find("handle_pinch@mu0.3 ") == std::string::npos) continue;
    slipped = line.find(" no ") != std::string::npos && line.find(" ok ") != std::string::npos;
  }
  EXPECT_TRUE(slipped) << r.output;
  const Result bad = RunSagat("learn --task pour --friction-levels 0.8,-1 --out " + out);
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--friction-levels"), std::string::npos) << bad.output;
  // a misspelt name is refused before any replay runs
  const Result misspelt = RunSagat("learn --task pour --reference closing --out " + out);
  EXPECT_EQ(misspelt.code, 2) << misspelt.output;
  EXPECT_NE(misspelt.output.find("field '--reference': unknown reference 'closing'"),
            std::string::npos)
      << misspelt.output;
  EXPECT_EQ(misspelt.output.find("sagat learn:"), std::string::npos) << misspelt.output;
  for (const auto& [option, message] :
       {std::pair<std::string, std::string>{"--orientation round",
                                            "unknown orientation measure 'round' (expected angle "
                                            "or elongation_weighted)"},
        {"--position-unit metres",
         "unknown position unit 'metres' (expected image, region or "
         "metric)"},
        {"--region handle", "unknown camera region 'handle' (expected opening or task_part)"},
        {"--feature-weights inverse", "--feature-weights: inverse not in {equal,spread}"},
        {"--outcome occupancy --feature-weights spread",
         "field '--feature-weights': spread weights need --outcome task_features"}}) {
    const Result named = RunSagat("learn --task pour " + option + " --out " + out);
    EXPECT_EQ(named.code, 2) << named.output;
    EXPECT_NE(named.output.find(message), std::string::npos) << named.output;
    EXPECT_EQ(named.output.find("sagat learn:"), std::string::npos) << named.output;
  }
}

TEST(Cli, RenderDrawsARecordAtAChosenTime) {
  const std::string record = ::testing::TempDir() + "render_record.json";
  const Result r = RunSagat("rollout --object " + kScenarios + "objects/blue_mug.yaml --grasp " +
                            kScenarios + "grasps/blue_mug_handle.yaml --trajectory " + kScenarios +
                            "demos/pour.csv --particles 40 --record-particles --out " + record);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string png = ::testing::TempDir() + "record_at_1s.png";
  std::filesystem::remove(png);
  const Result drawn = RunSagat("render --record " + record + " --time 1.0 --out " + png);
  EXPECT_EQ(drawn.code, 0) << drawn.output;
  EXPECT_NE(drawn.output.find("t = 1.000 s"), std::string::npos) << drawn.output;
  EXPECT_NE(drawn.output.find("action region: visible"), std::string::npos) << drawn.output;
  EXPECT_TRUE(std::filesystem::exists(png));
  // later, the liquid lies in the target bowl, in view
  const Result later = RunSagat("render --record " + record + " --time 4.5 --out " + png);
  EXPECT_EQ(later.code, 0) << later.output;
  EXPECT_NE(later.output.find("liquid"), std::string::npos) << later.output;
  const Result bad = RunSagat("render --record " + kScenarios + "tasks/pour.yaml --out " + png);
  EXPECT_EQ(bad.code, 2) << bad.output;
}

}  // namespace

namespace {

TEST(Cli, BenchReportsRatesEfficiencyAndPhases) {
  const std::string out = ::testing::TempDir() + "bench.json";
  const Result r = RunSagat("bench --rollouts 2 --repetitions 1 --particles 40 --out " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  for (const char* what : {"1 thread", "2 threads", "parallel efficiency", "physics", "render",
                           "DMP", "scoring", "settle"}) {
    EXPECT_NE(r.output.find(what), std::string::npos) << what << "\n" << r.output;
  }
  EXPECT_TRUE(std::filesystem::exists(out));
}

}  // namespace

namespace {

// A fresh folder path (removed if it exists) in the test's temporary folder.
std::string FreshFolder(const std::string& name) {
  const std::string folder = ::testing::TempDir() + name;
  std::filesystem::remove_all(folder);
  return folder;
}

TEST(Cli, RolloutTakesCatalogueNamesAndCreatesItsOutputFolders) {
  const std::string folder = FreshFolder("rollout_named");
  const Result r =
      RunSagat("rollout --object blue_mug --task pour --grasp " + kScenarios +
               "grasps/blue_mug_handle.yaml --trajectory " + kScenarios +
               "demos/pour.csv --particles 30 --no-camera --out " + folder + "/records/pour.json");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("sagat rollout: blue_mug"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(folder + "/records/pour.json"));
  const Result unknown = RunSagat(
      "rollout --object no_such_mug --grasp-pose \"0 0 0 0 0 0 1\" "
      "--trajectory " +
      kScenarios + "demos/pour.csv --out " + folder + "/never.json");
  EXPECT_EQ(unknown.code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("no_such_mug"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("blue_mug"), std::string::npos) << unknown.output;  // the names
}

TEST(Cli, TaskRunTakesCatalogueNamesAndCreatesItsOutputFolders) {
  const std::string folder = FreshFolder("task_named");
  const Result r = RunSagat("task run --task pour --object blue_mug --particles 30 --out " +
                            folder + "/a/record.json --success " + folder + "/b/success.json");
  EXPECT_NE(r.output.find("sagat task run: pour, blue_mug"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("verdict"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(folder + "/a/record.json"));
  EXPECT_TRUE(std::filesystem::exists(folder + "/b/success.json"));
}

TEST(Cli, CandidateCommandsReadNumpyDetectorFiles) {
  const std::string tmp = ::testing::TempDir();
  // two Contact-GraspNet grasps pinching the blue mug's handle from above, saved by NumPy
  const std::string script = Write(
      "cgn_cli.py",
      "import numpy as np\n"
      "T = np.eye(4); T[:3, 3] = [0.062, 0, 0.15]\n"
      "T[:3, :3] = [[1, 0, 0], [0, -1, 0], [0, 0, -1]]\n"
      "np.savez('" +
          tmp +
          "cgn_cli.npz', pred_grasps_cam=np.array([T, T]), "
          "scores=np.array([0.9, 0.8]), gripper_openings=np.array([0.03, 0.03]))\n"
          "np.savez('" +
          tmp +
          "cgn_dict.npz', pred_grasps_cam={1: np.array([T]), 4: np.array([T])})\n"
          "np.savez('" +
          tmp + "cgn_bad.npz', pred_grasps_cam={1: np.array([T])}, scores={2: np.array([0.5])})\n");
  ASSERT_EQ(std::system(("/usr/bin/python3 " + script).c_str()), 0);
  const std::string folder = FreshFolder("candidates_npz");
  auto convert = [&](const std::string& npz, const std::string& out) {
    return RunSagat("candidates --object blue_mug --task pour --from " + tmp + npz +
                    " --format contact_graspnet_npz --out " + folder + "/" + out);
  };
  const Result r = convert("cgn_cli.npz", "cands.json");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("(contact_graspnet_npz, tool offset 0.1034 m)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("read          2 candidates"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(folder + "/cands.json"));
  // Contact-GraspNet's own dicts by segment
  const Result dict = convert("cgn_dict.npz", "by_segment.json");
  EXPECT_EQ(dict.code, 0) << dict.output;
  EXPECT_NE(dict.output.find("read          2 candidates"), std::string::npos) << dict.output;
  std::ifstream by_segment(folder + "/by_segment.json");
  const std::string text((std::istreambuf_iterator<char>(by_segment)), {});
  EXPECT_NE(text.find("\"det4-0\""), std::string::npos) << text;
  const Result bad = convert("cgn_bad.npz", "never.json");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("cgn_bad.npz: field 'scores': no segment '1'"), std::string::npos)
      << bad.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/never.json"));
  // the commands that read candidates take the same options
  for (const char* command : {"score", "transfer", "spill", "show", "candidates"}) {
    const Result help = RunSagat(std::string(command) + " --help");
    EXPECT_EQ(help.code, 0) << command;
    for (const char* option : {"--format", "--tool-offset", "--detector-frame", "--closing-axis"})
      EXPECT_NE(help.output.find(option), std::string::npos) << command << " " << option;
    EXPECT_NE(help.output.find("graspnet_npy"), std::string::npos) << command;
  }
  const Result score =
      RunSagat("score --library " + kLibrary + " --object blue_mug --candidates " + tmp +
               "cgn_bad.npz --format contact_graspnet_npz --out " + folder + "/never.jsonl");
  EXPECT_EQ(score.code, 2) << score.output;
  EXPECT_NE(score.output.find("no segment '1'"), std::string::npos) << score.output;
}

// Our candidates turned into Contact-GraspNet's convention by NumPy (X_DH = X_OG · X_HE⁻¹, the
// hand base 0.1034 m behind the centre, closing x_H) score exactly as the originals do.
TEST(Cli, ScoreOfAContactGraspNetNpzEqualsScoreOfTheSameGraspsInOurFormat) {
  const std::string tmp = ::testing::TempDir();
  const Result sampled = RunSagat(
      "candidates --object blue_mug --task pour --sample 40 "
      "--only-in-region --out " +
      tmp + "score_npz_all.json");
  ASSERT_EQ(sampled.code, 0) << sampled.output;
  const std::string script = Write(
      "score_npz.py",
      "import json, numpy as np\n"
      "c = json.load(open('" +
          tmp +
          "score_npz_all.json'))['candidates'][:3]\n"
          "def T(p):\n"
          "    x, y, z, qx, qy, qz, qw = p\n"
          "    M = np.eye(4); M[:3, 3] = [x, y, z]\n"
          "    M[:3, :3] = [[1 - 2*(qy*qy + qz*qz), 2*(qx*qy - qz*qw), 2*(qx*qz + qy*qw)],\n"
          "                 [2*(qx*qy + qz*qw), 1 - 2*(qx*qx + qz*qz), 2*(qy*qz - qx*qw)],\n"
          "                 [2*(qx*qz - qy*qw), 2*(qy*qz + qx*qw), 1 - 2*(qx*qx + qy*qy)]]\n"
          "    return M\n"
          "X_HE = np.eye(4); X_HE[:3, :3] = [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]; X_HE[2, 3] = "
          "0.1034\n"
          "np.savez('" +
          tmp +
          "score.npz', pred_grasps_cam=np.array([T(g['pose']) @ "
          "np.linalg.inv(X_HE) for g in c]), scores=np.array([g['score'] for g in c]), "
          "gripper_openings=np.array([g['width'] for g in c]))\n"
          "json.dump({'format': 'sagat.candidates/1', 'object': 'blue_mug', 'candidates': c}, "
          "open('" +
          tmp + "score_three.json', 'w'))\n");
  ASSERT_EQ(std::system(("/usr/bin/python3 " + script).c_str()), 0);
  const std::string score = "score --library " + kLibrary + " --object blue_mug --quiet ";
  const Result ours =
      RunSagat(score + "--candidates " + tmp + "score_three.json --out " + tmp + "ours.jsonl");
  ASSERT_EQ(ours.code, 0) << ours.output;
  const Result npz = RunSagat(score + "--candidates " + tmp +
                              "score.npz --format contact_graspnet_npz --out " + tmp + "npz.jsonl");
  ASSERT_EQ(npz.code, 0) << npz.output;
  std::ifstream a(tmp + "ours.jsonl"), b(tmp + "npz.jsonl");
  std::string line_a, line_b;
  int compared = 0;
  while (std::getline(a, line_a) && std::getline(b, line_b)) {
    const nlohmann::json x = nlohmann::json::parse(line_a), y = nlohmann::json::parse(line_b);
    EXPECT_EQ(x["status"], y["status"]) << compared;
    EXPECT_NEAR(x["confidence"].get<double>(), y["confidence"].get<double>(), 1e-9) << compared;
    EXPECT_EQ(x["success"]["ok"], y["success"]["ok"]) << compared;
    for (int k = 0; k < 7; ++k)
      EXPECT_NEAR(x["pose"][k].get<double>(), y["pose"][k].get<double>(), 1e-12);
    ++compared;
  }
  EXPECT_EQ(compared, 3);
}

// score --media captions its contact sheet with the candidate, C against δ and the ground truth;
// show --results draws the scored candidates coloured by the ground truth or by C, with a legend.
TEST(Cli, ScoreMediaIsCaptionedAndShowColoursResults) {
  const std::string folder = ::testing::TempDir() + "score_media";
  std::filesystem::remove_all(folder);
  const Result score =
      RunSagat("score --library " + kLibrary + " --object travel_mug --sample 3 --particles 40 " +
               "--quiet --out " + folder + "/scores.jsonl --media " + folder + "/media");
  ASSERT_EQ(score.code, 0) << score.output;
  EXPECT_NE(score.output.find("media best"), std::string::npos) << score.output;
  const sagat::RgbImage sheet = sagat::rendering::ReadImage(folder + "/media/best.png");
  // three caption lines of 18 px above a 3-row sheet of 240 px frames (4 columns)
  EXPECT_EQ(sheet.height, 3 * 18 + 3 * 240 + 2 * 2) << sheet.width << "x" << sheet.height;
  EXPECT_EQ(sagat::rendering::ReadVideoInfo(folder + "/media/best.mp4").codec, "avc1");
  for (const char* by : {"success", "confidence"}) {
    const std::string out = folder + "/show_" + by + ".png";
    const Result show = RunSagat("show --object travel_mug --results " + folder +
                                 "/scores.jsonl --color-by " + by + " --out " + out);
    ASSERT_EQ(show.code, 0) << show.output;
    EXPECT_NE(show.output.find("3 results, 3 drawn"), std::string::npos) << show.output;
    EXPECT_NE(show.output.find(std::string("coloured by ") + by), std::string::npos);
    EXPECT_TRUE(std::filesystem::exists(out));
  }
  // a results file with a broken line is refused, naming the line
  const std::string bad = Write("bad_results.jsonl", "{\"id\": \"x\", \"pose\": [0, 0]}\n");
  const Result refused =
      RunSagat("show --object travel_mug --results " + bad + " --out " + folder + "/never.png");
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("line 1.pose"), std::string::npos) << refused.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/never.png"));
}

}  // namespace

TEST(Cli, ObjectsListsEveryFileAndTheReasonForEachBadOne) {
  const std::string dir = ::testing::TempDir() + "objects_dir/";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kScenarios + "objects/cup.yaml", dir + "cup.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir + "a_mesh_that_is_missing_from_disk.yaml")
      << "name: a_mesh_that_is_missing_from_disk\nmesh: {file: nowhere.obj}\n";
  std::ofstream(dir + "typo.yaml")
      << "name: typo\nshape: {type: cup, radius: 0.04, height: 0.09, wall: 0.004, base: 0.006}\n"
         "densty: 100\n";
  const Result r = RunSagat("objects --dir " + dir + " --no-regions");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("cup "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("a_mesh_that_is_missing_from_disk.yaml REFUSED"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("nowhere.obj: no such file"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("densty"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2 of 3 files refused"), std::string::npos) << r.output;
}

TEST(Cli, ObjectsProposesPartsForAMeshWithoutThem) {
  // the MuJoCo mug stood on its rest (its mesh path is absolute: the file can move)
  const std::string dir = ::testing::TempDir() + "propose_dir/";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kScenarios + "objects/real/mujoco_mug_rest.yaml",
                             dir + "mujoco_mug_rest.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  const Result r = RunSagat("objects --dir " + dir + " --no-regions --propose");
  EXPECT_EQ(r.code, 0) << r.output;
  // its handle found and turned to +x
  const size_t mug = r.output.find("parts to paste into " + dir + "mujoco_mug_rest.yaml");
  ASSERT_NE(mug, std::string::npos) << r.output;
  EXPECT_NE(r.output.find("{name: handle, type: box, center: [0.06", mug), std::string::npos)
      << r.output.substr(mug);
}

// Sizes, counts and durations a file or flag can give are bounded before work starts (exit 2,
// naming the field, the value and the limit), so no input runs for hours or exhausts memory.
// A numeric flag given is used or refused, naming it: 0, negative, NaN, infinity and overflow
// are not silently replaced by the task's value.
TEST(Cli, NumericFlagsRefuseZeroNegativeAndNonFiniteValues) {
  const struct {
    std::string args, expect;
  } cases[] = {
      {"task run --task pour --grip-force 0", "--grip-force: '0' must be more than 0"},
      {"task run --task pour --grip-force nan", "--grip-force: 'nan' is not a finite number"},
      {"task run --task pour --friction -0.5", "--friction: '-0.5' must be 0 or more"},
      {"rollout --object blue_mug --particles -3", "--particles: '-3' must be 0 or more"},
      {"score --object travel_mug --task pour --sample 0", "--sample: '0' must be more than 0"},
      {"spill --object travel_mug --fill inf", "--fill: 'inf' is not a finite number"},
      {"batch --jobs " + kScenarios + "jobs/example.jsonl --out x.jsonl --timeout 1e400",
       "--timeout: '1e400' is not a finite number"},
      {"experiment --config " + kScenarios + "experiments/quick.yaml --out x --threads -1",
       "--threads: '-1' must be 0 or more"},
      {"dmp run --policy x.json --rate 0x", "--rate: '0x' is not a number"},
  };
  for (const auto& c : cases) {
    const Result r = RunSagat(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST(Cli, BoundsAreCheckedBeforeWorkStarts) {
  Result r = RunSagat("candidates --object blue_mug --task pour --sample 10000000 --out " +
                      ::testing::TempDir() + "too_many.json");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("give 1 to 100000"), std::string::npos) << r.output;
  const std::string huge = Write(
      "huge_cup.yaml",
      "name: huge\nshape: {type: cup, radius: 1.5, height: 0.09, wall: 0.004, base: 0.006}\n");
  r = RunSagat("objects --dir " + ::testing::TempDir() + " --no-regions");
  EXPECT_NE(r.output.find("over the limit of 1 m"), std::string::npos) << r.output;
  std::string pour;
  {
    std::ifstream in(kScenarios + "tasks/pour.yaml");
    std::stringstream text;
    text << in.rdbuf();
    pour = text.str();
  }
  const std::string key = "time_step: 0.004166666666666667";
  ASSERT_NE(pour.find(key), std::string::npos);
  pour.replace(pour.find(key), key.size(), "time_step: 1e-6");
  for (size_t at = pour.find("../"); at != std::string::npos; at = pour.find("../", at)) {
    pour.replace(at, 3, kScenarios);
  }
  const std::string task = Write("microstep_pour.yaml", pour);
  r = RunSagat("candidates --object blue_mug --task " + task + " --sample 2 --out " +
               ::testing::TempDir() + "micro.json");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("physics.time_step': must be in [0.0001, 0.02] s, got 1e-06"),
            std::string::npos)
      << r.output;
  std::filesystem::remove(huge);
}
