#pragma once
/// @file
/// Outcomes: the paper's α, the state evolution of the action region S_O over a task, as a
/// discrete distribution over bins (plus the per-frame states for the k-NN divergence).
///
/// Only the task part of a rollout counts: the frames whose phase is task or hold. Their time
/// is normalised over the planned task, τ = (t − t_start) / (T_trajectory + T_hold) clamped to
/// [0, 1], so rollouts of different durations compare bin for bin; τ ∈ [0, 1] is cut into
/// `time_bins` equal bins (τ = 1 falls in the last).
///
/// Two representations (OutcomeKind):
///  - **occupancy**: bins (b, j) = time bin × image cell of a pooled grid (the rollout's
///    12 × 16 coverage grid averaged over blocks to occupancy_rows × occupancy_columns).
///    raw(b, j) = the mean over the frames in bin b of the region's coverage of cell j; α is raw
///    normalised to sum 1. A rollout whose region is never seen has raw ≡ 0 and gets the
///    uniform distribution.
///  - **state histograms**: per time bin, four histograms of the frames' state (centroid u over
///    [0, width), centroid v over [0, height), orientation over [−π/2, π/2], √area_fraction
///    over [0, √max_area_fraction], the last bin taking larger areas) and one "not visible"
///    bin. A visible frame puts ¼ in one bin of each histogram, a frame where the region is not
///    visible puts 1 in the not-visible bin; each time bin is then normalised by its frame count
///    and weighs 1 / time_bins (a time bin with no frame, e.g. after a rollout stopped early,
///    puts its whole weight in its not-visible bin).
///
///  - **task features** (the default of `sagat learn`): what the tasks' ground truths judge,
///    seen by the camera and normalised so that it does not depend on the object's looks. Per
///    task frame, with (u₀, v₀, a₀, θ₀) the region's centroid, area and orientation in the
///    reference state (`reference`: task_start → the first visible task frame; rest → the
///    object at rest before the grasp, unoccluded, when that was seen, else the first visible
///    task frame), (u₁, v₁, g₁) the centroid and the gripper's image point g = Project(p_WE)
///    at the first visible task frame (rest: when the hand had arrived at the grasp, before it
///    closed, when that was seen), and ℓ the position unit (`position_unit`: image →
///    ℓ = f_x, so a displacement is Δpx / f_x, about metres per metre of depth, the same for
///    every object the object-centric policy moves; region → ℓ = √a₀ px, the region's own
///    size; metric → each image point p of frame f becomes (p − c) z_f / f_x metres, c the
///    principal point and z_f the gripper's depth (the hand is the robot's own, so its depth
///    is known), and the differences below are taken between those: a region that moves
///    towards the camera no longer seems to move in the image or in the hand):
///      x₁, x₂ = (u − u₀, v − v₀) / ℓ                      the region relative to its reference
///      x₃, x₄ = ((u − g_u) − (u₁ − g_u₁), (v − g_v) − (v₁ − g_v₁)) / ℓ
///                                                         the region relative to the gripper
///                                                         (in-hand motion, slip)
///      x₅ = log(a / a₀)                                   the area as a ratio to the reference
///      x₆ = wrap(θ − θ₀) ∈ [−π/2, π/2)                    the orientation relative to it
///           (`orientation_measure` elongation_weighted: min(e, e₀) · wrap(θ − θ₀), with
///           e = (M² − m²) / (M² + m²) ∈ [0, 1] of the equivalent ellipse's axes M ≥ m, so a
///           near-round region, whose axis is noise, adds a rotation near 0)
///      x₇ = the fraction of the liquid out of the held object (liquid_out in the track)
///      x₈ = min(gap, R₈) / ℓ (only with `clearance`): the image gap between the region and
///           the gripper (ActionRegionState::gripper_gap_px, the nearest pixels of the two;
///           metric: gap · z_f / f_x), what the handover's clearance criterion judges as the
///           camera sees it (a lower bound of the 3-D gap); with `clearance_measure` depth the
///           depth camera's 3-D gap in metres (gripper_gap_m); bins k·w₈, k = 0…⌈R₈ / w₈⌉
///      x₉, x₁₀ = the in-hand offset (x₃, x₄) now minus L seconds earlier (only with
///           `hand_rate`; L = hand_rate_lag, the earliest task frame until L has passed): the
///           in-hand motion over the last L seconds, what the handover's still window judges
///           (2 mm in 0.5 s), seen apart from the offset the closing grasp left
///    With the rest reference, what the closing grasp did to the object (turned or moved it in
///    the hand, covered part of the region) is seen from the first task frame on.
///    Each feature f has a bandwidth w_f (its tolerance: `*_bandwidth`) and a range R_f; its
///    bins are centred on k·w_f, k = −K…K, K = ⌈R_f / w_f⌉ (x₇: k = 0…⌈1 / w₇⌉), so the
///    demonstrated start state (0) is a bin centre, never an edge, plus one "not visible" bin.
///    A frame adds a discretised Gaussian kernel, mass ∝ exp(−(x − k w_f)² / (2 w_f²)) over the
///    bins within 4 w_f (x clamped to the range first), normalised to 1 (a density estimate,
///    not a hard count: a state between two bin centres shares its mass); a hidden frame (or
///    one without a gripper point) adds 1 to the not-visible bin of the visual features.
///    Each (time bin, feature) block is normalised to weigh 1 / (time_bins · F), F the number
///    of features (7, plus 1 with `clearance`, plus 2 with `hand_rate`), or with
///    `feature_weights` w_f / (time_bins · Σ w); a time bin
///    without frames (a rollout that stopped early) is all not visible. The discrete KL of
///    two such outcomes is the mean over blocks of the blocks' KL, and two kernels whose
///    centres differ by Δ give about Δ² / (2 w_f²): a deviation is counted in tolerances.
///    The time bins should give at least 4 samples per period of the demonstrated motion
///    (CalcMotionPeriod, ChooseTimeBins).
///
/// Smoothing (so that KL stays finite where a bin is empty): additive,
///   α_i ← (α_i + ε) / (1 + n ε),   n = the number of bins,
/// which keeps Σ α = 1 and makes every α_i ≥ ε / (1 + n ε) > 0. Default ε = 1e-3.
///
/// Per-frame state vectors (for the k-NN estimator, divergence.h), one row per task frame:
///   s = (τ, u / width, v / height, θ / π, √area_fraction),
/// and for a frame where the region is not visible s = (τ, −1, −1, 0, 0), a point away from
/// every visible state.
///
/// Thread-safety: value types and free functions without shared state; safe from any thread.
/// The same track and parameters give a bit-identical outcome.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/rendering/camera.h"
#include "sagat/rendering/segmentation.h"
#include "sagat/scenarios/rollout.h"

