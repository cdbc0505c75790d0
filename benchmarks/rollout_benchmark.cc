// The standard pour of the README's performance section: the shipped blue mug with 300
// particles (r = 4 mm), the friction-limited handle grasp, the synthetic pour demonstration
// (4 s at 240 Hz = 960 task steps), table and target. Reports the physics time of one rollout,
// ms per task step and rollouts per second (physics only; rendering and scoring are measured by
// their own benchmarks).
#include <benchmark/benchmark.h>

#include "common/trajectory.h"
#include "scenarios/rollout.h"

namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

void BM_StandardPourPhysics(benchmark::State& state) {
  using namespace sagat::scenarios;
  const auto mug = LoadObject(kScenarios + "objects/blue_mug.yaml");
  TaskSpec task = DefaultPourTask();
  task.particles = static_cast<int>(state.range(0));
  const GraspCandidate grasp = LoadGraspFile(kScenarios + "grasps/blue_mug_handle.yaml");
  const sagat::PoseTrajectory pour = sagat::ReadTrajectoryCsv(kScenarios + "demos/pour.csv");
  double task_seconds = 0, total_seconds = 0;
  int task_steps = 0, rollouts = 0;
  for (auto _ : state) {
    const RolloutRecord r = RunRollout(*mug, task, grasp, pour, TrajectoryFrame::kWorld, 1);
    benchmark::DoNotOptimize(r.frames.data());
    task_seconds += r.timing.task;
    total_seconds += r.timing.total;
    task_steps += r.timing.task_steps;
    ++rollouts;
  }
  state.counters["task_ms_per_step"] = 1e3 * task_seconds / task_steps;
  state.counters["task_physics_s"] = task_seconds / rollouts;
  state.counters["rollout_physics_s"] = total_seconds / rollouts;
  state.counters["rollouts_per_s"] = rollouts / total_seconds;
}
BENCHMARK(BM_StandardPourPhysics)->Arg(300)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
