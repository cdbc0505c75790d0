#include "sagat/scenarios/demonstration.h"

#include <cmath>
#include <random>

#include "sagat/common/error.h"
#include "sagat/common/rng.h"

namespace sagat::scenarios {

PoseTrajectory MakeDemonstration(const std::vector<Waypoint>& waypoints, double rate,
                                 const TremorParams& tremor, uint64_t seed) {
  if (waypoints.size() < 2) ThrowInputError("", "waypoints", "need at least 2");
  for (size_t i = 1; i < waypoints.size(); ++i) {
    if (!(waypoints[i].t > waypoints[i - 1].t))
      ThrowInputError("", "waypoints", "times must increase");
  }
  if (!(rate > 0)) ThrowInputError("", "rate", "must be positive");
  // tremor: three sinusoids per axis with random phases and frequencies
  std::mt19937_64 rng = MakeGenerator(seed, 7);
  std::uniform_real_distribution<double> frequency(4.0, 10.0), phase(0, 2 * M_PI);
  double f[6][3], ph[6][3];
  for (int a = 0; a < 6; ++a) {
    for (int k = 0; k < 3; ++k) {
      f[a][k] = frequency(rng);
      ph[a][k] = phase(rng);
    }
  }
  const double t0 = waypoints.front().t, t1 = waypoints.back().t;
  const int n = static_cast<int>(std::floor((t1 - t0) * rate + 1e-9)) + 1;
  std::vector<double> times;
  std::vector<Pose> poses;
  size_t segment = 0;
  for (int i = 0; i < n; ++i) {
    const double t = i == n - 1 ? t1 : t0 + i / rate;
    while (segment + 2 < waypoints.size() && t > waypoints[segment + 1].t) ++segment;
    const Waypoint& a = waypoints[segment];
    const Waypoint& b = waypoints[segment + 1];
    double s = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
    s = s * s * s * (10 - 15 * s + 6 * s * s);
    Pose X = Interpolate(a.X_WE, b.X_WE, s);
    // tremor fades in and out over the first and last 0.3 s
    const double envelope = std::min({1.0, (t - t0) / 0.3, (t1 - t) / 0.3});
    Eigen::Vector3d dp, dw;
    for (int axis = 0; axis < 3; ++axis) {
      double sp = 0, sw = 0;
      for (int k = 0; k < 3; ++k) {
        sp += std::sin(2 * M_PI * f[axis][k] * t + ph[axis][k]) / 3;
        sw += std::sin(2 * M_PI * f[axis + 3][k] * t + ph[axis + 3][k]) / 3;
      }
      dp[axis] = tremor.position * envelope * sp;
      dw[axis] = tremor.angle * envelope * sw;
    }
    X.translation() += dp;
    if (dw.norm() > 0)
      X.linear() = Eigen::AngleAxisd(dw.norm(), dw.normalized()).toRotationMatrix() * X.linear();
    times.push_back(t);
    poses.push_back(X);
  }
  return PoseTrajectory(std::move(times), std::move(poses));
}

std::vector<Waypoint> PourWaypoints(const Pose& X_WE0, double lift, double approach_y,
                                    double tilt) {
  auto shifted = [&](double dy, double dz, double angle) {
    Pose X = X_WE0;
    X.translation() += Eigen::Vector3d(0, dy, dz);
    X.linear() =
        Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitX()).toRotationMatrix() * X_WE0.linear();
    return X;
  };
  return {
      {0.0, X_WE0},
      {0.8, shifted(0, lift, 0)},
      {1.6, shifted(approach_y, lift + 0.01, 0)},
      {2.4, shifted(approach_y, lift + 0.01, tilt)},
      {3.0, shifted(approach_y, lift + 0.01, tilt)},
      {3.6, shifted(approach_y, lift + 0.01, 0)},
      {4.0, shifted(approach_y, lift + 0.01, 0)},
  };
}

std::vector<Waypoint> ShakeWaypoints(const Pose& X_WE0, double lift, double amplitude,
                                     double period, int cycles, const Eigen::Vector3d& axis) {
  if (!(amplitude > 0)) ThrowInputError("", "amplitude", "must be positive");
  if (!(period > 0)) ThrowInputError("", "period", "must be positive");
  if (cycles < 1) ThrowInputError("", "cycles", "must be at least 1");
  if (!(axis.norm() > 1e-9)) ThrowInputError("", "axis", "must not be zero");
  const Eigen::Vector3d u = axis.normalized();
  auto at = [&](double offset) {
    Pose X = X_WE0;
    X.translation() += Eigen::Vector3d(0, 0, lift) + offset * u;
    return X;
  };
  // lift and pause
  std::vector<Waypoint> w = {{0.0, X_WE0}, {0.8, at(0)}, {1.0, at(0)}};
  // alternate extremes every half period, then back to the centre and hold
  double t = 1.0;
  for (int k = 1; k <= 2 * cycles; ++k) {
    t += 0.5 * period;
    w.push_back({t, at(k % 2 == 1 ? amplitude : -amplitude)});
  }
  w.push_back({t + 0.5 * period, at(0)});
  w.push_back({t + 0.5 * period + 0.5, at(0)});
  return w;
}

std::vector<Waypoint> HandoverWaypoints(const Pose& X_WE0, const Pose& X_WE_goal, double lift) {
  Pose lifted = X_WE0;
  lifted.translation().z() += lift;
  return {{0.0, X_WE0}, {0.7, lifted}, {2.2, X_WE_goal}, {3.0, X_WE_goal}};
}

}  // namespace sagat::scenarios
