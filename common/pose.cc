#include "sagat/common/pose.h"

#include <cmath>
#include <sstream>

#include "sagat/common/error.h"

namespace sagat {

Eigen::Quaterniond QuaternionFromXyzw(double qx, double qy, double qz, double qw) {
  return Eigen::Quaterniond(qw, qx, qy, qz);
}

Pose MakePose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Pose X = Pose::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}

Eigen::Quaterniond CheckedUnitQuaternion(const Eigen::Quaterniond& q, const std::string& what) {
  const Eigen::Vector4d c = q.coeffs();
  if (!c.allFinite()) {
    std::ostringstream s;
    s << "quaternion [" << c.transpose() << "] (qx qy qz qw) is not finite";
    ThrowInputError("", what, s.str());
  }
  const double norm = c.norm();
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
    std::ostringstream s;
    s << "quaternion [" << c.transpose() << "] (qx qy qz qw) has norm " << norm
      << ", expected 1 within " << kQuaternionNormTolerance;
    ThrowInputError("", what, s.str());
  }
  return q.normalized();
}

Pose PoseFromXyzQxyzw(const Vector7d& v, const std::string& what) {
  if (!v.head<3>().allFinite()) {
    std::ostringstream s;
    s << "position [" << v.head<3>().transpose() << "] is not finite";
    ThrowInputError("", what, s.str());
  }
  const Eigen::Quaterniond q =
      CheckedUnitQuaternion(QuaternionFromXyzw(v[3], v[4], v[5], v[6]), what);
  return MakePose(v.head<3>(), q);
}

Vector7d PoseToXyzQxyzw(const Pose& X) {
  Eigen::Quaterniond q(X.rotation());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  Vector7d v;
  v << X.translation(), q.x(), q.y(), q.z(), q.w();
  return v;
}

Pose ParsePose(const std::string& text, const std::string& what) {
  std::string normalised = text;
  for (char& c : normalised) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(normalised);
  Vector7d v;
  int count = 0;
  std::string token;
  while (in >> token) {
    if (count == 7)
      ThrowInputError("", what,
                      "expected 7 numbers (x y z qx qy qz qw), got more in '" + text + "'");
    try {
      size_t used = 0;
      v[count] = std::stod(token, &used);
      if (used != token.size()) throw std::invalid_argument(token);
    } catch (const std::exception&) {
      ThrowInputError("", what, "'" + token + "' is not a number in '" + text + "'");
    }
    ++count;
  }
  if (count != 7) {
    ThrowInputError("", what,
                    "expected 7 numbers (x y z qx qy qz qw), got " + std::to_string(count) +
                        " in '" + text + "'");
  }
  return PoseFromXyzQxyzw(v, what);
}

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.normalized().angularDistance(b.normalized());
}

Pose Interpolate(const Pose& a, const Pose& b, double s) {
  const Eigen::Quaterniond qa(a.rotation());
  const Eigen::Quaterniond qb(b.rotation());
  return MakePose((1.0 - s) * a.translation() + s * b.translation(), qa.slerp(s, qb));
}

}  // namespace sagat
