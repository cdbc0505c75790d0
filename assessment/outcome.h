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

#include "rendering/camera.h"
#include "rendering/segmentation.h"
#include "scenarios/rollout.h"

namespace sagat::assessment {

enum class OutcomeKind {
  kOccupancy,       ///< time bins × pooled image cells
  kStateHistogram,  ///< time bins × (u, v, orientation, area histograms + not visible)
};
/// "occupancy" or "state_histogram".
const char* OutcomeKindName(OutcomeKind kind);
/// @throws InputError for any other name (naming `what`).
OutcomeKind ParseOutcomeKind(const std::string& name, const std::string& what = "kind");

/// How a rollout becomes a distribution. Value type, stored in the library.
struct OutcomeParams {
  OutcomeKind kind = OutcomeKind::kStateHistogram;
  int time_bins = 8;          ///< > 0
  int occupancy_rows = 6;     ///< pooled grid; divides kOccupancyRows (12)
  int occupancy_columns = 8;  ///< pooled grid; divides kOccupancyColumns (16)
  int u_bins = 8;             ///< centroid u histogram over [0, width), > 0
  int v_bins = 8;             ///< centroid v histogram over [0, height), > 0
  int orientation_bins = 8;   ///< over [−π/2, π/2], > 0
  int area_bins = 8;          ///< √area_fraction over [0, √max_area_fraction], > 0
  double max_area_fraction = 0.1;  ///< in (0, 1]; larger areas go in the last bin
  double epsilon = 1e-3;      ///< additive smoothing ε, > 0 and finite

  /// True when every field is usable; else false and a message naming the first bad field.
  /// Nullable: error.
  bool IsValid(std::string* error) const;
  /// @throws InputError "WHAT: field 'F': ..." for the first bad field.
  void Validate(const std::string& what = "outcome parameters") const;
  /// The number of bins n of a distribution made with these parameters.
  int num_bins() const;
};

bool operator==(const OutcomeParams& a, const OutcomeParams& b);

/// The dimension of a per-frame state vector (τ, u, v, θ, √a).
inline constexpr int kStateDimension = 5;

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

/// The action region over one task, as recorded by the camera: the raw material of an outcome,
/// independent of the rollout (tests and other sources of frames fill it directly). Value type.
struct ActionRegionTrack {
  int image_width = 320;   ///< pixels
  int image_height = 240;  ///< pixels
  std::vector<double> tau;  ///< normalised task time of each frame, in [0, 1]
  std::vector<rendering::ActionRegionState> states;  ///< per frame
  /// Per frame, scenarios::kOccupancyRows × kOccupancyColumns coverages in [0, 1] (row-major,
  /// top first). May be empty for the state-histogram representation.
  std::vector<std::vector<float>> occupancy;
};

/// The task frames of a rollout (phase task or hold) with τ as in the file comment.
/// @throws InputError if the record has no camera, or its per-frame camera data are not one per
///   frame.
ActionRegionTrack ExtractTrack(const scenarios::RolloutRecord& record);

/// The outcome of a track.
/// @throws InputError if the parameters are invalid, the track's arrays differ in length, an
///   occupancy frame has the wrong size (occupancy kind) or τ is outside [0, 1].
Outcome CalcOutcome(const ActionRegionTrack& track, const OutcomeParams& params);

/// CalcOutcome(ExtractTrack(record), params).
Outcome CalcOutcome(const scenarios::RolloutRecord& record, const OutcomeParams& params);

/// Additive smoothing α_i ← (α_i + ε) / (1 + n ε) of a distribution that sums to 1.
/// @param[in] alpha a distribution (entries ≥ 0, sum 1), dim n.
/// @param[in] epsilon ε > 0.
/// @throws InputError if ε ≤ 0 or not finite, or an entry is negative or not finite.
Eigen::VectorXd SmoothDistribution(const Eigen::Ref<const Eigen::VectorXd>& alpha,
                                   double epsilon);

}  // namespace sagat::assessment
