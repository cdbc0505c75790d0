#include "sagat/rendering/camera.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sagat/common/error.h"

namespace sagat::rendering {
namespace {

std::string ErrorOf(const Camera& camera) {
  std::string error;
  EXPECT_FALSE(camera.IsValid(&error));
  return error;
}

TEST(Camera, DefaultIsKinectScaledTo320x240) {
  const Camera camera;
  EXPECT_TRUE(camera.IsValid(nullptr));
  EXPECT_EQ(camera.width, 320);
  EXPECT_EQ(camera.height, 240);
  EXPECT_DOUBLE_EQ(camera.fx, 262.5);
  EXPECT_DOUBLE_EQ(camera.fy, 262.5);
  EXPECT_DOUBLE_EQ(camera.cx, 159.5);
  EXPECT_DOUBLE_EQ(camera.cy, 119.5);
  const Camera kinect = MakeKinectCamera(640, 480);
  EXPECT_DOUBLE_EQ(kinect.fx, 525);
  EXPECT_DOUBLE_EQ(kinect.cx, 319.5);
}

TEST(Camera, DefaultSeesTheWholeWorkArea) {
  const Camera camera;
  // the work area x ∈ [−0.1, 0.35], y ∈ [−0.3, 0.3] from the table top to 0.25 m above it
  for (double x : {-0.1, 0.35}) {
    for (double y : {-0.3, 0.3}) {
      for (double z : {0.0, 0.25}) {
        const Eigen::Vector2d uv = camera.Project(Eigen::Vector3d(x, y, z));
        EXPECT_GT(uv.x(), 0) << x << " " << y << " " << z;
        EXPECT_LT(uv.x(), camera.width - 1) << x << " " << y << " " << z;
        EXPECT_GT(uv.y(), 0) << x << " " << y << " " << z;
        EXPECT_LT(uv.y(), camera.height - 1) << x << " " << y << " " << z;
      }
    }
  }
  // it sits 0.70 m above the table top, behind the workspace, and looks down
  EXPECT_NEAR(camera.X_WC.translation().z(), 0.70, 1e-12);
  EXPECT_LT(camera.X_WC.translation().x(), -0.1);
  EXPECT_LT(camera.X_WC.linear().col(2).z(), -0.5);
}

TEST(Camera, LookAtBuildsAnOpticalFrame) {
  const Eigen::Vector3d eye(-0.5, 0.1, 0.7), target(0.1, -0.05, 0.0);
  const Pose X_WC = LookAt(eye, target);
  const Eigen::Matrix3d R = X_WC.linear();
  EXPECT_TRUE((R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(R.determinant(), 1, 1e-12);
  // z forward, x horizontal, y pointing down
  EXPECT_TRUE(R.col(2).isApprox((target - eye).normalized(), 1e-12));
  EXPECT_NEAR(R.col(0).z(), 0, 1e-12);
  EXPECT_LT(R.col(1).z(), 0);
  // the target projects to the principal point
  Camera camera;
  camera.X_WC = X_WC;
  EXPECT_TRUE(camera.Project(target).isApprox(Eigen::Vector2d(camera.cx, camera.cy), 1e-9));
  // +y_W is on the left of a camera looking along +x_W
  camera.X_WC = LookAt({0, 0, 0.5}, {1, 0, 0.5});
  EXPECT_LT(camera.Project({1, 0.2, 0.5}).x(), camera.cx);
  EXPECT_LT(camera.Project({1, 0, 0.7}).y(), camera.cy);

  EXPECT_THROW(LookAt(eye, eye), InputError);
  EXPECT_THROW(LookAt({0, 0, 1}, {0, 0, 0}), InputError);  // up parallel to the axis
}

TEST(Camera, ProjectAndUnprojectAreInverse) {
  const Camera camera;
  const Eigen::Vector3d p_W(0.2, -0.1, 0.05);
  const Eigen::Vector2d uv = camera.Project(p_W);
  const double depth = camera.CalcDepth(p_W);
  EXPECT_TRUE(camera.Unproject(uv, depth).isApprox(p_W, 1e-12));
  // a point behind the camera has no pixel
  const Eigen::Vector3d behind = camera.X_WC * Eigen::Vector3d(0, 0, -1);
  EXPECT_TRUE(std::isnan(camera.Project(behind).x()));
  // pinhole formula in the optical frame
  const Eigen::Vector3d p_C(0.1, -0.05, 0.8);
  const Eigen::Vector2d expected(camera.fx * 0.1 / 0.8 + camera.cx,
                                 camera.fy * -0.05 / 0.8 + camera.cy);
  EXPECT_TRUE(camera.Project(camera.X_WC * p_C).isApprox(expected, 1e-12));
}

TEST(Camera, GlCameraAndOpticalFrameConvert) {
  const Pose X_WC = Camera{}.X_WC;
  const Pose X_WG = CalcGlCameraPose(X_WC);
  // same origin; x shared, y and z reversed
  EXPECT_TRUE(X_WG.translation().isApprox(X_WC.translation()));
  EXPECT_TRUE(X_WG.linear().col(0).isApprox(X_WC.linear().col(0), 1e-15));
  EXPECT_TRUE(X_WG.linear().col(1).isApprox(-X_WC.linear().col(1), 1e-15));
  EXPECT_TRUE(X_WG.linear().col(2).isApprox(-X_WC.linear().col(2), 1e-15));
  // the round trip
  EXPECT_TRUE(CalcOpticalCameraPose(X_WG).isApprox(X_WC, 1e-15));
  // a point straight ahead is at −z in the GL frame
  const Eigen::Vector3d ahead_W = X_WC * Eigen::Vector3d(0, 0, 1);
  EXPECT_TRUE((X_WG.inverse() * ahead_W).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
}

TEST(Camera, GlProjectionMatchesThePinholePixels) {
  Camera camera = MakeKinectCamera(320, 240);
  camera.cx = 150.25;  // off-centre principal point
  camera.fy = 250;
  const Pose X_GW = CalcGlCameraPose(camera.X_WC).inverse();
  const Eigen::Matrix4d P = CalcGlProjectionMatrix(camera);
  for (const Eigen::Vector3d& p_W : {Eigen::Vector3d(0.1, 0, 0.05), Eigen::Vector3d(-0.1, 0.3, 0),
                                     Eigen::Vector3d(0.3, -0.2, 0.2)}) {
    const Eigen::Vector4d clip = P * (X_GW * p_W).homogeneous();
    const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
    const double x_window = (ndc.x() + 1) / 2 * camera.width;
    const double y_window = (ndc.y() + 1) / 2 * camera.height;
    const Eigen::Vector2d uv = camera.Project(p_W);
    EXPECT_NEAR(x_window, uv.x() + 0.5, 1e-9);
    EXPECT_NEAR(y_window, camera.height - (uv.y() + 0.5), 1e-9);
    // depth maps near → −1 and far → +1
    const double z = camera.CalcDepth(p_W);
    const double n = camera.near, f = camera.far;
    EXPECT_NEAR(ndc.z(), (f + n) / (f - n) - 2 * f * n / ((f - n) * z), 1e-12);
  }
  for (double z : {camera.near, camera.far}) {
    const Eigen::Vector4d clip = P * Eigen::Vector4d(0, 0, -z, 1);
    EXPECT_NEAR(clip.z() / clip.w(), z == camera.near ? -1 : 1, 1e-12);
  }
}

TEST(Camera, ValidationNamesTheFieldAndValue) {
  Camera camera;
  camera.fx = 0;
  EXPECT_EQ(ErrorOf(camera), "field 'fx': 0 must be a positive focal length");
  camera = Camera{};
  camera.fy = -262.5;
  EXPECT_EQ(ErrorOf(camera), "field 'fy': -262.5 must be a positive focal length");
  camera = Camera{};
  camera.width = 0;
  EXPECT_EQ(ErrorOf(camera), "field 'width': 0 must be a positive number of pixels");
  camera = Camera{};
  camera.height = -4;
  EXPECT_EQ(ErrorOf(camera), "field 'height': -4 must be a positive number of pixels");
  camera = Camera{};
  camera.far = camera.near;
  EXPECT_EQ(ErrorOf(camera), "field 'far': 0.05 must be finite and > near");
  camera = Camera{};
  camera.fx = std::nan("");
  EXPECT_EQ(ErrorOf(camera), "field 'fx': nan must be a positive focal length");
  camera = Camera{};
  camera.X_WC.linear() *= 2;
  EXPECT_NE(ErrorOf(camera).find("field 'pose'"), std::string::npos);
  camera = Camera{};
  camera.near = 0;
  try {
    camera.Validate("head camera");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "head camera: field 'near': 0 must be positive");
  }
  EXPECT_THROW(MakeKinectCamera(0, 240), InputError);
}

}  // namespace
}  // namespace sagat::rendering
