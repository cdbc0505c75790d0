#pragma once
/// @file
/// Fitting DMP policies to one demonstration X_WE(t), and measuring how well they reproduce it.

#include <string>

#include "sagat/common/trajectory.h"
#include "sagat/dmp/dmp_policy.h"

namespace sagat::dmp {

/// Fitting settings. Defaults are given inline.
struct FitOptions {
  /// Number N of basis functions per dimension (the demo needs at least N samples).
  int num_basis = 30;
  /// Standard deviation of each basis function over the spacing of the centres.
  double basis_width = 1.0;
  /// Ridge regularisation λ on the dimensionless weights: (ΦᵀΦ + λ n I) w = Φᵀ f / a.
  double ridge = 1e-9;
  /// Smoothing differentiator: local polynomial of this degree over 2·k + 1 samples.
  int smoothing_half_window = 5;
  int smoothing_degree = 4;
  DmpGains gains;
  /// Rhythmic only: the period (s); 0 estimates it from the demonstration's autocorrelation
  /// (which then needs at least 1.5 periods).
  double period = 0;
  /// Discrete only: the demonstration rests at its start while it stays within these bounds
  /// of its first pose; the policy then waits as long before it moves (DmpPolicySpec::
  /// start_rest). With 0 and 0 only exactly repeated poses count.
  double rest_position_tolerance = 1e-5;  ///< m
  double rest_angle_tolerance = 1e-4;     ///< rad (0.0057°)
  /// Discrete only: stillness shorter than this (s) is not a rest (the first samples of a
  /// motion that starts smoothly stay within the tolerances too).
  double min_rest = 0.1;

  /// True if usable; otherwise says why in *error (nullable).
  bool IsValid(std::string* error) const;
};

/// Fits a discrete pose DMP to `demo` (times are taken relative to its first sample).
///
/// The start and goal are the first and last poses. The rest at the start (start_rest) is the
/// time of the last sample before the demo leaves the rest tolerances around its first pose,
/// 0 if that is shorter than min_rest, and shortened if fewer than num_basis samples would be
/// left to fit. Velocities and accelerations come
/// from the smoothing differentiator (orientation in a local chart q_j ⊗ q_i⁻¹ around each
/// sample, which gives ω and ω̇ at the sample exactly); over the motion after the rest
/// (τ = T − t_r, s = t − t_r) the forcing targets f_p = τ² ÿ − α_z(β_z(g(s) − y) − τ ẏ) and
/// f_o = τ² ω̇ − α_z(β_z Log(q_g(s) ⊗ q̄) − τ ω), with the delayed goals g(s), q_g(s) in
/// closed form, are regressed on the basis by ridge regression. The weights are then changed
/// for the terminal conditions of DmpPolicy with the least change of the reproduced path (its
/// mean square over the motion, plus 1e-3 times that of the quasi-static forcing f/(α_z β_z)
/// to keep the problem well conditioned): the spring's responses to each basis function give
/// the constraint and the path change, and Newton steps, each checked by a CVODE rollout from
/// the demonstrated start to the demonstrated goal, bring the end of that rollout to rest at
/// the goal within 1e-9 m and rad (the position in one step, the orientation in two or three).
/// @param[in] demo the demonstration X_WE(t_i), i = 0 … n−1.
/// @param[in] provenance where the demo came from; its path names the file in errors.
/// @throws InputError naming the file and field if the demo has fewer samples than basis
///   functions (or than the differentiator needs), or the options are invalid.
DmpPolicy FitDiscreteDmp(const PoseTrajectory& demo, const FitOptions& options,
                         const DemoProvenance& provenance = {});

/// Fits a rhythmic pose DMP to a periodic `demo`: anchor = the mean pose over whole periods,
/// τ = period / 2π, targets as for the discrete DMP with a constant goal (the anchor).
/// @throws InputError as FitDiscreteDmp, and if no period can be found or the demo is
///   shorter than one period.
DmpPolicy FitRhythmicDmp(const PoseTrajectory& demo, const FitOptions& options,
                         const DemoProvenance& provenance = {});

/// Reads a demonstration CSV (common/trajectory.h) and fits a policy of `kind`, recording the
/// path and a checksum of the file.
/// @throws InputError naming the file, line and field for a bad file (see ReadTrajectoryCsv).
DmpPolicy FitDmpFromCsv(const std::string& path, DmpKind kind, const FitOptions& options);

/// The provenance of a demonstration file: its path and the checksum of its bytes (the
/// samples are left 0; the fit fills them in).
/// @throws InputError naming the file if it cannot be read.
DemoProvenance ReadDemoProvenance(const std::string& path);

/// The fundamental period (s) of a periodic demonstration, from the autocorrelation of its
/// normalised position and rotation-vector signals.
/// @throws InputError (naming `file` and field 'period') if the demo shows no clear period.
double EstimatePeriod(const PoseTrajectory& demo, const std::string& file = "");

/// How closely a policy reproduces a demonstration, from the demo's start to its goal (anchor)
/// at its own speed; a rhythmic policy is compared after three periods of settling, at the same
/// phase.
struct ReproductionError {
  double position_rms = 0;             ///< m
  double position_max = 0;             ///< m, the largest over the samples
  double path_length = 0;              ///< m, of the demonstration
  double position_rms_percent = 0;     ///< of the path length (0 if the path length is 0)
  double orientation_rms = 0;          ///< rad
  double orientation_max = 0;          ///< rad, the largest over the samples
  double final_position_error = 0;     ///< m, at the last sample
  double final_orientation_error = 0;  ///< rad, at the last sample
  int num_samples = 0;
};

/// @throws InputError if the integration fails.
ReproductionError CalcReproductionError(const DmpPolicy& policy, const PoseTrajectory& demo);

}  // namespace sagat::dmp
