// The standard pour of the README's performance section: the shipped blue mug with 300
// particles (r = 4 mm), the friction-limited handle grasp, the synthetic pour demonstration
// (4 s at 240 Hz = 960 task steps), table and target. Reports the physics time of one rollout,
// ms per task step and rollouts per second (physics only; rendering and scoring are measured by
// their own benchmarks), in wall-clock time and in the thread's CPU time (*_cpu_s: what to quote
// when the machine is shared, since a loaded machine stretches wall time but hardly CPU time).
#include <time.h>

#include <benchmark/benchmark.h>

#include "sagat/common/trajectory.h"
#include "sagat/scenarios/policy_rollout.h"
#include "sagat/scenarios/rollout.h"

namespace {

double ThreadCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

// Times `run` (one rollout, returning its record) in wall-clock and thread CPU time. The
// observer only reads the clock: the task phase runs from the last frame of the close (the
// phases are whole numbers of frames) to the last frame of the task.
template <typename RunFn>
void TimeRollouts(benchmark::State& state, RunFn&& run) {
  using namespace sagat::scenarios;
  double task_seconds = 0, total_seconds = 0, task_cpu = 0, total_cpu = 0;
  int task_steps = 0, rollouts = 0;
  double task_start_cpu = 0, task_end_cpu = 0;
  RolloutOptions options;
  options.observer = [&](const SceneState& s) {
    if (s.frame->phase == Phase::kClose) task_start_cpu = ThreadCpuSeconds();
    if (s.frame->phase == Phase::kTask) task_end_cpu = ThreadCpuSeconds();
  };
  for (auto _ : state) {
    const double start_cpu = ThreadCpuSeconds();
    const RolloutRecord r = run(options);
    total_cpu += ThreadCpuSeconds() - start_cpu;
    task_cpu += task_end_cpu - task_start_cpu;
    benchmark::DoNotOptimize(r.frames.data());
    task_seconds += r.timing.task;
    total_seconds += r.timing.total;
    task_steps += r.timing.task_steps;
    ++rollouts;
  }
  state.counters["task_steps"] = static_cast<double>(task_steps) / rollouts;
  state.counters["task_ms_per_step"] = 1e3 * task_seconds / task_steps;
  state.counters["task_physics_s"] = task_seconds / rollouts;
  state.counters["rollout_physics_s"] = total_seconds / rollouts;
  state.counters["rollouts_per_s"] = rollouts / total_seconds;
  state.counters["task_cpu_s"] = task_cpu / rollouts;
  state.counters["rollout_cpu_s"] = total_cpu / rollouts;
}

void BM_StandardPourPhysics(benchmark::State& state) {
  using namespace sagat::scenarios;
  const auto mug = LoadObject(kScenarios + "objects/blue_mug.yaml");
  TaskSpec task = DefaultPourTask();
  task.particles = static_cast<int>(state.range(0));
  const GraspCandidate grasp = LoadGraspFile(kScenarios + "grasps/blue_mug_handle.yaml");
  const sagat::PoseTrajectory pour = sagat::ReadTrajectoryCsv(kScenarios + "demos/pour.csv");
  TimeRollouts(state, [&](const RolloutOptions& options) {
    return RunRollout(*mug, task, grasp, pour, TrajectoryFrame::kWorld, 1, options);
  });
}
BENCHMARK(BM_StandardPourPhysics)->Arg(300)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same pour as PERFORMANCE.md defines it and as `sagat score` runs it: the hand driven by
// the 7-D DMP fitted to the demonstration (the library's policy), from the handle grasp.
void BM_StandardPourPolicyPhysics(benchmark::State& state) {
  using namespace sagat::scenarios;
  const auto mug = LoadObject(kScenarios + "objects/blue_mug.yaml");
  TaskSpec task = LoadTaskSpec(kScenarios + "tasks/pour.yaml");
  task.particles = static_cast<int>(state.range(0));
  const sagat::dmp::DmpPolicy policy = FitTaskPolicy(task);
  const GraspCandidate grasp = LoadGraspFile(kScenarios + "grasps/blue_mug_handle.yaml");
  TimeRollouts(state, [&](const RolloutOptions& options) {
    TaskRun run = RunTask(*mug, task, policy, grasp, 1, options);
    if (!run.success.success) state.SkipWithError("the standard pour did not succeed");
    return std::move(run.record);
  });
}
BENCHMARK(BM_StandardPourPolicyPhysics)->Arg(300)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
