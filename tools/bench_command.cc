// `sagat bench`: the standard pour end to end (physics, camera, DMP, scoring) on 1 and 2
// threads, as one batch job of identical candidates: rollouts per second, parallel efficiency
// and the time of each phase, medians over alternating repetitions.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "sagat/assessment/library.h"
#include "sagat/assessment/scoring.h"
#include "sagat/common/atomic_file.h"
#include "sagat/common/statistics.h"
#include "sagat/dmp/generate.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/scenarios/policy_rollout.h"
#include "sagat/tools/assessment_support.h"
#include "sagat/tools/command.h"
#include "sagat/tools/option_checks.h"
#include "sagat/tools/output_paths.h"

namespace sagat::tools {
namespace {

struct BenchArgs {
  int rollouts = 8;
  int repetitions = 3;
  int particles = 300;
  std::string out;
};

void Run(const BenchArgs& a) {
  using Clock = std::chrono::steady_clock;
  const std::string root = ScenariosDir();
  const assessment::Library library = assessment::LoadLibrary(root + "/libraries/blue_mug.json");
  const assessment::TaskAffordance& entry = library.task("pour");
  const auto mug = LoadCatalogueObject("blue_mug");
  CreateOutputFolders({a.out});
  scenarios::TaskSpec task = LoadCatalogueTask("pour");
  task.particles = a.particles;
  const scenarios::GraspCandidate handle =
      scenarios::LoadGraspFile(root + "/grasps/blue_mug_handle.yaml");
  std::vector<scenarios::GraspCandidate> candidates;
  for (int i = 0; i < a.rollouts; ++i) {
    scenarios::GraspCandidate c = handle;
    c.id = "bench" + std::to_string(i);
    candidates.push_back(c);
  }
  std::printf(
      "sagat bench: the standard pour (blue mug, %d particles, handle grasp, 4 s at 240 Hz, camera "
      "30 Hz at %dx%d)\n"
      "  %d rollouts per run, as one batch job: one scene, settled once and shared; %d "
      "repetitions, 1 and 2 threads alternating\n",
      a.particles, entry.camera.width, entry.camera.height, a.rollouts, a.repetitions);
  std::fflush(stdout);
  std::vector<double> rates[2];
  std::vector<double> physics, render, settle;
  for (int r = 0; r < a.repetitions; ++r) {
    // alternate the order so that a drift of the host's speed favours neither
    for (int k = 0; k < 2; ++k) {
      const int threads = (r % 2 == 0) == (k == 0) ? 1 : 2;
      const auto start = Clock::now();
      const auto evaluations =
          assessment::ScoreCandidates(*mug, task, *entry.policy, &entry, candidates, 1, threads);
      const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
      rates[threads - 1].push_back(a.rollouts / seconds);
      std::printf("  run %d, %d thread%s  %6.2f s  %.3f rollouts/s\n", r + 1, threads,
                  threads == 1 ? " " : "s", seconds, a.rollouts / seconds);
      std::fflush(stdout);
      if (threads != 1) continue;
      for (const auto& e : evaluations) {
        if (e.run.record.status != scenarios::RolloutStatus::kOk) {
          throw std::runtime_error("bench: rollout " + e.grasp.id + " ended " +
                                   scenarios::StatusName(e.run.record.status) + ": " +
                                   e.run.record.message);
        }
        physics.push_back(e.run.record.timing.total - e.run.record.timing.observer);
        render.push_back(e.run.record.timing.observer);
      }
    }
    // the settle that the run's rollouts shared, timed on its own
    const auto scene = scenarios::SettleScene(*mug, task, 1);
    settle.push_back(scene->build_seconds + scene->settle_seconds);
  }
  // the phases of one rollout, timed on their own: the DMP and the scoring
  std::vector<double> dmp_ms, scoring_ms;
  size_t frames = 0;
  {
    rendering::CameraView view;
    const assessment::CandidateScorer scorer(*mug, task, *entry.policy, &entry, &view);
    const assessment::CandidateEvaluation e = scorer.Evaluate(handle, 1);
    frames = e.run.record.frames.size();
    for (int i = 0; i < 20; ++i) {
      auto t0 = Clock::now();
      dmp::GeneratePoseTrajectory(*entry.policy, e.run.X_WE_start, e.run.X_WE_goal,
                                  task.policy.duration, 1.0 / task.physics.time_step);
      dmp_ms.push_back(1e3 * std::chrono::duration<double>(Clock::now() - t0).count());
      t0 = Clock::now();
      const assessment::Outcome outcome =
          assessment::CalcOutcome(e.run.record, entry.outcome_params);
      assessment::ScoreOutcome(entry, outcome);
      scoring_ms.push_back(1e3 * std::chrono::duration<double>(Clock::now() - t0).count());
    }
  }
  const double rate1 = Median(rates[0]), rate2 = Median(rates[1]);
  const double efficiency = rate2 / (2 * rate1);
  std::printf("  median: %.3f rollouts/s on 1 thread, %.3f on 2; parallel efficiency %.2f\n", rate1,
              rate2, efficiency);
  std::printf(
      "  per rollout (median): physics %.2f s, render %.2f s (%zu frames), DMP %.2f ms, scoring "
      "%.2f ms;\n"
      "  settle %.2f s once per scene (%.3f s a rollout here)\n",
      Median(physics), Median(render), frames, Median(dmp_ms), Median(scoring_ms), Median(settle),
      Median(settle) / a.rollouts);
  if (!a.out.empty()) {
    nlohmann::json j = {{"rollouts", a.rollouts},
                        {"repetitions", a.repetitions},
                        {"particles", a.particles},
                        {"rollouts_per_s_1_thread", rate1},
                        {"rollouts_per_s_2_threads", rate2},
                        {"runs_rollouts_per_s_1_thread", rates[0]},
                        {"runs_rollouts_per_s_2_threads", rates[1]},
                        {"parallel_efficiency", efficiency},
                        {"physics_s", Median(physics)},
                        {"render_s", Median(render)},
                        {"settle_s", Median(settle)},
                        {"dmp_ms", Median(dmp_ms)},
                        {"scoring_ms", Median(scoring_ms)}};
    WriteFileAtomically(a.out, j.dump(1) + "\n");
    std::printf("  figures %s\n", a.out.c_str());
  }
}

}  // namespace

void AddBenchCommand(CLI::App* app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd =
      app->add_subcommand("bench", "Time the standard pour end to end on 1 and 2 threads");
  cmd->add_option("--rollouts", args->rollouts, "rollouts per run (one batch job)")
      ->check(kPositive)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--repetitions", args->repetitions,
                  "runs on 1 and on 2 threads, alternating; medians are reported")
      ->check(kPositive)
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--particles", args->particles, "liquid particles")
      ->check(kPositive)
      ->capture_default_str();
  cmd->add_option("--out", args->out, "write the figures as JSON");
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools
