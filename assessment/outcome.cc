#include "assessment/outcome.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "scenarios/rollout_camera.h"

namespace sagat::assessment {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The bin of x in [lo, hi) cut into n equal bins; values outside go to the end bins.
int BinOf(double x, double lo, double hi, int n) {
  const double s = (x - lo) / (hi - lo) * n;
  if (!(s > 0)) return 0;  // also NaN
  return std::min(n - 1, static_cast<int>(s));
}

// The time bin of τ ∈ [0, 1] (τ = 1 in the last bin).
int TimeBinOf(double tau, int time_bins) { return BinOf(tau, 0.0, 1.0, time_bins); }

bool IsVisible(const rendering::ActionRegionState& s) {
  return s.visible && std::isfinite(s.centroid_px.x()) && std::isfinite(s.centroid_px.y());
}

void CheckTrack(const ActionRegionTrack& track, bool need_occupancy) {
  SAGAT_THROW_UNLESS(track.image_width > 0 && track.image_height > 0, track.image_width);
  SAGAT_THROW_UNLESS(track.tau.size() == track.states.size(), track.states.size());
  if (need_occupancy) {
    SAGAT_THROW_UNLESS(track.occupancy.size() == track.states.size(), track.occupancy.size());
    for (const auto& cells : track.occupancy) {
      SAGAT_THROW_UNLESS(
          cells.size() == static_cast<size_t>(scenarios::kOccupancyRows *
                                              scenarios::kOccupancyColumns),
          cells.size());
    }
  }
  for (const double tau : track.tau) SAGAT_THROW_UNLESS(tau >= 0 && tau <= 1, tau);
}

Eigen::VectorXd OccupancyMass(const ActionRegionTrack& track, const OutcomeParams& p) {
  const int block_rows = scenarios::kOccupancyRows / p.occupancy_rows;
  const int block_cols = scenarios::kOccupancyColumns / p.occupancy_columns;
  const int cells = p.occupancy_rows * p.occupancy_columns;
  Eigen::VectorXd raw = Eigen::VectorXd::Zero(p.time_bins * cells);
  std::vector<int> frames_in_bin(p.time_bins, 0);
  // sum each frame's pooled coverage into its time bin
  for (size_t f = 0; f < track.tau.size(); ++f) {
    const int b = TimeBinOf(track.tau[f], p.time_bins);
    ++frames_in_bin[b];
    const std::vector<float>& c = track.occupancy[f];
    for (int r = 0; r < scenarios::kOccupancyRows; ++r) {
      for (int col = 0; col < scenarios::kOccupancyColumns; ++col) {
        const double x = c[r * scenarios::kOccupancyColumns + col];
        SAGAT_THROW_UNLESS(x >= 0 && x <= 1, x);
        const int cell = (r / block_rows) * p.occupancy_columns + col / block_cols;
        raw[b * cells + cell] += x / (block_rows * block_cols);
      }
    }
  }
  // mean over the frames of each bin, then normalise (uniform when nothing was seen)
  for (int b = 0; b < p.time_bins; ++b) {
    if (frames_in_bin[b] > 0) raw.segment(b * cells, cells) /= frames_in_bin[b];
  }
  const double total = raw.sum();
  if (!(total > 0)) return Eigen::VectorXd::Constant(raw.size(), 1.0 / raw.size());
  return raw / total;
}

Eigen::VectorXd HistogramMass(const ActionRegionTrack& track, const OutcomeParams& p) {
  const int per_bin = p.u_bins + p.v_bins + p.orientation_bins + p.area_bins + 1;
  const int u0 = 0, v0 = p.u_bins, o0 = v0 + p.v_bins, a0 = o0 + p.orientation_bins,
            hidden = a0 + p.area_bins;
  Eigen::VectorXd raw = Eigen::VectorXd::Zero(p.time_bins * per_bin);
  std::vector<int> frames_in_bin(p.time_bins, 0);
  const double max_sqrt_area = std::sqrt(p.max_area_fraction);
  // each frame adds one unit of mass to its time bin
  for (size_t f = 0; f < track.tau.size(); ++f) {
    const int b = TimeBinOf(track.tau[f], p.time_bins);
    ++frames_in_bin[b];
    double* m = raw.data() + b * per_bin;
    const rendering::ActionRegionState& s = track.states[f];
    if (!IsVisible(s)) {
      m[hidden] += 1;
      continue;
    }
    m[u0 + BinOf(s.centroid_px.x(), 0, track.image_width, p.u_bins)] += 0.25;
    m[v0 + BinOf(s.centroid_px.y(), 0, track.image_height, p.v_bins)] += 0.25;
    m[o0 + BinOf(s.orientation_rad, -kPi / 2, kPi / 2, p.orientation_bins)] += 0.25;
    m[a0 + BinOf(std::sqrt(std::max(0.0, s.area_fraction)), 0, max_sqrt_area, p.area_bins)] +=
        0.25;
  }
  // each time bin weighs 1 / time_bins; an empty one is all "not visible"
  for (int b = 0; b < p.time_bins; ++b) {
    auto segment = raw.segment(b * per_bin, per_bin);
    if (frames_in_bin[b] > 0) {
      segment /= static_cast<double>(frames_in_bin[b]) * p.time_bins;
    } else {
      segment[hidden] = 1.0 / p.time_bins;
    }
  }
  return raw;
}

Eigen::MatrixXd StateVectors(const ActionRegionTrack& track) {
  Eigen::MatrixXd states(static_cast<Eigen::Index>(track.tau.size()), kStateDimension);
  for (size_t f = 0; f < track.tau.size(); ++f) {
    const rendering::ActionRegionState& s = track.states[f];
    const Eigen::Index r = static_cast<Eigen::Index>(f);
    if (IsVisible(s)) {
      states.row(r) << track.tau[f], s.centroid_px.x() / track.image_width,
          s.centroid_px.y() / track.image_height, s.orientation_rad / kPi,
          std::sqrt(std::max(0.0, s.area_fraction));
    } else {
      states.row(r) << track.tau[f], -1.0, -1.0, 0.0, 0.0;
    }
  }
  return states;
}

}  // namespace

