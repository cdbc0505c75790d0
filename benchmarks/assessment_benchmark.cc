// Scoring one rollout's outcome against a library of 9 successful outcomes: C = max 1 / D over
// A (ScoreOutcome), for each representation and divergence; and making the outcome itself
// from a 160-frame track (about a 4.8 s task and hold at 30 Hz). The task features use 36 time
// bins (a 2 Hz shake at 4 samples per period) and a gripper track and liquid fraction.
#include <cmath>

#include <benchmark/benchmark.h>

#include "sagat/assessment/transfer.h"
#include "sagat/scenarios/rollout_camera.h"

namespace sagat::assessment {
namespace {

// A pour-like track of n frames: the region moves right by `shift` px and tilts by `tilt`.
ActionRegionTrack Track(double shift, double tilt, int n = 160) {
  ActionRegionTrack track;
  for (int i = 0; i < n; ++i) {
    const double tau = static_cast<double>(i) / (n - 1);
    rendering::ActionRegionState s;
    s.visible = true;
    s.centroid_px = {100 + shift * tau, 150 - 40 * tau};
    s.orientation_rad = tilt * tau;
    s.area_fraction = 0.02 - 0.01 * tau;
    track.tau.push_back(tau);
    track.states.push_back(s);
    std::vector<float> cells(scenarios::kOccupancyRows * scenarios::kOccupancyColumns, 0.0f);
    const int col = static_cast<int>(s.centroid_px.x() / 320 * scenarios::kOccupancyColumns);
    const int row = static_cast<int>(s.centroid_px.y() / 240 * scenarios::kOccupancyRows);
    cells[row * scenarios::kOccupancyColumns + col] = 0.6f;
    track.occupancy.push_back(cells);
    track.gripper_px.push_back({s.centroid_px.x() - 30, s.centroid_px.y() + 10});
    track.liquid_out.push_back(0.5 * tau);
  }
  return track;
}

TaskAffordance Entry(OutcomeKind kind, DivergenceKind divergence) {
  TaskAffordance e;
  e.task = "pour";
  e.outcome_params.kind = kind;
  if (kind == OutcomeKind::kTaskFeatures) e.outcome_params.time_bins = 36;
  e.confidence_options.divergence = divergence;
  for (int i = 0; i < 9; ++i) {
    e.successes.push_back({"g" + std::to_string(i), static_cast<uint64_t>(i),
                           CalcOutcome(Track(60 + 2 * i, 1.0 + 0.01 * i), e.outcome_params)});
  }
  return e;
}

void ScoreOne(benchmark::State& state, OutcomeKind kind, DivergenceKind divergence) {
  const TaskAffordance entry = Entry(kind, divergence);
  const Outcome candidate = CalcOutcome(Track(64, 1.02), entry.outcome_params);
  for (auto _ : state) benchmark::DoNotOptimize(ScoreOutcome(entry, candidate).confidence);
}

void MakeOutcome(benchmark::State& state, OutcomeKind kind) {
  OutcomeParams params;
  params.kind = kind;
  if (kind == OutcomeKind::kTaskFeatures) params.time_bins = 36;
  const ActionRegionTrack track = Track(64, 1.02);
  for (auto _ : state) benchmark::DoNotOptimize(CalcOutcome(track, params).distribution.data());
}

BENCHMARK_CAPTURE(ScoreOne, histogram_discrete, OutcomeKind::kStateHistogram,
                  DivergenceKind::kDiscrete);
BENCHMARK_CAPTURE(ScoreOne, occupancy_discrete, OutcomeKind::kOccupancy, DivergenceKind::kDiscrete);
BENCHMARK_CAPTURE(ScoreOne, knn_states, OutcomeKind::kStateHistogram, DivergenceKind::kKnn);
BENCHMARK_CAPTURE(ScoreOne, task_features_discrete, OutcomeKind::kTaskFeatures,
                  DivergenceKind::kDiscrete);
BENCHMARK_CAPTURE(ScoreOne, task_features_knn, OutcomeKind::kTaskFeatures, DivergenceKind::kKnn);
BENCHMARK_CAPTURE(MakeOutcome, histogram, OutcomeKind::kStateHistogram);
BENCHMARK_CAPTURE(MakeOutcome, task_features, OutcomeKind::kTaskFeatures);
BENCHMARK_CAPTURE(MakeOutcome, occupancy, OutcomeKind::kOccupancy);

}  // namespace
}  // namespace sagat::assessment

BENCHMARK_MAIN();
