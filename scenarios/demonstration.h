#pragma once
/// @file
/// Synthetic kinaesthetic demonstrations. No robot is at hand, so demonstrations are made to
/// look like a person guiding the arm: minimum-jerk segments between waypoints and a small,
/// smooth tremor from a seeded generator. They are synthetic, and the README says so.

#include <cstdint>
#include <string>
#include <vector>

#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"

namespace sagat::scenarios {

/// A waypoint of the hand: reached at time t (s).
struct Waypoint {
  double t = 0;
  Pose X_WE = Pose::Identity();
};

/// Tremor of a human demonstrator: a sum of a few random sinusoids in 4–10 Hz.
struct TremorParams {
  double position = 0.4e-3;          ///< amplitude (m)
  double angle = 0.15 * M_PI / 180;  ///< amplitude (rad)
};

/// Samples minimum-jerk segments through the waypoints at `rate` Hz with tremor (zero at both
/// ends). @throws InputError if waypoint times do not increase.
PoseTrajectory MakeDemonstration(const std::vector<Waypoint>& waypoints, double rate,
                                 const TremorParams& tremor, uint64_t seed);

/// The pour of the paper: lift, approach the target, tilt by `tilt` (rad) about the world x axis
/// towards +y, hold, untilt; from the hand pose X_WE0 (s, m, rad).
std::vector<Waypoint> PourWaypoints(const Pose& X_WE0, double lift = 0.13, double approach_y = 0.14,
                                    double tilt = 110 * M_PI / 180);

/// A shake: lift by `lift` (m) in 0.8 s, pause 0.2 s, then `cycles` full oscillations of
/// ±`amplitude` (m) along the world direction `axis` with period `period` (s), each half-swing a
/// minimum-jerk segment between the extremes (the first and last, from and back to the centre,
/// take a half period each); back at the centre, the hand holds still for 0.5 s. The
/// orientation stays that of X_WE0. With the defaults: 5 cycles of ±5 cm at 2 Hz along y,
/// extremes from 1.25 s to 3.5 s, 4.25 s in all.
/// @throws InputError for a non-positive amplitude, period or cycle count, or a zero axis.
std::vector<Waypoint> ShakeWaypoints(const Pose& X_WE0, double lift = 0.12, double amplitude = 0.05,
                                     double period = 0.5, int cycles = 5,
                                     const Eigen::Vector3d& axis = Eigen::Vector3d::UnitY());

/// A handover: lift 6 cm in 0.7 s, carry the object to the handover pose in 1.5 s and hold
/// still for 0.8 s (3.0 s in all). The hand's goal is X_WE_goal (the object upright at the
/// handover position for the demonstrated grasp).
std::vector<Waypoint> HandoverWaypoints(const Pose& X_WE0, const Pose& X_WE_goal,
                                        double lift = 0.06);

}  // namespace sagat::scenarios
