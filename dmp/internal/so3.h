#pragma once
// Quaternion exponential and logarithm and the left Jacobian of SO(3), for the orientation
// part of the DMPs. Rotation vectors are in the world frame: q = Exp(phi) * q_ref rotates
// q_ref by |phi| radians about phi / |phi|, measured in the world frame.

#include <cmath>

#include <Eigen/Geometry>

namespace sagat::dmp::internal {

// Unit quaternion of the rotation vector v (rad). Unit norm to rounding: cos^2 + sin^2.
inline Eigen::Quaterniond ExpRotation(const Eigen::Vector3d& v) {
  const double theta = v.norm();
  const double half = 0.5 * theta;
  // sin(theta/2)/theta, by its series near zero
  const double k = theta < 1e-4 ? 0.5 - theta * theta / 48.0 : std::sin(half) / theta;
  return Eigen::Quaterniond(std::cos(half), k * v.x(), k * v.y(), k * v.z());
}

// Rotation vector of a unit quaternion, without choosing the hemisphere: the angle lies in
// [0, 2π], so that a continuous path q(t) starting near identity gives a continuous vector.
inline Eigen::Vector3d LogRotationUnwrapped(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d u = q.vec();
  const double n = u.norm();
  // 2 atan2(n, w) / n, by its series near zero (w is then close to ±1)
  const double k = n < 1e-8 ? 2.0 / q.w() : 2.0 * std::atan2(n, q.w()) / n;
  return k * u;
}

// Rotation vector of the shortest rotation represented by q (angle in [0, π]).
inline Eigen::Vector3d LogRotation(const Eigen::Quaterniond& q) {
  return q.w() < 0 ? LogRotationUnwrapped(Eigen::Quaterniond(-q.coeffs()))
                   : LogRotationUnwrapped(q);
}

inline Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// J_l(phi)^-1 * w: the rate of the rotation vector phi of q = Exp(phi) q_ref when q turns at
// the world-frame angular velocity w, i.e. phi_dot = J_l^-1(phi) w with
//   J_l^-1(phi) = I − ½[phi]x + (1/θ² − (1 + cos θ)/(2 θ sin θ)) [phi]x², θ = |phi| < 2π.
inline Eigen::Vector3d InverseLeftJacobianTimes(const Eigen::Vector3d& phi,
                                                const Eigen::Vector3d& w) {
  const double theta2 = phi.squaredNorm();
  double c;
  if (theta2 < 0.05 * 0.05) {
    // series: 1/12 + θ²/720 + θ⁴/30240
    c = 1.0 / 12.0 + theta2 / 720.0 + theta2 * theta2 / 30240.0;
  } else {
    const double theta = std::sqrt(theta2);
    c = 1.0 / theta2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  }
  const Eigen::Vector3d pxw = phi.cross(w);
  return w - 0.5 * pxw + c * phi.cross(pxw);
}

// J_l(phi) * v: the world angular velocity of q = Exp(phi) q_ref when phi moves at v:
//   J_l(phi) = I + (1 − cos θ)/θ² [phi]x + (θ − sin θ)/θ³ [phi]x².
inline Eigen::Vector3d LeftJacobianTimes(const Eigen::Vector3d& phi, const Eigen::Vector3d& v) {
  const double theta2 = phi.squaredNorm();
  double a, b;
  if (theta2 < 0.05 * 0.05) {
    a = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
    b = 1.0 / 6.0 - theta2 / 120.0 + theta2 * theta2 / 5040.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = (1.0 - std::cos(theta)) / theta2;
    b = (theta - std::sin(theta)) / (theta2 * theta);
  }
  const Eigen::Vector3d pxv = phi.cross(v);
  return v + a * pxv + b * phi.cross(pxv);
}

}  // namespace sagat::dmp::internal