namespace sagat::assessment {

enum class OutcomeKind {
  kOccupancy,       ///< time bins × pooled image cells
  kStateHistogram,  ///< time bins × (u, v, orientation, area histograms + not visible)
  kTaskFeatures,    ///< time bins × relative, appearance-normalised features (file comment)
};
/// "occupancy", "state_histogram" or "task_features".
const char* OutcomeKindName(OutcomeKind kind);
/// @throws InputError for any other name (naming `what`).
OutcomeKind ParseOutcomeKind(const std::string& name, const std::string& what = "kind");

/// The state the task features' x₁, x₂, x₅ and x₆ are relative to (see the file comment).
enum class FeatureReference {
  kTaskStart,  ///< the first visible task frame (after the grasp closed)
  kRest,       ///< the object at rest before the grasp (the last settle frame), if seen
};
/// "task_start" or "rest".
const char* FeatureReferenceName(FeatureReference reference);
/// @throws InputError for any other name (naming `what`).
FeatureReference ParseFeatureReference(const std::string& name,
                                       const std::string& what = "reference");

/// How x₆ measures the region's rotation (see the file comment).
enum class OrientationMeasure {
  kAngle,               ///< wrap(θ − θ₀)
  kElongationWeighted,  ///< min(e, e₀) · wrap(θ − θ₀), e the region's elongation
};
/// "angle" or "elongation_weighted".
const char* OrientationMeasureName(OrientationMeasure measure);
/// @throws InputError for any other name (naming `what`).
OrientationMeasure ParseOrientationMeasure(const std::string& name,
                                           const std::string& what = "orientation_measure");

/// How x₈ measures the gap between the region and the gripper (see the file comment).
enum class ClearanceMeasure {
  kImage,  ///< the image gap (ActionRegionState::gripper_gap_px), in the position unit
  kDepth,  ///< the 3-D gap of the depth camera's points (ActionRegionState::gripper_gap_m), m
};
/// "image" or "depth".
const char* ClearanceMeasureName(ClearanceMeasure measure);
/// @throws InputError for any other name (naming `what`).
ClearanceMeasure ParseClearanceMeasure(const std::string& name,
                                       const std::string& what = "clearance_measure");

/// The unit of the task features' positions (see the file comment).
enum class PositionUnit {
  kImage,   ///< Δpx / f_x
  kRegion,  ///< Δpx / √(first-frame area in px)
  kMetric,  ///< metres: each frame's pixels back-projected at the gripper's depth
};
/// "image", "region" or "metric".
const char* PositionUnitName(PositionUnit unit);
/// @throws InputError for any other name (naming `what`).
PositionUnit ParsePositionUnit(const std::string& name, const std::string& what = "position_unit");

// the enums' names for the field archives (common/internal/json_fields.h)
inline const char* EnumName(OutcomeKind kind) { return OutcomeKindName(kind); }
inline void ParseEnum(const std::string& name, OutcomeKind* kind) {
  *kind = ParseOutcomeKind(name, "");
}
inline const char* EnumName(FeatureReference reference) { return FeatureReferenceName(reference); }
inline void ParseEnum(const std::string& name, FeatureReference* reference) {
  *reference = ParseFeatureReference(name, "");
}
inline const char* EnumName(OrientationMeasure measure) { return OrientationMeasureName(measure); }
inline void ParseEnum(const std::string& name, OrientationMeasure* measure) {
  *measure = ParseOrientationMeasure(name, "");
}
inline const char* EnumName(ClearanceMeasure measure) { return ClearanceMeasureName(measure); }
inline void ParseEnum(const std::string& name, ClearanceMeasure* measure) {
  *measure = ParseClearanceMeasure(name, "");
}
inline const char* EnumName(PositionUnit unit) { return PositionUnitName(unit); }
inline void ParseEnum(const std::string& name, PositionUnit* unit) {
  *unit = ParsePositionUnit(name, "");
}

/// The number of task features always computed (x₁ … x₇); OutcomeParams::clearance adds x₈,
/// OutcomeParams::hand_rate the pair x₉, x₁₀ (after x₈ when both are on).
inline constexpr int kNumTaskFeatures = 7;

/// How a rollout becomes a distribution. Value type, stored in the library.
struct OutcomeParams {
  OutcomeKind kind = OutcomeKind::kStateHistogram;
  /// What the camera segments as the action region (scenarios::CameraRegion): the rollouts
  /// scored against this entry are rendered with it.
  scenarios::CameraRegion region = scenarios::CameraRegion::kOpening;
  int time_bins = 8;               ///< > 0
  int occupancy_rows = 6;          ///< pooled grid; divides kOccupancyRows (12)
  int occupancy_columns = 8;       ///< pooled grid; divides kOccupancyColumns (16)
  int u_bins = 8;                  ///< centroid u histogram over [0, width), > 0
  int v_bins = 8;                  ///< centroid v histogram over [0, height), > 0
  int orientation_bins = 8;        ///< over [−π/2, π/2], > 0
  int area_bins = 8;               ///< √area_fraction over [0, √max_area_fraction], > 0
  double max_area_fraction = 0.1;  ///< in (0, 1]; larger areas go in the last bin
  double epsilon = 1e-3;           ///< additive smoothing ε, > 0 and finite
  // task features (kTaskFeatures); bandwidths > 0, ranges ≥ bandwidth
  FeatureReference reference = FeatureReference::kTaskStart;
  PositionUnit position_unit = PositionUnit::kImage;
  OrientationMeasure orientation_measure = OrientationMeasure::kAngle;
  /// x₁, x₂ (unit ℓ; 0.02 ≈ 16 mm at the 0.8 m camera; metric: 20 mm)
  double position_bandwidth = 0.02;
  double position_range = 0.3;  ///< x₁, x₂
  /// x₃, x₄ (unit ℓ; ≈ 8 mm, the shake's 10 mm slip limit; metric: 10 mm)
  double hand_bandwidth = 0.01;
  double hand_range = 0.06;                            ///< x₃, x₄
  double area_bandwidth = 0.1;                         ///< x₅ (log ratio)
  double area_range = 1.0;                             ///< x₅
  double orientation_bandwidth = 0.17453292519943295;  ///< x₆, rad (10°)
  double liquid_bandwidth = 0.05;                      ///< x₇ (fraction of the particles)
  /// x₈, the image gap between the region and the gripper (file comment): off by default.
  bool clearance = false;
  /// x₈'s gap: the image's (a lower bound of the 3-D gap) or the depth camera's (the rollouts
  /// scored against this entry then render depth).
  ClearanceMeasure clearance_measure = ClearanceMeasure::kImage;
  double clearance_bandwidth = 0.005;  ///< x₈ (unit ℓ; metric: 5 mm, half the handover's 10 mm)
  double clearance_range = 0.03;       ///< x₈: larger gaps count as this
  /// x₉, x₁₀, the in-hand motion over the last `hand_rate_lag` seconds (file comment): off by
  /// default.
  bool hand_rate = false;
  double hand_rate_lag = 0.5;          ///< s (the handover's still window)
  double hand_rate_bandwidth = 0.002;  ///< x₉, x₁₀ (unit ℓ; metric: 2 mm, the handover's limit)
  double hand_rate_range = 0.02;       ///< x₉, x₁₀
  /// Task features: the weight of each feature's blocks (num_task_features() entries, each > 0;
  /// empty: 1 each). A (time bin, feature) block weighs w_f / (time_bins · Σ w), so feature f's
  /// share of D scales with w_f (the discrete divergence; the k-NN states are not weighted).
  /// `sagat learn --feature-weights spread` sets them from the training successes' spread
  /// (CalcSpreadWeights, learning.h).
  std::vector<double> feature_weights;

