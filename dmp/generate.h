#pragma once
/// @file
/// Rolling a DMP policy out into an end-effector trajectory X_WE(t), integrated with SUNDIALS
/// CVODE (error-controlled, dense output) or with fixed-step RK4 (the reference).

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"
#include "sagat/dmp/dmp_policy.h"

namespace sagat::dmp {

enum class Integrator {
  kCvode,  ///< CVODE, Adams–Moulton (orders 1–12) with fixed-point iteration, error-controlled
  kRk4,    ///< classical Runge–Kutta 4 at a fixed step (reference)
};

/// A goal (discrete) or anchor (rhythmic) that takes effect at `time` during execution; the
/// goal filter then moves the effective goal smoothly towards it.
struct GoalChange {
  double time = 0;               ///< s from the start, in (0, duration)
  Pose X_WG = Pose::Identity();  ///< the new goal pose in the world frame W
};

/// The most output samples (duration × rate) one rollout generates.
inline constexpr double kMaxTrajectorySamples = 1e7;

/// How to roll a policy out. Defaults are given inline.
struct GenerateOptions {
  /// Discrete: the duration T (s) of the run, the demonstrated rest at the start (scaled by
  /// T over the demonstration's duration) included; 0 means the demonstration's duration.
  /// Rhythmic: the length of the run (s); 0 means the demonstration's duration.
  double duration = 0;
  /// Output rate (Hz): samples at t_k = k / rate for k = 0 … ⌊duration·rate⌋, plus the end
  /// time if it does not fall on that grid. Ignored when output_times is not empty.
  double rate = 240;
  /// Explicit output times (s, strictly increasing, first ≥ 0); overrides rate if not empty.
  std::vector<double> output_times;
  /// Rhythmic: frequency scale (1 = the demonstrated frequency). Must be 1 for discrete.
  double frequency_scale = 1.0;
  /// Forcing amplitude scale r* (1 = the demonstrated amplitude). Rhythmic: r is filtered
  /// from 0 towards r*, so the oscillation grows smoothly from rest.
  double amplitude_scale = 1.0;
  /// Goal changes during execution, strictly increasing in time.
  std::vector<GoalChange> goal_changes;
  Integrator integrator = Integrator::kCvode;
  double rtol = 1e-7;  ///< CVODE relative tolerance (global error ~1e-8 m, ~3e-8 rad over 4 s)
  double atol = 1e-9;  ///< CVODE absolute tolerance (m, rad)
  long max_num_steps = 100000;  ///< CVODE step limit per output interval
  int max_order =
      5;  ///< CVODE Adams order limit (1–12; 0: CVODE default 12); 5 is cheaper per step
  double rk4_max_step = 1e-3;  ///< RK4 largest step (s); each output interval is split evenly

  /// True if the options can be used; otherwise says why in *error (nullable).
  bool IsValid(std::string* error) const;
};

/// Outcome of one rollout (tier 3: an integrator failure is a status, not an exception).
enum class GenerateStatus { kOk, kIntegratorFailed };

/// A generated motion. The trajectory is X_WE(t) sampled at the output times; the parallel
/// vectors hold the integrated unit quaternion and the world-frame velocities at each time.
struct DmpRollout {
  GenerateStatus status = GenerateStatus::kOk;
  std::string message;  ///< why it failed ("" if ok)
  PoseTrajectory trajectory;
  std::vector<Eigen::Quaterniond> q_WE;  ///< orientation as integrated (unit by construction)
  std::vector<Eigen::Vector3d> v_WE;     ///< linear velocity of E in W (m/s)
  std::vector<Eigen::Vector3d> w_WE;     ///< angular velocity of E in W (rad/s)
  /// What was actually used.
  Pose X_WE_start = Pose::Identity();
  Pose X_WG = Pose::Identity();  ///< the goal (anchor) in force at the start
  double tau = 0;         ///< s, of the motion after the rest (rhythmic: s per radian of phase)
  double start_rest = 0;  ///< s at rest at the start before the motion (discrete)
  double duration = 0;    ///< s
  Integrator integrator = Integrator::kCvode;
  long num_steps = 0;          ///< internal integration steps
  long num_rhs_evals = 0;      ///< right-hand-side evaluations
  int num_chart_switches = 0;  ///< re-anchorings of the orientation chart

  bool ok() const { return status == GenerateStatus::kOk; }
};

/// Rolls `policy` out from X_WE_start towards the goal (anchor) X_WG.
///
/// The system starts at rest at X_WE_start; a discrete policy stays there for its demonstrated
/// rest (DmpPolicySpec::start_rest, scaled with the duration) before it moves. Deterministic: the
/// same inputs give bit-identical output. Thread-safe: every call owns its integrator and its
/// SUNContext; the policy is only read.
/// @param[in] policy the fitted DMP.
/// @param[in] X_WE_start start pose of the end effector E in the world W.
/// @param[in] X_WG goal pose (discrete) or anchor pose (rhythmic) in W.
/// @param[in] options see GenerateOptions.
/// @throws InputError if the options are invalid (GenerateOptions::IsValid).
DmpRollout GenerateRollout(const DmpPolicy& policy, const Pose& X_WE_start, const Pose& X_WG,
                           const GenerateOptions& options);

/// Convenience for the rollout: X_WE(t) on [0, τ] at `rate` Hz with CVODE and the default
/// options otherwise.
/// @param[in] tau duration (s); 0 means the demonstration's.
/// @param[in] rate output rate (Hz), e.g. the physics rate 240.
/// @param[out] error if not null, receives why the integration failed, or "" (Nullable).
/// @throws InputError on invalid arguments.
/// @return the trajectory, or an empty one if the integration failed.
PoseTrajectory GeneratePoseTrajectory(const DmpPolicy& policy, const Pose& X_WE_start,
                                      const Pose& X_WG, double tau, double rate,
                                      std::string* error = nullptr);

/// The output times GenerateRollout uses for a duration and rate (see GenerateOptions::rate).
std::vector<double> OutputTimes(double duration, double rate);

}  // namespace sagat::dmp
