// Whether the Panda can follow a hand path: CheckPathReachable on 1200 samples (5 s at the
// 240 Hz control rate), reachable and not, and on one pose. The arm file is read outside the
// timed loop.
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "sagat/common/trajectory.h"
#include "sagat/kinematics/arm_file.h"
#include "sagat/kinematics/reach.h"

namespace sagat::kinematics {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSamples = 1200;
constexpr double kRate = 240.0;

const ArmModel& Panda() {
  static const ArmModel arm =
      LoadArmModel(std::string(SAGAT_SOURCE_DIR) + "/scenarios/robots/panda.yaml");
  return arm;
}

Pose TopDownAt(const Eigen::Vector3d& p) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).matrix();
  X.translation() = p;
  return X;
}

struct Path {
  std::vector<double> times;
  std::vector<Pose> poses;
};

// A grasp over the object lifted 25 cm toward the pour target while turning a quarter turn
// about the approach (smooth start and stop): reachable.
const Path& LiftAndTurn() {
  static const Path path = [] {
    Path p;
    for (int k = 0; k < kSamples; ++k) {
      const double w = 0.5 - 0.5 * std::cos(kPi * k / (kSamples - 1));
      Pose X = TopDownAt({-0.1 * w, 0.15 * w, 0.1 + 0.25 * w}) *
               Eigen::AngleAxisd(0.5 * kPi * w, Eigen::Vector3d::UnitZ());
      p.times.push_back(k / kRate);
      p.poses.push_back(X);
    }
    return p;
  }();
  return path;
}

// The shipped pour demonstration (handle pinch, tilt over the target) resampled to 1200
// samples: reachable, with the wrist near its limits.
const Path& PourDemo() {
  static const Path path = [] {
    const PoseTrajectory demo =
        ReadTrajectoryCsv(std::string(SAGAT_SOURCE_DIR) + "/scenarios/demos/pour.csv");
    Path p;
    for (int k = 0; k < kSamples; ++k) {
      const double t = demo.start_time() + demo.duration() * k / (kSamples - 1);
      p.times.push_back(t);
      p.poses.push_back(demo.Sample(t));
    }
    return p;
  }();
  return path;
}

// The hand spinning 2π about its approach over the object: joint 7 runs out of range.
const Path& WristSpin() {
  static const Path path = [] {
    Path p;
    for (int k = 0; k < kSamples; ++k) {
      const double s = static_cast<double>(k) / (kSamples - 1);
      p.times.push_back(k / kRate);
      p.poses.push_back(TopDownAt({0, 0, 0.1}) *
                        Eigen::AngleAxisd(2 * kPi * s, Eigen::Vector3d::UnitZ()));
    }
    return p;
  }();
  return path;
}

void Run(benchmark::State& state, const Path& path, bool reachable) {
  const ArmModel& arm = Panda();
  for (auto _ : state) {
    const ReachResult result = CheckPathReachable(arm, path.times, path.poses);
    if (result.reachable != reachable) state.SkipWithError(result.message.c_str());
    benchmark::DoNotOptimize(result.q.data());
  }
  state.counters["samples"] = static_cast<double>(path.times.size());
}

void BM_ReachLiftAndTurn1200(benchmark::State& state) { Run(state, LiftAndTurn(), true); }
void BM_ReachPourDemo1200(benchmark::State& state) { Run(state, PourDemo(), true); }
void BM_ReachWristSpinUnreachable1200(benchmark::State& state) { Run(state, WristSpin(), false); }
void BM_ReachOnePose(benchmark::State& state) {
  const ArmModel& arm = Panda();
  const Pose X = TopDownAt({0, 0, 0.1});
  for (auto _ : state) benchmark::DoNotOptimize(CheckPoseReachable(arm, X).q.data());
}

BENCHMARK(BM_ReachLiftAndTurn1200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReachPourDemo1200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReachWristSpinUnreachable1200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReachOnePose)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sagat::kinematics

BENCHMARK_MAIN();