  /// True when every field is usable; else false and a message naming the first bad field.
  /// Nullable: error.
  bool IsValid(std::string* error) const;
  /// @throws InputError "WHAT: field 'F': ..." for the first bad field.
  void Validate(const std::string& what = "outcome parameters") const;
  /// The number of bins n of a distribution made with these parameters.
  int num_bins() const;
  /// Task features: how many (kNumTaskFeatures, plus x₈ with `clearance`, plus x₉, x₁₀ with
  /// `hand_rate`).
  int num_task_features() const {
    return kNumTaskFeatures + (clearance ? 1 : 0) + (hand_rate ? 2 : 0);
  }
  /// Task features: the column of x₈ and of x₉ (x₁₀ is the next), −1 when off.
  int clearance_feature() const { return clearance ? kNumTaskFeatures : -1; }
  int hand_rate_feature() const { return hand_rate ? kNumTaskFeatures + (clearance ? 1 : 0) : -1; }
  /// Task features: the bins of feature f ∈ [0, num_task_features()) including its not-visible
  /// bin, and the bin centre of index k (k < bins − 1).
  int feature_bins(int f) const;
  double feature_centre(int f, int k) const;
  /// Task features: the bandwidth w_f.
  double feature_bandwidth(int f) const;

  /// The field list (common/fields.h): the library's writer, reader and operator== use it.
  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("kind", self.kind);
    visit("region", self.region);
    visit("time_bins", self.time_bins);
    visit("occupancy_rows", self.occupancy_rows);
    visit("occupancy_columns", self.occupancy_columns);
    visit("u_bins", self.u_bins);
    visit("v_bins", self.v_bins);
    visit("orientation_bins", self.orientation_bins);
    visit("area_bins", self.area_bins);
    visit("max_area_fraction", self.max_area_fraction);
    visit("epsilon", self.epsilon);
    visit("reference", self.reference);
    visit("position_unit", self.position_unit);
    visit("orientation_measure", self.orientation_measure);
    visit("position_bandwidth", self.position_bandwidth);
    visit("position_range", self.position_range);
    visit("hand_bandwidth", self.hand_bandwidth);
    visit("hand_range", self.hand_range);
    visit("area_bandwidth", self.area_bandwidth);
    visit("area_range", self.area_range);
    visit("orientation_bandwidth", self.orientation_bandwidth);
    visit("liquid_bandwidth", self.liquid_bandwidth);
    visit("clearance", self.clearance);
    visit("clearance_measure", self.clearance_measure);
    visit("clearance_bandwidth", self.clearance_bandwidth);
    visit("clearance_range", self.clearance_range);
    visit("hand_rate", self.hand_rate);
    visit("hand_rate_lag", self.hand_rate_lag);
    visit("hand_rate_bandwidth", self.hand_rate_bandwidth);
    visit("hand_rate_range", self.hand_rate_range);
    visit("feature_weights", self.feature_weights);
  }
};

