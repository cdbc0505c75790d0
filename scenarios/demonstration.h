#pragma once
/// @file
/// Synthetic kinaesthetic demonstrations. No robot is at hand, so demonstrations are made to
/// look like a person guiding the arm: minimum-jerk segments between waypoints and a small,
/// smooth tremor from a seeded generator. They are synthetic, and the README says so.

#include <cstdint>
#include <string>
#include <vector>

#include "common/pose.h"
#include "common/trajectory.h"

namespace sagat::scenarios {

/// A waypoint of the hand: reached at time t (s).
struct Waypoint {
  double t = 0;
  Pose X_WE = Pose::Identity();
};

/// Tremor of a human demonstrator: a sum of a few random sinusoids in 4–10 Hz.
struct TremorParams {
  double position = 0.4e-3;   ///< amplitude (m)
  double angle = 0.15 * M_PI / 180;  ///< amplitude (rad)
};

/// Samples minimum-jerk segments through the waypoints at `rate` Hz with tremor (zero at both
/// ends). @throws InputError if waypoint times do not increase.
PoseTrajectory MakeDemonstration(const std::vector<Waypoint>& waypoints, double rate,
                                 const TremorParams& tremor, uint64_t seed);

/// The pour of the paper: lift, approach the target, tilt by `tilt` (rad) about the world x axis
/// towards +y, hold, untilt; from the hand pose X_WE0 (s, m, rad).
std::vector<Waypoint> PourWaypoints(const Pose& X_WE0, double lift = 0.13,
                                    double approach_y = 0.14, double tilt = 110 * M_PI / 180);

}  // namespace sagat::scenarios
