#include "sagat/scenarios/camera_file.h"

#include "sagat/common/error.h"
#include "sagat/common/internal/yaml_fields.h"
#include "sagat/common/read_file.h"

namespace sagat::scenarios {

using ::sagat::internal::YamlFields;

rendering::Camera ParseCameraYaml(const std::string& text, const std::string& source,
                                  const std::string& field_prefix) {
  YamlFields root = YamlFields::Parse(text, source, field_prefix);
  if (root.node().IsMap() && root.node().size() == 1 && root.node()["camera"]) {
    root = YamlFields(root.node()["camera"], source, root.FieldPath("camera"));
  }
  // a camera is complete: an empty or truncated file must not pass as the default camera
  if (root.node().IsNull())
    root.Fail("", "no camera: give width, height and a pose (pose or look_at)");
  root.RejectUnknown({"width", "height", "fx", "fy", "cx", "cy", "near", "far", "pose", "look_at"});

  // size first: the Kinect defaults of the intrinsics scale with it
  const int width = root.Int("width", 320), height = root.Int("height", 240);
  if (width <= 0)
    root.Fail("width", std::to_string(width) + " must be a positive number of pixels");
  if (height <= 0) {
    root.Fail("height", std::to_string(height) + " must be a positive number of pixels");
  }
  rendering::Camera camera = rendering::MakeKinectCamera(width, height);
  const struct {
    const char* key;
    double* value;
  } scalars[] = {{"fx", &camera.fx}, {"fy", &camera.fy},     {"cx", &camera.cx},
                 {"cy", &camera.cy}, {"near", &camera.near}, {"far", &camera.far}};
  for (const auto& s : scalars) *s.value = root.Double(s.key, *s.value);

  // the pose: explicit, or looking at a target
  if (root.Has("pose") && root.Has("look_at"))
    root.Fail("look_at", "give either pose or look_at, not both");
  if (root.Has("pose")) {
    const YamlFields at = root.Child("pose");
    at.RejectUnknown({"position", "orientation", "frame"});
    const Pose X = at.AsPose();
    const std::string frame = at.String("frame", "optical");
    if (frame == "optical") {
      camera.X_WC = X;
    } else if (frame == "opengl") {
      camera.X_WC = rendering::CalcOpticalCameraPose(X);
    } else {
      at.Fail("frame", "'" + frame + "' is neither optical nor opengl");
    }
  } else if (root.Has("look_at")) {
    const YamlFields at = root.Child("look_at");
    at.RejectUnknown({"eye", "target", "up"});
    const Eigen::Vector3d eye = at.Vector3("eye");
    const Eigen::Vector3d target = at.Vector3("target");
    const Eigen::Vector3d up = at.Vector3("up", Eigen::Vector3d::UnitZ());
    try {
      camera.X_WC = rendering::LookAt(eye, target, up);
    } catch (const InputError& e) {
      at.Fail("", e.what());
    }
  }

  // the remaining checks (focal lengths, planes) name the field and value
  std::string error;
  if (!camera.IsValid(&error)) {
    throw InputError(source + ": " + (root.path().empty() ? "" : "in '" + root.path() + "': ") +
                     error);
  }
  // the size and the pose are required (the intrinsics and planes have defaults)
  for (const char* key : {"width", "height"}) {
    if (!root.Has(key)) root.Fail(key, "missing: a camera needs its image size");
  }
  if (!root.Has("pose") && !root.Has("look_at"))
    root.Fail("pose", "missing: give the camera's pose or look_at");
  return camera;
}

rendering::Camera ReadCameraFile(const std::string& path) {
  return ParseCameraYaml(ReadWholeFile(path, "camera file"), path);
}

}  // namespace sagat::scenarios
