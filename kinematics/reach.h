#pragma once
/// @file
/// Whether an arm can follow a hand path X_WE(t) within its joint limits, continuously from one
/// sample to the next, solved with orocos KDL.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/kinematics/arm.h"

namespace sagat::kinematics {

/// How a path is solved and what counts as following it.
struct ReachOptions {
  /// m: a solution counts when its hand is this close to the asked position (0.1 mm).
  double position_tolerance = 1e-4;
  /// rad: ... and its hand's rotation this close to the asked one (0.01°).
  double orientation_tolerance = 1.7453292519943295e-4;
  /// rad/s: continuity. Between consecutive samples tₖ₋₁, tₖ no joint may move more than
  /// max_joint_speed · (tₖ − tₖ₋₁): 0.05 rad per sample at the 240 Hz control rate. A step
  /// that needs more is halved (the pose interpolated: linear, slerp), up to max_subdivisions
  /// times, each part bound the same way by its own duration; if the smallest part still needs
  /// more, following the path would take a jump (a change of branch) or unbounded speed (a
  /// singularity) and the path is not followed. The default is about 4.6 times the Panda's
  /// fastest joint (2.61 rad/s): this bounds continuity, it does not check speed limits.
  double max_joint_speed = 12.0;
  int max_subdivisions = 6;  ///< see max_joint_speed (0..16)
  int max_iterations = 100;  ///< per solve, for each KDL solver
  /// Iterations of the limited solver from each seed of the first sample (and of both solvers
  /// from each seed when diagnosing a failure): seeds that converge at all mostly do so within
  /// a few, and the seeds that do not cost the most.
  int seed_iterations = 30;
  /// Seeds of the first sample beyond the structured ones, tried when those give fewer than
  /// max_starts distinct solutions: points 1..N of a Halton sequence over the joint box.
  int quasi_random_seeds = 16;
  /// Distinct solutions of the first sample tried as start postures, the most comfortable
  /// first; the path is reachable if it can be followed from any of them.
  int max_starts = 3;

  /// True if every value is finite and in range; otherwise says why in *error (nullable).
  bool IsValid(std::string* error) const;
};

/// Why a path cannot be followed.
enum class ReachStatus {
  kReachable,     ///< every sample solved within the limits, continuously
  kJointLimit,    ///< a pose has a solution only with a joint past its limit
  kOutOfReach,    ///< a pose has no solution even ignoring the limits
  kDiscontinuous  ///< a pose is solvable, but only by moving faster than max_joint_speed
};

/// "reachable", "joint_limit", "out_of_reach" or "discontinuous".
const char* ReachStatusName(ReachStatus status);

/// What CheckPathReachable found. For an unreachable path the failure fields describe the
/// first sample (or sub-step) that failed, from the start posture that got furthest.
struct ReachResult {
  bool reachable = false;  ///< status == kReachable
  ReachStatus status = ReachStatus::kOutOfReach;
  /// s: time of the first pose that could not be followed (interpolated for a sub-step);
  /// NaN if reachable.
  double first_failure_time = std::numeric_limits<double>::quiet_NaN();
  int failure_sample = -1;  ///< index of the sample being reached at the failure; -1 if reachable
  /// The failing joint (0-based) and its name: past its limit (kJointLimit) or the one that
  /// would move fastest (kDiscontinuous); -1 and "" otherwise.
  int joint = -1;
  std::string joint_name;
  /// rad: kJointLimit, the joint's position in the solution that ignores the limits, and the
  /// limit it passes; kDiscontinuous, the joint's step and the largest step allowed.
  double joint_value = 0;
  double joint_bound = 0;
  /// m and rad: kOutOfReach, the smallest residual found from any seed.
  double position_error = 0;
  double orientation_error = 0;
  /// "reachable", or e.g. "unreachable at t = 1.904 s: panda_joint7 past its limit
  /// (2.8975 rad > 2.8973)", "unreachable at t = 0.000 s: out of reach (the closest hand
  /// found is 667.4 mm and 7.37 deg from the pose)".
  std::string message;
  /// rad (num_joints × samples): the joint path, one column per sample. For an unreachable
  /// path, the columns solved before the failure (failure_sample columns, 0 if the first
  /// sample failed).
  Eigen::MatrixXd q;
  int starts_found = 0;       ///< distinct first-sample solutions within the limits
  int starts_tried = 0;       ///< how many of them were followed
  double max_speed_used = 0;  ///< rad/s: the fastest joint step taken (|Δq| over its duration)
};

/// Whether the arm can follow the hand path X_WE(tₖ) within its joint limits, continuously.
///
/// The first sample is solved with KDL's joint-limited Newton–Raphson solver
/// (ChainIkSolverPos_NR_JL) from a fixed list of seeds: the home posture, the middle of the
/// limits and the home posture with each joint moved by ± a quarter of its range, then, if
/// these gave fewer than max_starts distinct solutions, quasi_random_seeds Halton points over
/// the joint box (and, if none converged, KDL's Levenberg–Marquardt solver from the same
/// seeds). The distinct solutions within the limits are ranked by Liégeois's joint-range
/// criterion (1977),
///
///     c(q) = Σᵢ ((qᵢ − q̄ᵢ) / (upperᵢ − lowerᵢ))²,   q̄ = (lower + upper) / 2,
///
/// smallest first (the posture with the most room), and up to max_starts of them are followed.
/// Every later sample is solved from the previous sample's solution with the same limited
/// solver (steps by the Givens pseudo-inverse, ChainIkSolverVel_pinv_givens; joints stalled at
/// a limit are locked and the rest solved by weighted least squares, ChainIkSolverVel_wdls),
/// falling back to the Levenberg–Marquardt solver (ChainIkSolverPos_LMA), whose solution
/// counts only inside the limits. A solution counts within the tolerances and max_joint_speed (see
/// ReachOptions). Deterministic: no randomness, and the same inputs give bit-identical results.
///
/// When a sample fails, the reason comes from solving it without limits from the previous
/// posture: a solution with joints outside their range names the joint furthest out
/// (kJointLimit); one inside the range names the joint that would jump (kDiscontinuous). If
/// that solve fails, the seeds decide: solutions only outside the limits give kJointLimit,
/// none at all kOutOfReach (with the smallest residual).
///
/// Cost: about 10 µs a sample along a path, plus a few ms for the first sample's seeds.
/// Thread-safe: each call builds its own solvers; `arm` is only read.
///
/// @param[in] arm the arm and its base pose X_WB.
/// @param[in] times sample times (s), finite and strictly increasing (at least one).
/// @param[in] X_WE the hand pose at each time, in the world (same size as times).
/// @param[in] options solver settings and what counts as following the path.
/// @throws InputError if the sizes differ, there are no samples, a time or pose is not finite,
///   times do not increase, or options are invalid.
ReachResult CheckPathReachable(const ArmModel& arm, const std::vector<double>& times,
                               const std::vector<Pose>& X_WE, const ReachOptions& options = {});

/// One pose: CheckPathReachable with the single sample t = 0; on success q has one column.
ReachResult CheckPoseReachable(const ArmModel& arm, const Pose& X_WE,
                               const ReachOptions& options = {});

}  // namespace sagat::kinematics
