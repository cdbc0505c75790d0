#pragma once
// Crafted action-region tracks and outcomes for the assessment tests.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "sagat/assessment/library.h"
#include "sagat/assessment/outcome.h"
#include "sagat/dmp/fit.h"
#include "sagat/scenarios/rollout_camera.h"

namespace sagat::assessment::testing {

// A visible state at (u, v) with angle θ and area fraction a on a 320 × 240 image.
inline rendering::ActionRegionState State(double u, double v, double theta, double a) {
  rendering::ActionRegionState s;
  s.visible = true;
  s.area_fraction = a;
  s.area_px = a * 320 * 240;
  s.centroid_px = {u, v};
  s.orientation_rad = theta;
  return s;
}

// A track of n frames evenly over τ ∈ [0, 1] whose state is state(τ) (or hidden where
// state returns a not-visible state), with occupancy of the single cell under the centroid.
inline ActionRegionTrack MakeTrack(
    int n, const std::function<rendering::ActionRegionState(double)>& state) {
  ActionRegionTrack track;
  for (int i = 0; i < n; ++i) {
    const double tau = n == 1 ? 0.0 : static_cast<double>(i) / (n - 1);
    track.tau.push_back(tau);
    const rendering::ActionRegionState s = state(tau);
    track.states.push_back(s);
    std::vector<float> cells(scenarios::kOccupancyRows * scenarios::kOccupancyColumns, 0.0f);
    if (s.visible && std::isfinite(s.centroid_px.x()) && std::isfinite(s.centroid_px.y())) {
      const int col =
          std::min(scenarios::kOccupancyColumns - 1,
                   static_cast<int>(s.centroid_px.x() / 320 * scenarios::kOccupancyColumns));
      const int row =
          std::min(scenarios::kOccupancyRows - 1,
                   static_cast<int>(s.centroid_px.y() / 240 * scenarios::kOccupancyRows));
      cells[row * scenarios::kOccupancyColumns + col] = 0.5f;
    }
    track.occupancy.push_back(cells);
  }
  return track;
}

// A pour-like track: the region moves right by `shift` px and tilts by `tilt` rad over τ.
inline ActionRegionTrack PourTrack(double shift, double tilt, int n = 120) {
  return MakeTrack(n, [=](double tau) {
    return State(100 + shift * tau, 150 - 40 * tau, tilt * tau, 0.02 - 0.01 * tau);
  });
}

// The shipped pour demonstration fitted as a DMP (for library entries).
inline const dmp::DmpPolicy& PourPolicy() {
  static const dmp::DmpPolicy* policy = new dmp::DmpPolicy(
      dmp::FitDmpFromCsv(std::string(SAGAT_SOURCE_DIR) + "/scenarios/demos/pour.csv",
                         dmp::DmpKind::kDiscrete, dmp::FitOptions{}));
  return *policy;
}

// A small but complete entry: three successful outcomes (pour tracks with small shifts).
inline TaskAffordance MakeEntry(const std::string& task = "pour") {
  TaskAffordance e;
  e.task = task;
  e.policy = PourPolicy();
  for (int i = 0; i < 3; ++i) {
    StoredOutcome s;
    s.grasp_id = "g" + std::to_string(i);
    s.seed = 1000 + i;
    s.outcome = CalcOutcome(PourTrack(60 + 5 * i, 1.0 + 0.05 * i), e.outcome_params);
    e.successes.push_back(s);
  }
  e.ranked_grasps = {{"g0", Pose::Identity(), 12.5, true}, {"bad", Pose::Identity(), 0.25, false}};
  e.ranked_grasps[1].X_RG.translation() << 0.01, -0.02, 0.003;
  e.training_region.half_size << 0.01, 0.02, 0.015;
  e.threshold.delta = 3.0;
  e.threshold.intercept = -0.1;
  e.threshold.slope = 2.5;
  e.threshold.auc = 0.95;
  e.threshold.num_success = 3;
  e.threshold.num_failure = 1;
  e.training_object = {"blue_mug", "scenarios/objects/blue_mug.yaml"};
  e.replays = {{"g0", 1000, true, 12.5, scenarios::RolloutStatus::kOk},
               {"bad", 1003, false, 0.25, scenarios::RolloutStatus::kObjectDropped}};
  e.provenance.demo_file = "scenarios/demos/pour.csv";
  e.provenance.demo_checksum = "fnv1a64:0123456789abcdef";
  e.provenance.seeds = {1000, 1001, 1002, 18446744073709551615ull};
  e.provenance.generator = "test";
  return e;
}

}  // namespace sagat::assessment::testing
