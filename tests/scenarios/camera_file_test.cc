// Tests of the camera file and render scene file loaders (scenarios/camera_file.h and
// scenarios/render_scene_file.h).
#include "sagat/scenarios/camera_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/rendering/renderer.h"
#include "sagat/rendering/segmentation.h"
#include "sagat/scenarios/render_scene_file.h"

namespace sagat::scenarios {
namespace {

namespace fs = std::filesystem;
const std::string kData = std::string(SAGAT_TEST_DATA_DIR) + "/rendering";

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseCameraYaml(yaml, "cam.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("sagat_scene_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(CameraFile, ShippedFileIsTheDefaultCamera) {
  const rendering::Camera camera = ReadCameraFile(kData + "/camera.yaml");
  const rendering::Camera fallback;
  EXPECT_EQ(camera.width, fallback.width);
  EXPECT_DOUBLE_EQ(camera.fx, fallback.fx);
  EXPECT_DOUBLE_EQ(camera.cy, fallback.cy);
  EXPECT_TRUE(camera.X_WC.isApprox(fallback.X_WC, 1e-12));
}

TEST(CameraFile, DefaultsScaleTheKinectIntrinsics) {
  const rendering::Camera camera = ParseCameraYaml(
      "width: 640\nheight: 480\nlook_at: {eye: [-0.55, 0, 0.7], target: [0.12, 0, 0]}\n",
      "cam.yaml");
  EXPECT_DOUBLE_EQ(camera.fx, 525);
  EXPECT_DOUBLE_EQ(camera.cx, 319.5);
  EXPECT_TRUE(camera.X_WC.isApprox(rendering::DefaultCameraPose(), 1e-12));
}

// An empty or truncated camera file is refused, never read as the default camera.
TEST(CameraFile, TheSizeAndThePoseAreRequired) {
  EXPECT_EQ(ErrorOf(""), "cam.yaml: no camera: give width, height and a pose (pose or look_at)");
  EXPECT_EQ(ErrorOf("camera:\n"),
            "cam.yaml: field 'camera': no camera: give width, height and a pose (pose or look_at)");
  EXPECT_EQ(ErrorOf("width: 320\nheight: 240\n"),
            "cam.yaml: field 'pose': missing: give the camera's pose or look_at");
  EXPECT_EQ(ErrorOf("width: 320\nlook_at: {eye: [0, 0, 1], target: [1, 0, 0]}\n"),
            "cam.yaml: field 'height': missing: a camera needs its image size");
  const std::string empty = WriteTemp("empty_camera.yaml", "");
  try {
    ReadCameraFile(empty);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(empty), std::string::npos) << e.what();
  }
}

TEST(CameraFile, PoseInOpticalOrOpenGlFrame) {
  const rendering::Camera optical = ParseCameraYaml(
      "width: 320\nheight: 240\n"
      "pose: {position: [-0.5, 0, 0.7], orientation: [0.5, -0.5, 0.5, -0.5]}",
      "cam.yaml");
  EXPECT_TRUE(optical.X_WC.translation().isApprox(Eigen::Vector3d(-0.5, 0, 0.7)));
  // the same camera written as an OpenGL pose
  const Pose X_WG = rendering::CalcGlCameraPose(optical.X_WC);
  const Vector7d v = PoseToXyzQxyzw(X_WG);
  std::ostringstream yaml;
  yaml.precision(17);
  yaml << "width: 320\nheight: 240\npose: {frame: opengl, position: [" << v[0] << ", " << v[1]
       << ", " << v[2] << "], orientation: [" << v[3] << ", " << v[4] << ", " << v[5] << ", "
       << v[6] << "]}";
  const rendering::Camera gl = ParseCameraYaml(yaml.str(), "cam.yaml");
  EXPECT_TRUE(gl.X_WC.isApprox(optical.X_WC, 1e-12));
}

TEST(CameraFile, ErrorsNameTheFileFieldAndValue) {
  EXPECT_EQ(ErrorOf("fx: 0"), "cam.yaml: field 'fx': 0 must be a positive focal length");
  EXPECT_EQ(ErrorOf("camera: {fy: -2}"),
            "cam.yaml: in 'camera': field 'fy': -2 must be a positive focal length");
  EXPECT_EQ(ErrorOf("width: 0"), "cam.yaml: field 'width': 0 must be a positive number of pixels");
  EXPECT_EQ(ErrorOf("height: 2.5"), "cam.yaml: field 'height': expected an integer, got '2.5'");
  EXPECT_EQ(ErrorOf("fx: wide"), "cam.yaml: field 'fx': expected a number, got 'wide'");
  EXPECT_EQ(ErrorOf("near: 2\nfar: 1"), "cam.yaml: field 'far': 1 must be finite and > near");
  EXPECT_NE(ErrorOf("focal: 3").find("cam.yaml: field 'focal': unknown field"), std::string::npos);
  EXPECT_NE(ErrorOf("look_at: {eye: [0, 0, 1], target: [0, 0, 1]}").find("coincide"),
            std::string::npos);
  EXPECT_NE(ErrorOf("pose: {position: [0, 0, 1], orientation: [0, 0, 0, 3]}")
                .find("cam.yaml: field 'pose.orientation'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("pose: {position: [0, 0]}").find("field 'pose.position'"), std::string::npos);
  EXPECT_NE(ErrorOf("pose: {position: [0, 0, 1]}\nlook_at: {eye: [0, 0, 1], target: [1, 0, 0]}")
                .find("either pose or look_at"),
            std::string::npos);
  EXPECT_NE(ErrorOf("fx: [").find("not valid YAML"), std::string::npos);
  try {
    ReadCameraFile("/no/such/camera.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/no/such/camera.yaml: no such camera file");
  }
}

TEST(RenderSceneFile, ShippedMugSceneRendersAndSegmentsByColour) {
  const RenderScene scene = ReadRenderSceneFile(kData + "/mug_scene.yaml");
  ASSERT_EQ(scene.snapshot.meshes.size(), 4u);
  EXPECT_EQ(scene.instance_names[1], "mug");
  EXPECT_FALSE(scene.camera.has_value());
  ASSERT_EQ(scene.snapshot.particles.size(), 1u);
  EXPECT_EQ(scene.snapshot.particles[0].positions_W.size(), 300u);
  EXPECT_GT(scene.meshes[1].triangles.size(), 10000u);

  rendering::Renderer renderer;
  const rendering::SceneSnapshot snapshot = UploadRenderScene(scene, &renderer);
  rendering::RenderedFrame frame;
  renderer.Render(rendering::Camera{}, snapshot, &frame);
  rendering::MaskImage by_label, by_color;
  rendering::LabelSegmenter().Segment(frame, &by_label);
  rendering::ColorSegmenter(
      rendering::ColorSegmenter::RangeForColor(scene.snapshot.meshes[2].color))
      .Segment(frame, &by_color);
  EXPECT_GT(rendering::CalcActionRegionState(by_label).area_px, 200);
  EXPECT_GE(rendering::CalcMaskIou(by_label, by_color), 0.9);
}

TEST(RenderSceneFile, BoxesSceneCarriesItsCamera) {
  const RenderScene scene = ReadRenderSceneFile(kData + "/boxes_scene.yaml");
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_EQ(scene.camera->width, 160);
  EXPECT_DOUBLE_EQ(scene.camera->fx, 131.25);
  ASSERT_EQ(scene.snapshot.meshes.size(), 4u);
  EXPECT_FALSE(scene.snapshot.meshes[2].in_color);
  EXPECT_EQ(scene.snapshot.meshes[3].label, 9u);
  EXPECT_EQ(scene.snapshot.particles[0].label, rendering::ToLabel(rendering::PartLabel::kLiquid));
}

TEST(RenderSceneFile, MissingMeshFileIsAClearError) {
  const std::string path = WriteTemp(
      "missing.yaml", "meshes:\n  - {file: no_such_mug.obj, position: [0, 0, 0], label: object}\n");
  try {
    ReadRenderSceneFile(path);
    FAIL();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path + ": field 'meshes[0].file': "), std::string::npos) << message;
    EXPECT_NE(message.find("no_such_mug.obj: no such file"), std::string::npos) << message;
  }
}

TEST(RenderSceneFile, BadFieldsNameTheField) {
  auto error_of = [](const std::string& yaml) {
    const std::string path = WriteTemp("bad.yaml", yaml);
    try {
      ReadRenderSceneFile(path);
    } catch (const InputError& e) {
      return std::string(e.what()).substr(path.size());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("meshes:\n  - {shape: cone, position: [0, 0, 0]}\n"),
            ": field 'meshes[0].shape': 'cone' is not a shape (box, cylinder, sphere)");
  EXPECT_EQ(error_of("meshes:\n  - {shape: box, size: [1, 1, 0], position: [0, 0, 0]}\n"),
            ": field 'meshes[0].size': '[1, 1, 0]' must be positive");
  EXPECT_NE(error_of("meshes:\n  - {shape: sphere, radius: 1, position: [0, 0, 0], label: mug}\n")
                .find(": field 'meshes[0].label': 'mug' is neither a part name"),
            std::string::npos);
  EXPECT_EQ(error_of("meshes:\n  - {shape: sphere, radius: 1, position: [0, 0]}\n"),
            ": field 'meshes[0].position': expected a list of 3 numbers, got '[0, 0]'");
  EXPECT_EQ(
      error_of("meshes:\n  - {shape: sphere, radius: 1, position: [0, 0, 0], color: [2, 0, 0]}\n"),
      ": field 'meshes[0].color': '[2, 0, 0]' must lie in [0, 1]");
  EXPECT_EQ(error_of("particles:\n  - {radius: -1}\n"),
            ": field 'particles[0].radius': must be positive, got -1");
  EXPECT_EQ(error_of("camera: {fx: -1}\n"),
            ": in 'camera': field 'fx': -1 must be a positive focal length");
  EXPECT_NE(error_of("lights: []\n").find(": field 'lights': unknown field"), std::string::npos);
}

}  // namespace
}  // namespace sagat::scenarios