bool operator==(const OutcomeParams& a, const OutcomeParams& b);

/// Task features: the name of feature f ∈ [0, params.num_task_features()): position_u,
/// position_v, hand_u, hand_v, area, orientation, liquid, then clearance and hand_rate_u,
/// hand_rate_v when on.
std::string TaskFeatureName(const OutcomeParams& params, int f);

/// The dimension of a per-frame state vector (τ, u, v, θ, √a).
inline constexpr int kStateDimension = 5;
/// The dimension of the per-frame states of outcomes made with `params`: kStateDimension, or
/// 1 + params.num_task_features() for task features.
inline int StateDimension(const OutcomeParams& params) {
  return params.kind == OutcomeKind::kTaskFeatures ? 1 + params.num_task_features()
                                                   : kStateDimension;
}

/// One outcome α. Value type.
struct Outcome {
  /// The smoothed distribution (size params.num_bins(), every entry > 0, sum 1). Empty when
  /// the rollout had no task frame: such an outcome scores confidence 0.
  Eigen::VectorXd distribution;
  /// Per-frame state vectors, one row per task frame (kStateDimension columns).
  Eigen::MatrixXd states;

  bool empty() const { return distribution.size() == 0; }
};

bool operator==(const Outcome& a, const Outcome& b);

/// Task features: the discrete D(α‖ᾱ) split by feature, the sum over the time bins of each
/// feature's block terms α(i) log(α(i) / ᾱ(i)); the entries sum to D. Says which feature makes
/// a candidate far from a remembered success.
/// @throws InputError unless both outcomes are task features of `params` (params.num_bins()).
std::vector<double> CalcDivergenceByFeature(const OutcomeParams& params, const Outcome& alpha,
                                            const Outcome& alpha_bar);

