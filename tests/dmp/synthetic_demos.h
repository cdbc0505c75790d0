#pragma once
// Synthetic demonstrations built inside the tests (no data files): minimum-jerk pose motions
// and a periodic shake.

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "common/pose.h"
#include "common/trajectory.h"

namespace sagat::dmp::testing {

// Minimum-jerk profile s(u) on [0, 1]: 10u³ − 15u⁴ + 6u⁵.
inline double MinimumJerk(double u) { return u * u * u * (10 - 15 * u + 6 * u * u); }

// (4u(1 − u))³: a bump from 0 to 1 and back, at rest (zero velocity and acceleration) at both
// ends, as a demonstration that starts and stops still.
inline double Bump(double u) { return std::pow(4 * u * (1 - u), 3); }

inline Eigen::Quaterniond AxisAngle(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

inline const Eigen::Vector3d kP0(0.4, -0.1, 0.2);
inline const Eigen::Quaterniond kQ0 = AxisAngle(0.3, Eigen::Vector3d(0.2, 1.0, 0.4));

// A pour: move 25 cm with a 15 cm lift, yaw 0.5 rad, tilt 1.2 rad and back (goal ≠ start).
inline PoseTrajectory PourDemo(double duration = 4.0, double rate = 100.0) {
  std::vector<double> t;
  std::vector<Pose> X;
  const int n = static_cast<int>(std::round(duration * rate)) + 1;
  for (int i = 0; i < n; ++i) {
    const double time = duration * i / (n - 1);
    const double u = time / duration;
    const Eigen::Vector3d p = kP0 + Eigen::Vector3d(0.2, 0.1, 0.1) * MinimumJerk(u) +
                              Eigen::Vector3d(0, 0, 0.15) * Bump(u);
    const Eigen::Quaterniond q = AxisAngle(0.5 * MinimumJerk(u), Eigen::Vector3d::UnitZ()) *
                                 AxisAngle(1.2 * Bump(u), Eigen::Vector3d::UnitX()) * kQ0;
    t.push_back(time);
    X.push_back(MakePose(p, q));
  }
  return PoseTrajectory(t, X);
}

// Lift, tilt and return: the goal equals the start.
inline PoseTrajectory LiftTiltReturnDemo(double duration = 3.0, double rate = 100.0) {
  std::vector<double> t;
  std::vector<Pose> X;
  const int n = static_cast<int>(std::round(duration * rate)) + 1;
  for (int i = 0; i < n; ++i) {
    const double time = duration * i / (n - 1);
    const double u = time / duration;
    const Eigen::Vector3d p = kP0 + Eigen::Vector3d(0.05, 0.0, 0.2) * Bump(u);
    const Eigen::Quaterniond q = AxisAngle(0.9 * Bump(u), Eigen::Vector3d(1, 0.3, 0)) * kQ0;
    t.push_back(time);
    X.push_back(MakePose(p, q));
  }
  return PoseTrajectory(t, X);
}

inline const Eigen::Vector3d kShakeCentre(0.5, 0.0, 0.3);
inline const Eigen::Quaterniond kShakeQ = AxisAngle(0.4, Eigen::Vector3d(0, 1, 0));

// The periodic shake pose at time t for a period P.
inline Pose ShakePose(double t, double period) {
  const double w = 2 * M_PI / period;
  const Eigen::Vector3d p =
      kShakeCentre +
      Eigen::Vector3d(0.06 * std::sin(w * t), 0.02 * std::sin(2 * w * t), 0.03 * std::cos(w * t));
  const Eigen::Vector3d r(0.35 * std::sin(w * t), 0.1 * std::cos(w * t),
                          0.05 * std::sin(2 * w * t));
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(Eigen::AngleAxisd(r.norm(), r.normalized())) * kShakeQ;
  return MakePose(p, q);
}

// Six periods of a shake with period 0.5 s sampled at 200 Hz.
inline PoseTrajectory ShakeDemo(double period = 0.5, int periods = 6, double rate = 200.0) {
  std::vector<double> t;
  std::vector<Pose> X;
  const int n = static_cast<int>(std::round(period * periods * rate)) + 1;
  for (int i = 0; i < n; ++i) {
    const double time = i / rate;
    t.push_back(time);
    X.push_back(ShakePose(time, period));
  }
  return PoseTrajectory(t, X);
}

inline double PositionError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

inline double AngleError(const Pose& a, const Pose& b) {
  return AngleBetween(Eigen::Quaterniond(a.rotation()), Eigen::Quaterniond(b.rotation()));
}

}  // namespace sagat::dmp::testing
