// Integration of a 4 s pose DMP (30 basis functions) with dense output at 240 Hz: the cost a
// rollout pays to get its end-effector trajectory. Fitting is outside the timed loop.
#include <benchmark/benchmark.h>

#include "sagat/dmp/fit.h"
#include "sagat/dmp/generate.h"
#include "tests/dmp/synthetic_demos.h"

namespace sagat::dmp {
namespace {

const DmpPolicy& Policy() {
  static const DmpPolicy policy = FitDiscreteDmp(testing::PourDemo(4.0, 100.0), FitOptions{});
  return policy;
}

const Pose& Goal() {
  static const Pose goal = ApplyOffset(
      Policy().goal_pose(), MakePose({0.1, -0.05, 0.0}, testing::AxisAngle(0.5, {0, 0, 1})));
  return goal;
}

void Run(benchmark::State& state, Integrator integrator, double rtol) {
  GenerateOptions options;
  options.duration = 4.0;
  options.rate = 240.0;
  options.integrator = integrator;
  if (rtol > 0) {
    options.rtol = rtol;
    options.atol = 1e-2 * rtol;
  }
  long steps = 0;
  for (auto _ : state) {
    const DmpRollout rollout = GenerateRollout(Policy(), Policy().start_pose(), Goal(), options);
    benchmark::DoNotOptimize(rollout.trajectory.poses().back());
    steps = rollout.num_steps;
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["samples"] = 961;
}

// the defaults: rtol 1e-7, atol 1e-9, Adams order <= 5
void BM_DmpCvodeDefault(benchmark::State& state) { Run(state, Integrator::kCvode, 0); }
void BM_DmpCvodeRtol1e6(benchmark::State& state) { Run(state, Integrator::kCvode, 1e-6); }
void BM_DmpCvodeRtol1e8(benchmark::State& state) { Run(state, Integrator::kCvode, 1e-8); }
void BM_DmpRk4Step1ms(benchmark::State& state) { Run(state, Integrator::kRk4, 0); }

BENCHMARK(BM_DmpCvodeDefault)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DmpCvodeRtol1e6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DmpCvodeRtol1e8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DmpRk4Step1ms)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sagat::dmp

BENCHMARK_MAIN();