/// The action region over one task, as recorded by the camera: the raw material of an outcome,
/// independent of the rollout (tests and other sources of frames fill it directly). Value type.
struct ActionRegionTrack {
  int image_width = 320;    ///< pixels
  int image_height = 240;   ///< pixels
  std::vector<double> tau;  ///< normalised task time of each frame, in [0, 1]
  std::vector<rendering::ActionRegionState> states;  ///< per frame
  /// Per frame, scenarios::kOccupancyRows × kOccupancyColumns coverages in [0, 1] (row-major,
  /// top first). May be empty for the state-histogram representation.
  std::vector<std::vector<float>> occupancy;
  /// Per frame, the gripper's image point (pixels; NaN when not in view). May be empty
  /// (task features then treat x₃, x₄ as not visible).
  std::vector<Eigen::Vector2d> gripper_px;
  /// Per frame, the fraction of the liquid out of the held object, in [0, 1]. May be empty
  /// (no liquid: x₇ = 0).
  std::vector<double> liquid_out;
  double focal_px = 262.5;  ///< f_x of the camera (the image position unit), > 0
  /// The action region with the object at rest before the grasp (the last settle frame, no
  /// gripper in the scene); used by FeatureReference::kRest when `has_rest` and visible.
  bool has_rest = false;
  rendering::ActionRegionState rest;
  /// The region and the gripper's image point when the hand had arrived at the grasp, before it
  /// closed (the first close frame); FeatureReference::kRest measures x₃, x₄ from there.
  bool has_grasp_start = false;
  rendering::ActionRegionState grasp_start;
  Eigen::Vector2d grasp_start_gripper_px{std::numeric_limits<double>::quiet_NaN(),
                                         std::numeric_limits<double>::quiet_NaN()};
  /// For PositionUnit::kMetric: the camera's principal point (pixels), the gripper's depth z_C
  /// per frame (m) and at the grasp start (NaN when not known).
  Eigen::Vector2d principal_px{159.5, 119.5};
  std::vector<double> gripper_depth_m;
  double grasp_start_gripper_depth_m = std::numeric_limits<double>::quiet_NaN();
  /// The seconds τ spans (the planned task and its hold), for OutcomeParams::hand_rate's lag;
  /// 0 when not known (x₉, x₁₀ are then not visible).
  double span_s = 0;
};

