#include "sagat/assessment/outcome.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <utility>

#include "sagat/common/error.h"
#include "sagat/common/fields.h"
#include "sagat/common/internal/enum_names.h"
#include "sagat/physics/liquid.h"
#include "sagat/scenarios/rollout_camera.h"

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
      SAGAT_THROW_UNLESS(cells.size() == static_cast<size_t>(scenarios::kOccupancyRows *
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
    m[a0 + BinOf(std::sqrt(std::max(0.0, s.area_fraction)), 0, max_sqrt_area, p.area_bins)] += 0.25;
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

// ---- task features ----------------------------------------------------------------------------

// θ − θ₀ wrapped into [−π/2, π/2) (an orientation of an undirected axis).
double WrapHalfTurn(double d) {
  d = std::fmod(d + kPi / 2, kPi);
  if (d < 0) d += kPi;
  return d - kPi / 2;
}

// The elongation (M² − m²) / (M² + m²) ∈ [0, 1] of a region's equivalent ellipse.
double Elongation(const rendering::ActionRegionState& s) {
  const double major2 = s.major_axis_px * s.major_axis_px;
  const double minor2 = s.minor_axis_px * s.minor_axis_px;
  return major2 + minor2 > 0 ? std::clamp((major2 - minor2) / (major2 + minor2), 0.0, 1.0) : 0.0;
}

bool HasPoint(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

// The task features of every frame (rows; NaN where not visible), kNumTaskFeatures columns.
Eigen::MatrixXd TaskFeatures(const ActionRegionTrack& track, const OutcomeParams& p) {
  const Eigen::Index n = static_cast<Eigen::Index>(track.tau.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd x = Eigen::MatrixXd::Constant(n, p.num_task_features(), nan);
  // the liquid is known whether or not the region is seen
  for (Eigen::Index f = 0; f < n; ++f) {
    x(f, 6) = track.liquid_out.empty() ? 0.0 : std::clamp(track.liquid_out[f], 0.0, 1.0);
  }
  // the reference: the first visible frame (and the gripper's point there)
  Eigen::Index first = -1;
  for (Eigen::Index f = 0; f < n && first < 0; ++f) {
    if (IsVisible(track.states[f]) && track.states[f].area_px > 0) first = f;
  }
  if (first < 0) return x;
  // x₃, x₄ start at the first visible task frame; the others at the reference state
  Eigen::Vector2d c1 = track.states[first].centroid_px;
  const bool rest = p.reference == FeatureReference::kRest && track.has_rest &&
                    IsVisible(track.rest) && track.rest.area_px > 0;
  const rendering::ActionRegionState& s0 = rest ? track.rest : track.states[first];
  const Eigen::Vector2d c0 = s0.centroid_px;
  const double unit =
      p.position_unit == PositionUnit::kImage ? track.focal_px : std::sqrt(s0.area_px);
  const bool hand = !track.gripper_px.empty();
  // the gripper's reference: at the first frame from `first` on where it is in view; with the
  // rest reference, the hand arrived at the grasp before it closed, when that was seen
  Eigen::Vector2d g0(nan, nan);
  Eigen::Index g0_frame = -1;
  for (Eigen::Index f = first; hand && f < n && !HasPoint(g0); ++f) {
    if (HasPoint(track.gripper_px[f])) g0 = track.gripper_px[f], g0_frame = f;
  }
  const bool grasp_start = p.reference == FeatureReference::kRest && hand &&
                           track.has_grasp_start && IsVisible(track.grasp_start) &&
                           track.grasp_start.area_px > 0 && HasPoint(track.grasp_start_gripper_px);
  if (grasp_start) {
    c1 = track.grasp_start.centroid_px;
    g0 = track.grasp_start_gripper_px;
  }
  // metric: an image point p of frame f is (p − c) z_f / f_x metres, z_f the gripper's depth;
  // the rest state and the grasp start at the depth of the hand arrived at the grasp
  const bool metric = p.position_unit == PositionUnit::kMetric;
  const auto depth_at = [&](Eigen::Index f) { return metric ? track.gripper_depth_m[f] : nan; };
  const double start_depth = std::isfinite(track.grasp_start_gripper_depth_m)
                                 ? track.grasp_start_gripper_depth_m
                                 : depth_at(first);
  const double z0 = rest ? start_depth : depth_at(first);
  const double z1 = grasp_start ? start_depth : g0_frame >= 0 ? depth_at(g0_frame) : nan;
  const auto metres = [&](const Eigen::Vector2d& px, double z) -> Eigen::Vector2d {
    return (px - track.principal_px) * (z / track.focal_px);
  };
  for (Eigen::Index f = first; f < n; ++f) {
    const rendering::ActionRegionState& s = track.states[f];
    if (!IsVisible(s) || !(s.area_px > 0)) continue;
    const Eigen::Vector2d d =
        metric ? Eigen::Vector2d(metres(s.centroid_px, depth_at(f)) - metres(c0, z0))
               : Eigen::Vector2d((s.centroid_px - c0) / unit);
    x(f, 0) = d.x();
    x(f, 1) = d.y();
    if (hand && HasPoint(g0) && HasPoint(track.gripper_px[f])) {
      const Eigen::Vector2d h =
          metric ? Eigen::Vector2d((s.centroid_px - track.gripper_px[f]) * depth_at(f) -
                                   (c1 - g0) * z1) /
                       track.focal_px
                 : Eigen::Vector2d(((s.centroid_px - track.gripper_px[f]) - (c1 - g0)) / unit);
      x(f, 2) = h.x();
      x(f, 3) = h.y();
    }
    x(f, 4) = std::log(s.area_px / s0.area_px);
    x(f, 5) = WrapHalfTurn(s.orientation_rad - s0.orientation_rad);
    if (p.orientation_measure == OrientationMeasure::kElongationWeighted)
      x(f, 5) *= std::min(Elongation(s), Elongation(s0));
    // the gap to the gripper: the depth camera's in metres, or the image's in the position
    // unit (NaN: not measured, not visible)
    if (p.clearance && p.clearance_measure == ClearanceMeasure::kDepth) {
      if (std::isfinite(s.gripper_gap_m))
        x(f, p.clearance_feature()) = std::min(s.gripper_gap_m, p.clearance_range);
    } else if (p.clearance && std::isfinite(s.gripper_gap_px)) {
      const double scale = metric ? depth_at(f) / track.focal_px : 1.0 / unit;
      x(f, p.clearance_feature()) = std::min(s.gripper_gap_px * scale, p.clearance_range);
    }
  }
  // the in-hand offset now minus `hand_rate_lag` earlier (the earliest frame that has one
  // until the lag has passed)
  if (p.hand_rate && track.span_s > 0) {
    const int r = p.hand_rate_feature();
    const double lag = p.hand_rate_lag / track.span_s;
    Eigen::Index earlier = -1;
    for (Eigen::Index f = first; f < n; ++f) {
      if (std::isnan(x(f, 2))) continue;
      if (earlier < 0) earlier = f;
      // the last frame with an offset at least `lag` before f
      for (Eigen::Index g = earlier + 1; g < f; ++g) {
        if (track.tau[g] > track.tau[f] - lag) break;
        if (!std::isnan(x(g, 2))) earlier = g;
      }
      x(f, r) = x(f, 2) - x(earlier, 2);
      x(f, r + 1) = x(f, 3) - x(earlier, 3);
    }
  }
  return x;
}

// Adds one frame's kernel for value x (NaN: not visible) to the block `m` of feature f.
void AddKernel(double x, int f, const OutcomeParams& p, double* m) {
  const int centres = p.feature_bins(f) - 1;
  if (std::isnan(x)) {
    m[centres] += 1;
    return;
  }
  const double w = p.feature_bandwidth(f);
  const double lo = p.feature_centre(f, 0), hi = p.feature_centre(f, centres - 1);
  x = std::clamp(x, lo, hi);
  // the bins within 4 w of x, weights of a Gaussian of standard deviation w, normalised
  const int k_lo = std::max(0, static_cast<int>(std::floor((x - lo) / w)) - 4);
  const int k_hi = std::min(centres - 1, static_cast<int>(std::ceil((x - lo) / w)) + 4);
  double weights[16];
  double total = 0;
  for (int k = k_lo; k <= k_hi; ++k) {
    const double z = (x - p.feature_centre(f, k)) / w;
    weights[k - k_lo] = std::abs(z) <= 4 ? std::exp(-0.5 * z * z) : 0.0;
    total += weights[k - k_lo];
  }
  for (int k = k_lo; k <= k_hi; ++k) m[k] += weights[k - k_lo] / total;
}

Eigen::VectorXd TaskFeatureMass(const ActionRegionTrack& track, const OutcomeParams& p) {
  const int features = p.num_task_features();
  std::vector<int> offset(features + 1, 0);
  for (int f = 0; f < features; ++f) offset[f + 1] = offset[f] + p.feature_bins(f);
  const int per_bin = offset[features];
  Eigen::VectorXd raw = Eigen::VectorXd::Zero(p.time_bins * per_bin);
  std::vector<int> frames_in_bin(p.time_bins, 0);
  const Eigen::MatrixXd x = TaskFeatures(track, p);
  // each frame adds one kernel to every feature's block of its time bin
  for (Eigen::Index fr = 0; fr < x.rows(); ++fr) {
    const int b = TimeBinOf(track.tau[fr], p.time_bins);
    ++frames_in_bin[b];
    for (int f = 0; f < features; ++f)
      AddKernel(x(fr, f), f, p, raw.data() + b * per_bin + offset[f]);
  }
  // every (time bin, feature) block weighs w_f / (time_bins · Σ w) (w_f = 1 when not given);
  // empty: not visible
  const double weight_sum =
      p.feature_weights.empty()
          ? features
          : std::accumulate(p.feature_weights.begin(), p.feature_weights.end(), 0.0);
  for (int b = 0; b < p.time_bins; ++b) {
    for (int f = 0; f < features; ++f) {
      const double w = p.feature_weights.empty() ? 1.0 : p.feature_weights[f];
      const double block_weight = w / (static_cast<double>(p.time_bins) * weight_sum);
      auto block = raw.segment(b * per_bin + offset[f], p.feature_bins(f));
      if (frames_in_bin[b] > 0) {
        block *= block_weight / frames_in_bin[b];
      } else {
        block[p.feature_bins(f) - 1] = block_weight;
      }
    }
  }
  return raw;
}

// Per-frame state vectors of the task features for the k-NN estimator: (τ · time_bins,
// x_f / w_f); a feature that is not visible sits at (R_f / w_f + 10), away from every state.
Eigen::MatrixXd TaskFeatureStates(const ActionRegionTrack& track, const OutcomeParams& p) {
  const Eigen::MatrixXd x = TaskFeatures(track, p);
  Eigen::MatrixXd states(x.rows(), x.cols() + 1);
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    states(r, 0) = track.tau[r] * p.time_bins;
    for (int f = 0; f < x.cols(); ++f) {
      const double w = p.feature_bandwidth(f);
      const double far = p.feature_centre(f, p.feature_bins(f) - 2) / w + 10;
      states(r, f + 1) = std::isnan(x(r, f)) ? far : x(r, f) / w;
    }
  }
  return states;
}

}  // namespace

namespace {

// Each enum's names, in the order the messages list them.
constexpr std::pair<const char*, OutcomeKind> kOutcomeKindNames[] = {
    {"occupancy", OutcomeKind::kOccupancy},
    {"state_histogram", OutcomeKind::kStateHistogram},
    {"task_features", OutcomeKind::kTaskFeatures}};
constexpr std::pair<const char*, FeatureReference> kReferenceNames[] = {
    {"task_start", FeatureReference::kTaskStart}, {"rest", FeatureReference::kRest}};
constexpr std::pair<const char*, OrientationMeasure> kOrientationNames[] = {
    {"angle", OrientationMeasure::kAngle},
    {"elongation_weighted", OrientationMeasure::kElongationWeighted}};
constexpr std::pair<const char*, ClearanceMeasure> kClearanceNames[] = {
    {"image", ClearanceMeasure::kImage}, {"depth", ClearanceMeasure::kDepth}};
constexpr std::pair<const char*, PositionUnit> kUnitNames[] = {{"image", PositionUnit::kImage},
                                                               {"region", PositionUnit::kRegion},
                                                               {"metric", PositionUnit::kMetric}};

using ::sagat::internal::NameOf;
using ::sagat::internal::ValueOf;

}  // namespace

const char* OutcomeKindName(OutcomeKind kind) { return NameOf(kind, kOutcomeKindNames); }
OutcomeKind ParseOutcomeKind(const std::string& name, const std::string& what) {
  return ValueOf(name, what, "outcome kind", kOutcomeKindNames);
}

const char* FeatureReferenceName(FeatureReference reference) {
  return NameOf(reference, kReferenceNames);
}
FeatureReference ParseFeatureReference(const std::string& name, const std::string& what) {
  return ValueOf(name, what, "reference", kReferenceNames);
}

const char* OrientationMeasureName(OrientationMeasure measure) {
  return NameOf(measure, kOrientationNames);
}
OrientationMeasure ParseOrientationMeasure(const std::string& name, const std::string& what) {
  return ValueOf(name, what, "orientation measure", kOrientationNames);
}

const char* ClearanceMeasureName(ClearanceMeasure measure) {
  return NameOf(measure, kClearanceNames);
}
ClearanceMeasure ParseClearanceMeasure(const std::string& name, const std::string& what) {
  return ValueOf(name, what, "clearance measure", kClearanceNames);
}

const char* PositionUnitName(PositionUnit unit) { return NameOf(unit, kUnitNames); }
PositionUnit ParsePositionUnit(const std::string& name, const std::string& what) {
  return ValueOf(name, what, "position unit", kUnitNames);
}

bool OutcomeParams::IsValid(std::string* error) const {
  auto fail = [&](const char* field, const std::string& detail) {
    if (error) *error = std::string("field '") + field + "': " + detail;
    return false;
  };
  auto positive = [](int n) { return n > 0 && n <= 10000; };
  // "must be positive and finite[ (unit)], got x"
  auto not_positive_finite = [](double x, const char* unit = "") {
    std::ostringstream s;
    s << "must be positive and finite" << unit << ", got " << x;
    return s.str();
  };
  if (kind != OutcomeKind::kOccupancy && kind != OutcomeKind::kStateHistogram &&
      kind != OutcomeKind::kTaskFeatures)
    return fail("kind", "unknown kind");
  if (region != scenarios::CameraRegion::kOpening && region != scenarios::CameraRegion::kTaskPart)
    return fail("region", "unknown camera region");
  if (reference != FeatureReference::kTaskStart && reference != FeatureReference::kRest)
    return fail("reference", "unknown reference");
  if (position_unit != PositionUnit::kImage && position_unit != PositionUnit::kRegion &&
      position_unit != PositionUnit::kMetric)
    return fail("position_unit", "unknown unit");
  if (orientation_measure != OrientationMeasure::kAngle &&
      orientation_measure != OrientationMeasure::kElongationWeighted)
    return fail("orientation_measure", "unknown measure");
  // every bandwidth positive and finite, every range at least its bandwidth (at most 1000 bins)
  const struct {
    const char* name;
    double bandwidth, range;
  } features[] = {{"position", position_bandwidth, position_range},
                  {"hand", hand_bandwidth, hand_range},
                  {"area", area_bandwidth, area_range},
                  {"orientation", orientation_bandwidth, kPi / 2},
                  {"liquid", liquid_bandwidth, 1.0},
                  {"clearance", clearance_bandwidth, clearance_range},
                  {"hand_rate", hand_rate_bandwidth, hand_rate_range}};
  for (const auto& f : features) {
    if (!(f.bandwidth > 0 && std::isfinite(f.bandwidth) && f.range >= f.bandwidth &&
          std::isfinite(f.range) && f.range / f.bandwidth <= 500)) {
      std::ostringstream s;
      s << "bandwidth " << f.bandwidth << " and range " << f.range
        << ": need 0 < bandwidth ≤ range ≤ 500 bandwidths";
      return fail(f.name, s.str());
    }
  }
  if (!feature_weights.empty()) {
    if (static_cast<int>(feature_weights.size()) != num_task_features()) {
      return fail("feature_weights", "has " + std::to_string(feature_weights.size()) +
                                         " entries for " + std::to_string(num_task_features()) +
                                         " task features");
    }
    for (const double w : feature_weights) {
      if (!(w > 0 && std::isfinite(w)))
        return fail("feature_weights", "every weight " + not_positive_finite(w));
    }
  }
  if (!(hand_rate_lag > 0 && std::isfinite(hand_rate_lag)))
    return fail("hand_rate_lag", not_positive_finite(hand_rate_lag, " (s)"));
  if (!positive(time_bins))
    return fail("time_bins", "must be in [1, 10000], got " + std::to_string(time_bins));
  if (occupancy_rows <= 0 || scenarios::kOccupancyRows % occupancy_rows != 0)
    return fail("occupancy_rows", "must divide " + std::to_string(scenarios::kOccupancyRows) +
                                      ", got " + std::to_string(occupancy_rows));
  if (occupancy_columns <= 0 || scenarios::kOccupancyColumns % occupancy_columns != 0)
    return fail("occupancy_columns", "must divide " + std::to_string(scenarios::kOccupancyColumns) +
                                         ", got " + std::to_string(occupancy_columns));
  if (!positive(u_bins)) return fail("u_bins", "must be in [1, 10000]");
  if (!positive(v_bins)) return fail("v_bins", "must be in [1, 10000]");
  if (!positive(orientation_bins)) return fail("orientation_bins", "must be in [1, 10000]");
  if (!positive(area_bins)) return fail("area_bins", "must be in [1, 10000]");
  if (!(max_area_fraction > 0 && max_area_fraction <= 1)) {
    std::ostringstream s;
    s << "must be in (0, 1], got " << max_area_fraction;
    return fail("max_area_fraction", s.str());
  }
  if (!(epsilon > 0 && std::isfinite(epsilon)))
    return fail("epsilon", not_positive_finite(epsilon));
  return true;
}

void OutcomeParams::Validate(const std::string& what) const {
  std::string error;
  if (!IsValid(&error)) throw InputError(what + ": " + error);
}

int OutcomeParams::num_bins() const {
  if (kind == OutcomeKind::kOccupancy) return time_bins * occupancy_rows * occupancy_columns;
  if (kind == OutcomeKind::kTaskFeatures) {
    int per_bin = 0;
    for (int f = 0; f < num_task_features(); ++f) per_bin += feature_bins(f);
    return time_bins * per_bin;
  }
  return time_bins * (u_bins + v_bins + orientation_bins + area_bins + 1);
}

double OutcomeParams::feature_bandwidth(int f) const {
  if (f == clearance_feature()) return clearance_bandwidth;
  if (hand_rate && (f == hand_rate_feature() || f == hand_rate_feature() + 1))
    return hand_rate_bandwidth;
  switch (f) {
    case 0:
    case 1:
      return position_bandwidth;
    case 2:
    case 3:
      return hand_bandwidth;
    case 4:
      return area_bandwidth;
    case 5:
      return orientation_bandwidth;
    default:
      return liquid_bandwidth;
  }
}

int OutcomeParams::feature_bins(int f) const {
  const double w = feature_bandwidth(f);
  // one-sided (k = 0…K) for the liquid and the gap, plus the not-visible bin
  if (f == 6) return static_cast<int>(std::ceil(1.0 / w - 1e-9)) + 2;
  if (f == clearance_feature()) return static_cast<int>(std::ceil(clearance_range / w - 1e-9)) + 2;
  const double range = f < 2    ? position_range
                       : f < 4  ? hand_range
                       : f == 4 ? area_range
                       : f == 5 ? kPi / 2
                                : hand_rate_range;
  return 2 * static_cast<int>(std::ceil(range / w - 1e-9)) + 2;  // k = −K…K, not visible
}

double OutcomeParams::feature_centre(int f, int k) const {
  const double w = feature_bandwidth(f);
  if (f == 6 || f == clearance_feature()) return k * w;
  const int centres = feature_bins(f) - 1;
  return (k - (centres - 1) / 2) * w;
}

bool operator==(const OutcomeParams& a, const OutcomeParams& b) { return FieldsEqual(a, b); }

std::string TaskFeatureName(const OutcomeParams& params, int f) {
  static const char* const kNames[] = {"position_u", "position_v",  "hand_u", "hand_v",
                                       "area",       "orientation", "liquid"};
  SAGAT_THROW_UNLESS(f >= 0 && f < params.num_task_features(), f);
  if (f == params.clearance_feature()) return "clearance";
  if (f == params.hand_rate_feature()) return "hand_rate_u";
  if (params.hand_rate && f == params.hand_rate_feature() + 1) return "hand_rate_v";
  return kNames[f];
}

std::vector<double> CalcDivergenceByFeature(const OutcomeParams& params, const Outcome& alpha,
                                            const Outcome& alpha_bar) {
  const Eigen::Index n = params.num_bins();
  if (params.kind != OutcomeKind::kTaskFeatures || alpha.distribution.size() != n ||
      alpha_bar.distribution.size() != n) {
    ThrowInputError("", "outcome",
                    "a divergence by feature needs two task-feature outcomes of " +
                        std::to_string(n) + " bins");
  }
  const int features = params.num_task_features();
  std::vector<double> by_feature(features, 0.0);
  Eigen::Index i = 0;
  for (int b = 0; b < params.time_bins; ++b) {
    for (int f = 0; f < features; ++f) {
      for (int k = 0; k < params.feature_bins(f); ++k, ++i) {
        const double a = alpha.distribution[i], q = alpha_bar.distribution[i];
        if (a > 0) by_feature[f] += a * std::log(a / q);
      }
    }
  }
  return by_feature;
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
  track.focal_px = record.camera.fx;
  track.principal_px = {record.camera.cx, record.camera.cy};
  track.span_s = span;
  // keep the task and hold frames, with τ over the planned task, and the last settle frame
  for (size_t f = 0; f < record.frames.size(); ++f) {
    const scenarios::Phase phase = record.frames[f].phase;
    if (phase == scenarios::Phase::kSettle) {
      track.has_rest = true;
      track.rest = record.action_region[f];
    }
    if (phase == scenarios::Phase::kClose && !track.has_grasp_start) {
      track.has_grasp_start = true;
      track.grasp_start = record.action_region[f];
      track.grasp_start_gripper_px = record.camera.Project(record.frames[f].X_WE.translation());
      track.grasp_start_gripper_depth_m =
          record.camera.CalcDepth(record.frames[f].X_WE.translation());
    }
    if (phase != scenarios::Phase::kTask && phase != scenarios::Phase::kHold) continue;
    const double tau = (record.frames[f].t - record.task_start_time) / span;
    track.tau.push_back(std::clamp(tau, 0.0, 1.0));
    track.states.push_back(record.action_region[f]);
    if (!record.action_region_occupancy.empty())
      track.occupancy.push_back(record.action_region_occupancy[f]);
    // the gripper's image point and the liquid out of the object
    track.gripper_px.push_back(record.camera.Project(record.frames[f].X_WE.translation()));
    track.gripper_depth_m.push_back(record.camera.CalcDepth(record.frames[f].X_WE.translation()));
    const auto& fates = record.frames[f].fates;
    const int in_source = physics::AtFate(fates, physics::ParticleFate::kInSource);
    track.liquid_out.push_back(record.num_particles > 0
                                   ? 1.0 - static_cast<double>(in_source) /
                                               static_cast<double>(record.num_particles)
                                   : 0.0);
  }
  return track;
}

Outcome CalcOutcome(const ActionRegionTrack& track, const OutcomeParams& params) {
  params.Validate();
  const bool occupancy = params.kind == OutcomeKind::kOccupancy;
  const bool features = params.kind == OutcomeKind::kTaskFeatures;
  CheckTrack(track, occupancy);
  if (features) {
    SAGAT_THROW_UNLESS(track.focal_px > 0, track.focal_px);
    SAGAT_THROW_UNLESS(track.gripper_px.empty() || track.gripper_px.size() == track.tau.size(),
                       track.gripper_px.size());
    SAGAT_THROW_UNLESS(track.liquid_out.empty() || track.liquid_out.size() == track.tau.size(),
                       track.liquid_out.size());
    if (params.position_unit == PositionUnit::kMetric &&
        track.gripper_depth_m.size() != track.tau.size()) {
      ThrowInputError("", "position_unit",
                      "metric positions need the gripper's depth at every task frame (" +
                          std::to_string(track.gripper_depth_m.size()) + " for " +
                          std::to_string(track.tau.size()) + " frames)");
    }
  }
  Outcome outcome;
  outcome.states = features ? TaskFeatureStates(track, params) : StateVectors(track);
  if (track.tau.empty()) return outcome;
  const Eigen::VectorXd mass = occupancy  ? OccupancyMass(track, params)
                               : features ? TaskFeatureMass(track, params)
                                          : HistogramMass(track, params);
  outcome.distribution = SmoothDistribution(mass, params.epsilon);
  return outcome;
}

Outcome CalcOutcome(const scenarios::RolloutRecord& record, const OutcomeParams& params) {
  return CalcOutcome(ExtractTrack(record), params);
}

double CalcMotionPeriod(const scenarios::RolloutRecord& record, double min_excursion) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (const scenarios::RolloutFrame& f : record.frames) {
    if (f.phase != scenarios::Phase::kTask && f.phase != scenarios::Phase::kHold) continue;
    t.push_back(f.t);
    p.push_back(f.X_WO.translation());
  }
  double period = 0;
  for (int axis = 0; axis < 3; ++axis) {
    // turning points with hysteresis: the position retreats min_excursion from its extreme
    std::vector<double> turns;
    if (p.empty()) break;
    double extreme = p[0][axis], extreme_t = t[0];
    int direction = 0;  // +1 rising, −1 falling, 0 not yet known
    for (size_t k = 1; k < p.size(); ++k) {
      const double x = p[k][axis];
      if (direction >= 0 && x > extreme) {
        extreme = x, extreme_t = t[k];
        if (direction == 0 && x - p[0][axis] > min_excursion) direction = 1;
      } else if (direction <= 0 && x < extreme) {
        extreme = x, extreme_t = t[k];
        if (direction == 0 && p[0][axis] - x > min_excursion) direction = -1;
      }
      if (direction == 1 && extreme - x > min_excursion) {
        turns.push_back(extreme_t);
        direction = -1, extreme = x, extreme_t = t[k];
      } else if (direction == -1 && x - extreme > min_excursion) {
        turns.push_back(extreme_t);
        direction = 1, extreme = x, extreme_t = t[k];
      }
    }
    if (turns.size() < 3) continue;
    std::vector<double> gaps;
    for (size_t k = 1; k < turns.size(); ++k) gaps.push_back(turns[k] - turns[k - 1]);
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
    const double axis_period = 2 * gaps[gaps.size() / 2];
    if (period == 0 || axis_period < period) period = axis_period;
  }
  return period;
}

int ChooseTimeBins(double period, double span, int samples_per_period, int min_bins) {
  SAGAT_THROW_UNLESS(span > 0 && samples_per_period > 0 && min_bins > 0, span);
  if (!(period > 0)) return min_bins;
  const double bins = std::ceil(samples_per_period * span / period - 1e-9);
  return std::clamp(static_cast<int>(bins), min_bins, 200);
}

Eigen::VectorXd SmoothDistribution(const Eigen::Ref<const Eigen::VectorXd>& alpha, double epsilon) {
  SAGAT_THROW_UNLESS(epsilon > 0 && std::isfinite(epsilon), epsilon);
  for (Eigen::Index i = 0; i < alpha.size(); ++i)
    SAGAT_THROW_UNLESS(alpha[i] >= 0 && std::isfinite(alpha[i]), alpha[i]);
  const double n = static_cast<double>(alpha.size());
  return (alpha.array() + epsilon) / (1.0 + n * epsilon);
}

}  // namespace sagat::assessment
