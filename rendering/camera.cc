#include "sagat/rendering/camera.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "sagat/common/error.h"

namespace sagat::rendering {
namespace {

bool AllFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

std::string Str(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

// X_CG: the half turn about x between the optical frame C and the OpenGL camera frame G.
Pose OpticalFromGl() {
  Pose X_CG = Pose::Identity();
  X_CG.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return X_CG;
}

}  // namespace

Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  if (!AllFinite(eye) || !AllFinite(target) || !AllFinite(up)) {
    ThrowInputError(
        "", "look_at",
        "values must be finite: eye " + Str(eye) + ", target " + Str(target) + ", up " + Str(up));
  }
  const Eigen::Vector3d forward = target - eye;
  if (forward.norm() < 1e-9) {
    ThrowInputError("", "look_at", "eye and target coincide at " + Str(eye));
  }
  const Eigen::Vector3d z_C = forward.normalized();
  // x_C is right in the image: perpendicular to the axis and to up; y_C = z_C × x_C is down.
  const Eigen::Vector3d right = z_C.cross(up);
  if (up.norm() < 1e-9 || right.norm() < 1e-6 * up.norm()) {
    ThrowInputError("", "look_at.up",
                    "up " + Str(up) + " is zero or parallel to the viewing direction " + Str(z_C));
  }
  const Eigen::Vector3d x_C = right.normalized();
  const Eigen::Vector3d y_C = z_C.cross(x_C);
  Pose X_WC = Pose::Identity();
  X_WC.linear().col(0) = x_C;
  X_WC.linear().col(1) = y_C;
  X_WC.linear().col(2) = z_C;
  X_WC.translation() = eye;
  return X_WC;
}

Pose DefaultCameraPose() {
  return LookAt(Eigen::Vector3d(-0.55, 0.0, 0.70), Eigen::Vector3d(0.12, 0.0, 0.0));
}

bool Camera::IsValid(std::string* error) const {
  std::ostringstream message;
  auto fail = [&](const char* field, auto value, const char* requirement) {
    if (error != nullptr) {
      std::ostringstream out;
      out << "field '" << field << "': " << value << " " << requirement;
      *error = out.str();
    }
    return false;
  };
  if (!(width > 0)) return fail("width", width, "must be a positive number of pixels");
  if (!(height > 0)) return fail("height", height, "must be a positive number of pixels");
  if (width > 8192) return fail("width", width, "exceeds the 8192-pixel limit");
  if (height > 8192) return fail("height", height, "exceeds the 8192-pixel limit");
  if (!(std::isfinite(fx) && fx > 0)) return fail("fx", fx, "must be a positive focal length");
  if (!(std::isfinite(fy) && fy > 0)) return fail("fy", fy, "must be a positive focal length");
  if (!std::isfinite(cx)) return fail("cx", cx, "must be finite");
  if (!std::isfinite(cy)) return fail("cy", cy, "must be finite");
  if (!(std::isfinite(near) && near > 0)) return fail("near", near, "must be positive");
  if (!(std::isfinite(far) && far > near)) return fail("far", far, "must be finite and > near");
  if (!X_WC.matrix().allFinite()) return fail("pose", "X_WC", "must be finite");
  const Eigen::Matrix3d R = X_WC.linear();
  const double orthonormality = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (orthonormality > 1e-6 || R.determinant() < 0) {
    return fail("pose", orthonormality, "(rotation error) is not a proper rotation");
  }
  return true;
}

void Camera::Validate(const std::string& what) const {
  std::string error;
  if (!IsValid(&error)) throw InputError(what + ": " + error);
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p_C = X_WC.inverse(Eigen::Isometry) * p_W;
  if (!(p_C.z() > 0)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return Eigen::Vector2d(nan, nan);
  }
  return Eigen::Vector2d(fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy);
}

double Camera::CalcDepth(const Eigen::Vector3d& p_W) const {
  return (X_WC.inverse(Eigen::Isometry) * p_W).z();
}

Eigen::Vector3d Camera::Unproject(const Eigen::Vector2d& uv, double depth) const {
  const Eigen::Vector3d p_C((uv.x() - cx) / fx * depth, (uv.y() - cy) / fy * depth, depth);
  return X_WC * p_C;
}

Camera MakeKinectCamera(int width, int height, const Pose& X_WC) {
  SAGAT_THROW_UNLESS(width > 0, width);
  SAGAT_THROW_UNLESS(height > 0, height);
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = 525.0 * width / 640.0;
  camera.fy = 525.0 * height / 480.0;
  camera.cx = (width - 1) / 2.0;
  camera.cy = (height - 1) / 2.0;
  camera.X_WC = X_WC;
  return camera;
}

Pose CalcGlCameraPose(const Pose& X_WC) { return X_WC * OpticalFromGl(); }

Pose CalcOpticalCameraPose(const Pose& X_WG) { return X_WG * OpticalFromGl().inverse(); }

Eigen::Matrix4d CalcGlProjectionMatrix(const Camera& camera) {
  // with p_C = (x, −y_G, −z_G) and w_clip = z_C = −z_G:
  //   x_ndc = 2 (u + 0.5) / W − 1           = (2 fx x_C / z_C + 2 cx + 1) / W − 1
  //   y_ndc = 1 − 2 (v + 0.5) / H           = −(2 fy y_C / z_C + 2 cy + 1) / H + 1
  //   z_ndc = (f + n) / (f − n) − 2 f n / ((f − n) z_C)
  const double W = camera.width;
  const double H = camera.height;
  const double n = camera.near;
  const double f = camera.far;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2 * camera.fx / W;
  P(0, 2) = -((2 * camera.cx + 1) / W - 1);
  P(1, 1) = 2 * camera.fy / H;
  P(1, 2) = (2 * camera.cy + 1) / H - 1;
  P(2, 2) = -(f + n) / (f - n);
  P(2, 3) = -2 * f * n / (f - n);
  P(3, 2) = -1;
  return P;
}

}  // namespace sagat::rendering
