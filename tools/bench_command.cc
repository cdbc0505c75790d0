// `sagat bench`: the standard pour end to end (physics, camera, DMP, scoring) on 1 and 2
// threads: rollouts per second, parallel efficiency and the time of each phase.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "assessment/library.h"
#include "assessment/scoring.h"
#include "common/atomic_file.h"
#include "dmp/generate.h"
#include "scenarios/policy_rollout.h"
#include "tools/assessment_support.h"
#include "tools/command.h"

namespace sagat::tools {
namespace {

struct BenchArgs {
  int rollouts = 6;
  int particles = 300;
  std::string out;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

void Run(const BenchArgs& a) {
  using Clock = std::chrono::steady_clock;
  const std::string root = ScenariosDir();
  const assessment::Library library = assessment::LoadLibrary(root + "/libraries/blue_mug.json");
  const assessment::TaskAffordance& entry = library.task("pour");
  const auto mug = LoadCatalogueObject("blue_mug");
  scenarios::TaskSpec task = LoadCatalogueTask("pour");
  task.particles = a.particles;
  const scenarios::GraspCandidate handle = scenarios::LoadGraspFile(root + "/grasps/blue_mug_handle.yaml");
  std::vector<scenarios::GraspCandidate> candidates;
  for (int i = 0; i < a.rollouts; ++i) {
    scenarios::GraspCandidate c = handle;
    c.id = "bench" + std::to_string(i);  // another seed each
    candidates.push_back(c);
  }
  std::printf("sagat bench: the standard pour (blue mug, %d particles, handle grasp, 4 s at 240 Hz, camera 30 Hz at %dx%d), %d rollouts per run\n",
              a.particles, entry.camera.width, entry.camera.height, a.rollouts);
  std::fflush(stdout);
  double rate[2] = {0, 0};
  std::vector<assessment::CandidateEvaluation> single;
  for (int threads = 1; threads <= 2; ++threads) {
    const auto start = Clock::now();
    auto evaluations = assessment::ScoreCandidates(*mug, task, *entry.policy, &entry, candidates, 1, threads);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    rate[threads - 1] = a.rollouts / seconds;
    std::printf("  %d thread%s  %6.2f s  %.3f rollouts/s\n", threads, threads == 1 ? " " : "s", seconds, rate[threads - 1]);
    std::fflush(stdout);
    if (threads == 1) single = std::move(evaluations);
  }
  // the phases, from the single-thread run and separate timings of the DMP and the scoring
  std::vector<double> physics, render, dmp_ms, scoring_ms;
  for (const auto& e : single) {
    physics.push_back(e.run.record.timing.total - e.run.record.timing.observer);
    render.push_back(e.run.record.timing.observer);
    auto t0 = Clock::now();
    dmp::GeneratePoseTrajectory(*entry.policy, e.run.X_WE_start, e.run.X_WE_goal, task.policy.duration,
                                1.0 / task.physics.time_step);
    dmp_ms.push_back(1e3 * std::chrono::duration<double>(Clock::now() - t0).count());
    t0 = Clock::now();
    const assessment::Outcome outcome = assessment::CalcOutcome(e.run.record, entry.outcome_params);
    assessment::ScoreOutcome(entry, outcome);
    scoring_ms.push_back(1e3 * std::chrono::duration<double>(Clock::now() - t0).count());
  }
  const double efficiency = rate[1] / (2 * rate[0]);
  std::printf("  parallel efficiency on 2 threads: %.2f\n", efficiency);
  std::printf("  per rollout (median): physics %.2f s, render %.2f s (%zu frames), DMP %.2f ms, scoring %.2f ms\n",
              Median(physics), Median(render), single.empty() ? 0 : single.front().run.record.frames.size(),
              Median(dmp_ms), Median(scoring_ms));
  if (!a.out.empty()) {
    nlohmann::json j = {{"rollouts", a.rollouts}, {"particles", a.particles},
                        {"rollouts_per_s_1_thread", rate[0]}, {"rollouts_per_s_2_threads", rate[1]},
                        {"parallel_efficiency", efficiency}, {"physics_s", Median(physics)},
                        {"render_s", Median(render)}, {"dmp_ms", Median(dmp_ms)},
                        {"scoring_ms", Median(scoring_ms)}};
    WriteFileAtomically(a.out, j.dump(1) + "\n");
    std::printf("  figures %s\n", a.out.c_str());
  }
}

}  // namespace

void AddBenchCommand(CLI::App* app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app->add_subcommand("bench", "Time the standard pour end to end on 1 and 2 threads");
  cmd->add_option("--rollouts", args->rollouts, "rollouts per run")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--particles", args->particles, "liquid particles")->capture_default_str();
  cmd->add_option("--out", args->out, "write the figures as JSON");
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools
