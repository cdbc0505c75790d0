#pragma once
/// @file
/// The pinhole camera: intrinsics, pose of the optical frame, and its conversion to the OpenGL
/// camera convention.
///
/// Frames. C is the *optical* frame (ROS/OpenCV convention): origin at the centre of projection,
/// z_C forward along the optical axis, x_C right and y_C down in the image. G is the *OpenGL*
/// camera frame: same origin, x_G right, y_G up, z_G backward (the camera looks along −z_G).
/// They differ by a half turn about x: X_CG = diag(1, −1, −1), so p_C = (x, −y, −z) of p_G.
///
/// Pixels. A point p_C = (x, y, z), z > 0, projects to
///   u = fx · x / z + cx,   v = fy · y / z + cy   (pixels),
/// where integer (u, v) is the *centre* of the pixel in column u and row v (OpenCV convention,
/// row 0 at the top). The image centre is therefore cx = (width − 1) / 2,
/// cy = (height − 1) / 2. In OpenGL window coordinates (origin at the bottom-left corner of
/// the bottom-left pixel) the same point lands at x_w = u + 0.5, y_w = height − (v + 0.5).

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sagat/common/pose.h"

namespace sagat::rendering {

/// X_WC of an optical frame at `eye` looking at `target`: z_C points from eye to target, x_C is
/// horizontal (perpendicular to `up`), y_C points down (away from `up`) in the image.
/// @param[in] eye camera origin in W (m).
/// @param[in] target a point on the optical axis in W (m).
/// @param[in] up the world direction that appears up in the image (default +z_W).
/// @throws InputError if eye == target, a value is not finite, or up is parallel to the axis.
Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
            const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

/// The default camera pose: a PR2-like head camera 0.70 m above the table top behind the
/// robot's workspace, LookAt((−0.55, 0, 0.70), (0.12, 0, 0.0)). It sees the whole work area
/// x ∈ [−0.1, 0.35], y ∈ [−0.3, 0.3] from the table top to 0.25 m above it.
Pose DefaultCameraPose();

/// A pinhole camera. The defaults are the Kinect intrinsics (fx = fy = 525 px at 640 × 480)
/// scaled to 320 × 240, at DefaultCameraPose(). Value type; safe to share read-only.
struct Camera {
  int width = 320;                  ///< image width (pixels), > 0
  int height = 240;                 ///< image height (pixels), > 0
  double fx = 262.5;                ///< focal length along u (pixels), > 0
  double fy = 262.5;                ///< focal length along v (pixels), > 0
  double cx = 159.5;                ///< principal point u (pixels; (width − 1) / 2 is the centre)
  double cy = 119.5;                ///< principal point v (pixels)
  double near = 0.05;               ///< near clipping distance along z_C (m), > 0
  double far = 5.0;                 ///< far clipping distance along z_C (m), > near
  Pose X_WC = DefaultCameraPose();  ///< pose of the optical frame C in the world W

  /// True when every field is usable; otherwise false and, if `error` is not null, a message
  /// naming the first bad field and its value. Nullable: error.
  bool IsValid(std::string* error) const;

  /// @throws InputError "WHAT: field 'F': ..." naming the first bad field and its value.
  void Validate(const std::string& what = "camera") const;

  /// Pixel coordinates (u, v) of a world point (see the file comment). Points with z_C ≤ 0
  /// (behind the camera) give NaN.
  /// @param[in] p_W point in the world (m).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_W) const;

  /// Depth z_C of a world point along the optical axis (m).
  double CalcDepth(const Eigen::Vector3d& p_W) const;

  /// The world point at pixel (u, v) and depth z_C (m).
  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv, double depth) const;

  /// The field list (common/fields.h).
  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("width", self.width);
    visit("height", self.height);
    visit("fx", self.fx);
    visit("fy", self.fy);
    visit("cx", self.cx);
    visit("cy", self.cy);
    visit("near", self.near);
    visit("far", self.far);
    visit("X_WC", self.X_WC);
  }
};

/// A camera with the Kinect intrinsics (fx = fy = 525 px at 640 × 480, principal point at the
/// centre) scaled to width × height, at pose X_WC.
/// @throws InputError if width or height is not positive.
Camera MakeKinectCamera(int width, int height, const Pose& X_WC = DefaultCameraPose());

/// X_WG of the OpenGL camera frame from X_WC of the optical frame: X_WG = X_WC · X_CG with
/// X_CG = diag(1, −1, −1).
Pose CalcGlCameraPose(const Pose& X_WC);

/// X_WC of the optical frame from X_WG of the OpenGL camera frame (the inverse conversion).
Pose CalcOpticalCameraPose(const Pose& X_WG);

/// The OpenGL projection matrix of `camera`: clip = P · [p_G; 1] for a point in the OpenGL
/// camera frame G, with the usual NDC (x right, y up, z from −1 at `near` to +1 at `far`) and
/// the viewport (0, 0, width, height), so that the window position is
/// (u + 0.5, height − (v + 0.5)) for the pixel (u, v) that Project() gives.
Eigen::Matrix4d CalcGlProjectionMatrix(const Camera& camera);

}  // namespace sagat::rendering