const char* OutcomeKindName(OutcomeKind kind) {
  switch (kind) {
    case OutcomeKind::kOccupancy:
      return "occupancy";
    case OutcomeKind::kStateHistogram:
      return "state_histogram";
  }
  return "?";
}

OutcomeKind ParseOutcomeKind(const std::string& name, const std::string& what) {
  if (name == "occupancy") return OutcomeKind::kOccupancy;
  if (name == "state_histogram") return OutcomeKind::kStateHistogram;
  ThrowInputError("", what,
                  "unknown outcome kind '" + name + "' (expected occupancy or state_histogram)");
}

bool OutcomeParams::IsValid(std::string* error) const {
  auto fail = [&](const char* field, const std::string& detail) {
    if (error) *error = std::string("field '") + field + "': " + detail;
    return false;
  };
  auto positive = [](int n) { return n > 0 && n <= 10000; };
  if (kind != OutcomeKind::kOccupancy && kind != OutcomeKind::kStateHistogram)
    return fail("kind", "unknown kind");
  if (!positive(time_bins))
    return fail("time_bins", "must be in [1, 10000], got " + std::to_string(time_bins));
  if (occupancy_rows <= 0 || scenarios::kOccupancyRows % occupancy_rows != 0)
    return fail("occupancy_rows", "must divide " + std::to_string(scenarios::kOccupancyRows) +
                                      ", got " + std::to_string(occupancy_rows));
  if (occupancy_columns <= 0 || scenarios::kOccupancyColumns % occupancy_columns != 0)
    return fail("occupancy_columns", "must divide " +
                                         std::to_string(scenarios::kOccupancyColumns) + ", got " +
                                         std::to_string(occupancy_columns));
  if (!positive(u_bins)) return fail("u_bins", "must be in [1, 10000]");
  if (!positive(v_bins)) return fail("v_bins", "must be in [1, 10000]");
  if (!positive(orientation_bins)) return fail("orientation_bins", "must be in [1, 10000]");
  if (!positive(area_bins)) return fail("area_bins", "must be in [1, 10000]");
  if (!(max_area_fraction > 0 && max_area_fraction <= 1)) {
    std::ostringstream s;
    s << "must be in (0, 1], got " << max_area_fraction;
    return fail("max_area_fraction", s.str());
  }
  if (!(epsilon > 0 && std::isfinite(epsilon))) {
    std::ostringstream s;
    s << "must be positive and finite, got " << epsilon;
    return fail("epsilon", s.str());
  }
  return true;
}

void OutcomeParams::Validate(const std::string& what) const {
  std::string error;
  if (!IsValid(&error)) throw InputError(what + ": " + error);
}

int OutcomeParams::num_bins() const {
  if (kind == OutcomeKind::kOccupancy) return time_bins * occupancy_rows * occupancy_columns;
  return time_bins * (u_bins + v_bins + orientation_bins + area_bins + 1);
}

bool operator==(const OutcomeParams& a, const OutcomeParams& b) {
  return a.kind == b.kind && a.time_bins == b.time_bins && a.occupancy_rows == b.occupancy_rows &&
         a.occupancy_columns == b.occupancy_columns && a.u_bins == b.u_bins &&
         a.v_bins == b.v_bins && a.orientation_bins == b.orientation_bins &&
         a.area_bins == b.area_bins && a.max_area_fraction == b.max_area_fraction &&
         a.epsilon == b.epsilon;
}

bool operator==(const Outcome& a, const Outcome& b) {
  return a.distribution.size() == b.distribution.size() &&
         (a.distribution.array() == b.distribution.array()).all() &&
         a.states.rows() == b.states.rows() && a.states.cols() == b.states.cols() &&
         (a.states.array() == b.states.array()).all();
}

ActionRegionTrack ExtractTrack(const scenarios::RolloutRecord& record) {
  if (!record.has_camera) {
    ThrowInputError(record.object_file, "camera",
                    "the rollout of grasp '" + record.grasp.id +
                        "' has no camera record; outcomes need the action region's states");
  }
  SAGAT_THROW_UNLESS(record.action_region.size() == record.frames.size(),
                     record.action_region.size());
  SAGAT_THROW_UNLESS(record.action_region_occupancy.empty() ||
                         record.action_region_occupancy.size() == record.frames.size(),
                     record.action_region_occupancy.size());
  const double span = record.trajectory_duration + record.task.hold_time;
  SAGAT_THROW_UNLESS(span > 0, span);
  ActionRegionTrack track;
  track.image_width = record.camera.width;
  track.image_height = record.camera.height;
  // keep the task and hold frames, with τ over the planned task
  for (size_t f = 0; f < record.frames.size(); ++f) {
    const scenarios::Phase phase = record.frames[f].phase;
    if (phase != scenarios::Phase::kTask && phase != scenarios::Phase::kHold) continue;
    const double tau = (record.frames[f].t - record.task_start_time) / span;
    track.tau.push_back(std::clamp(tau, 0.0, 1.0));
    track.states.push_back(record.action_region[f]);
    if (!record.action_region_occupancy.empty())
      track.occupancy.push_back(record.action_region_occupancy[f]);
  }
  return track;
}

Outcome CalcOutcome(const ActionRegionTrack& track, const OutcomeParams& params) {
  params.Validate();
  const bool occupancy = params.kind == OutcomeKind::kOccupancy;
  CheckTrack(track, occupancy);
  Outcome outcome;
  outcome.states = StateVectors(track);
  if (track.tau.empty()) return outcome;
  const Eigen::VectorXd mass = occupancy ? OccupancyMass(track, params)
                                         : HistogramMass(track, params);
  outcome.distribution = SmoothDistribution(mass, params.epsilon);
  return outcome;
}

Outcome CalcOutcome(const scenarios::RolloutRecord& record, const OutcomeParams& params) {
  return CalcOutcome(ExtractTrack(record), params);
}

Eigen::VectorXd SmoothDistribution(const Eigen::Ref<const Eigen::VectorXd>& alpha,
                                   double epsilon) {
  SAGAT_THROW_UNLESS(epsilon > 0 && std::isfinite(epsilon), epsilon);
  for (Eigen::Index i = 0; i < alpha.size(); ++i)
    SAGAT_THROW_UNLESS(alpha[i] >= 0 && std::isfinite(alpha[i]), alpha[i]);
  const double n = static_cast<double>(alpha.size());
  return (alpha.array() + epsilon) / (1.0 + n * epsilon);
}

}  // namespace sagat::assessment
