#pragma once
// Synthetic demonstrations built inside the tests (no data files): minimum-jerk pose motions
// (also from segments, with a rest at the start and a tremor), and a periodic shake.

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"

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

// A waypoint of a segment demonstration: the pose reached at time t (s).
struct Waypoint {
  double t = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

// Hand tremor: one sinusoid per axis at a fixed frequency in 4–10 Hz, of full amplitude
// `position` (m) and `angle` (rad), fading in over 0.3 s from `from` (s) and lasting to the
// last sample.
struct Tremor {
  double position = 0;
  double angle = 0;
  double from = 0;
};

// Minimum-jerk segments between waypoints (position along the line, orientation along the
// geodesic), holding the last waypoint after its time, sampled at `rate` Hz from the first
// waypoint to `end_time` (which may cut the motion off before the last waypoint), plus tremor.
inline PoseTrajectory SegmentDemo(const std::vector<Waypoint>& waypoints, double end_time,
                                  double rate = 100.0, const Tremor& tremor = {}) {
  static constexpr double kFrequency[6] = {4.3, 6.1, 9.2, 5.3, 7.7, 8.6};  // Hz
  static constexpr double kPhase[6] = {0.0, 1.1, 2.3, 0.6, 1.9, 2.8};      // rad
  std::vector<double> t;
  std::vector<Pose> X;
  const double t0 = waypoints.front().t;
  const int n = static_cast<int>(std::round((end_time - t0) * rate)) + 1;
  size_t segment = 0;
  for (int i = 0; i < n; ++i) {
    const double time = i + 1 == n ? end_time : t0 + i / rate;
    while (segment + 2 < waypoints.size() && time > waypoints[segment + 1].t) ++segment;
    const Waypoint& a = waypoints[segment];
    const Waypoint& b = waypoints[segment + 1];
    const double s = MinimumJerk(std::clamp((time - a.t) / (b.t - a.t), 0.0, 1.0));
    Eigen::Vector3d p = a.p + s * (b.p - a.p);
    Eigen::Quaterniond q = a.q.slerp(s, b.q);
    const double envelope = std::clamp((time - tremor.from) / 0.3, 0.0, 1.0);
    if (envelope > 0) {
      Eigen::Vector3d dp, dw;
      for (int axis = 0; axis < 3; ++axis) {
        dp[axis] = std::sin(2 * M_PI * kFrequency[axis] * time + kPhase[axis]);
        dw[axis] = std::sin(2 * M_PI * kFrequency[axis + 3] * time + kPhase[axis + 3]);
      }
      p += envelope * tremor.position * dp;
      dw *= envelope * tremor.angle;
      if (dw.norm() > 0) q = AxisAngle(dw.norm(), dw) * q;
    }
    t.push_back(time);
    X.push_back(MakePose(p, q));
  }
  return PoseTrajectory(t, X);
}

// A pour made of segments after a rest of `rest` s at the start (none if 0): lift 13 cm, move
// 14 cm, tilt 110° about x, hold, tilt back to 20° (the goal), still from rest + 3.6 s on.
inline std::vector<Waypoint> SegmentPourWaypoints(double rest) {
  const Eigen::Quaterniond q_tilt = AxisAngle(-110 * M_PI / 180, Eigen::Vector3d::UnitX()) * kQ0;
  const Eigen::Quaterniond q_goal = AxisAngle(-20 * M_PI / 180, Eigen::Vector3d::UnitX()) * kQ0;
  const Eigen::Vector3d p_lift = kP0 + Eigen::Vector3d(0, 0, 0.13);
  const Eigen::Vector3d p_over = kP0 + Eigen::Vector3d(0, 0.14, 0.14);
  std::vector<Waypoint> w = {{0.0, kP0, kQ0}};
  if (rest > 0) w.push_back({rest, kP0, kQ0});
  w.push_back({rest + 0.8, p_lift, kQ0});
  w.push_back({rest + 1.6, p_over, kQ0});
  w.push_back({rest + 2.4, p_over, q_tilt});
  w.push_back({rest + 3.0, p_over, q_tilt});
  w.push_back({rest + 3.6, p_over, q_goal});
  return w;
}

inline double PositionError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

inline double AngleError(const Pose& a, const Pose& b) {
  return AngleBetween(Eigen::Quaterniond(a.rotation()), Eigen::Quaterniond(b.rotation()));
}

}  // namespace sagat::dmp::testing
