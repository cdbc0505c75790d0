#pragma once
/// @file
/// Poses and frame conventions. Frames follow the monogram notation: X_WO is the pose of frame
/// O (object) measured in W (world); X_OG the grasp in the object frame; X_WE the end effector.
/// Files and command lines write a pose in ROS order: x y z qx qy qz qw (metres, unit
/// quaternion). Eigen's Quaternion(w, x, y, z) constructor is never called directly outside
/// this file: use QuaternionFromXyzw().

#include <string>

#include <Eigen/Geometry>

namespace sagat {

using Pose = Eigen::Isometry3d;
using Vector7d = Eigen::Matrix<double, 7, 1>;

/// Largest |‖q‖ − 1| accepted from input before a quaternion is called malformed; inputs within
/// it are normalised.
inline constexpr double kQuaternionNormTolerance = 1e-3;

/// Quaternion from components in ROS order (x, y, z, w). Not normalised.
Eigen::Quaterniond QuaternionFromXyzw(double qx, double qy, double qz, double qw);

/// Pose from a translation and a unit quaternion.
Pose MakePose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q);

/// Pose from [x y z qx qy qz qw].
/// @throws InputError naming `what` if a value is not finite or ‖q‖ is off by more than
///   kQuaternionNormTolerance.
Pose PoseFromXyzQxyzw(const Vector7d& v, const std::string& what = "pose");

/// [x y z qx qy qz qw] of a pose, with qw ≥ 0.
Vector7d PoseToXyzQxyzw(const Pose& X);

/// Parses "x y z qx qy qz qw" (spaces or commas) as a pose.
/// @throws InputError naming `what` on a wrong count, a non-number, NaN or a bad quaternion.
Pose ParsePose(const std::string& text, const std::string& what = "pose");

/// Geodesic angle between two rotations, in [0, π] (radians).
double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

/// Interpolates two poses: linear in position, slerp in rotation; s in [0, 1].
Pose Interpolate(const Pose& a, const Pose& b, double s);

/// Checks a quaternion read from input and returns it normalised.
/// @throws InputError naming `what` if not finite or ‖q‖ is off by more than the tolerance.
Eigen::Quaterniond CheckedUnitQuaternion(const Eigen::Quaterniond& q, const std::string& what);

}  // namespace sagat