/// The task frames of a rollout (phase task or hold) with τ as in the file comment, and the
/// last settle frame's region as the rest state (when the record has a settle frame). The
/// gripper's image point is the record's X_WE origin projected with the record's camera; the
/// liquid out of the object is 1 − (particles in the source) / (particles), from the record's
/// per-frame fate counts (a stand-in for the liquid's label pixels that leave the region).
/// @throws InputError if the record has no camera, or its per-frame camera data are not one per
///   frame.
ActionRegionTrack ExtractTrack(const scenarios::RolloutRecord& record);

/// The outcome of a track.
/// @throws InputError if the parameters are invalid, the track's arrays differ in length, an
///   occupancy frame has the wrong size (occupancy kind) or τ is outside [0, 1].
Outcome CalcOutcome(const ActionRegionTrack& track, const OutcomeParams& params);

/// CalcOutcome(ExtractTrack(record), params).
Outcome CalcOutcome(const scenarios::RolloutRecord& record, const OutcomeParams& params);

/// The shortest period (s) of the object's oscillation in the task frames of a rollout (e.g.
/// the demonstrated grasp's replay): per world axis, the turning points of the object's
/// position with a hysteresis of `min_excursion` (m); a period is twice the median time
/// between consecutive turning points, over the axes with at least 3 of them. 0 when no axis
/// oscillates.
double CalcMotionPeriod(const scenarios::RolloutRecord& record, double min_excursion = 0.005);

/// The time bins that give at least `samples_per_period` per period over the planned task
/// span T = trajectory + hold: ⌈samples_per_period · T / period⌉, at least `min_bins`, at most
/// 200 (min_bins when period = 0).
int ChooseTimeBins(double period, double span, int samples_per_period = 4, int min_bins = 12);

/// Additive smoothing α_i ← (α_i + ε) / (1 + n ε) of a distribution that sums to 1.
/// @param[in] alpha a distribution (entries ≥ 0, sum 1), dim n.
/// @param[in] epsilon ε > 0.
/// @throws InputError if ε ≤ 0 or not finite, or an entry is negative or not finite.
Eigen::VectorXd SmoothDistribution(const Eigen::Ref<const Eigen::VectorXd>& alpha, double epsilon);

}  // namespace sagat::assessment
