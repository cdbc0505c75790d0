#include "scenarios/camera_file.h"

#include <cmath>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/error.h"
#include "common/read_file.h"

namespace sagat::scenarios {
namespace {

// where a field sits, for messages: "camera.pose.position"
struct Where {
  std::string source;
  std::string prefix;
  std::string Field(const std::string& key) const {
    return prefix.empty() ? key : prefix + "." + key;
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& detail) const {
    ThrowInputError(source, Field(key), detail);
  }
};

std::string Text(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  std::ostringstream out;
  out << YAML::Dump(node);
  return out.str();
}

void RejectUnknown(const YAML::Node& map, const Where& where,
                   const std::vector<std::string>& known) {
  for (const auto& item : map) {
    const std::string key = item.first.as<std::string>();
    bool ok = false;
    for (const auto& k : known) ok = ok || k == key;
    if (!ok) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      where.Fail(key, "unknown key (known: " + list + ")");
    }
  }
}

double Number(const YAML::Node& node, const Where& where, const std::string& key) {
  double value = 0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    where.Fail(key, Text(node) + " is not a finite number");
  }
  return value;
}

int Integer(const YAML::Node& node, const Where& where, const std::string& key) {
  const double value = Number(node, where, key);
  if (value != std::floor(value) || std::abs(value) > 1e6) {
    where.Fail(key, Text(node) + " is not an integer");
  }
  return static_cast<int>(value);
}

Eigen::VectorXd Numbers(const YAML::Node& node, const Where& where, const std::string& key,
                        int count) {
  if (!node.IsSequence() || static_cast<int>(node.size()) != count) {
    where.Fail(key, Text(node) + " must be a list of " + std::to_string(count) + " numbers");
  }
  Eigen::VectorXd values(count);
  for (int i = 0; i < count; ++i) values[i] = Number(node[i], where, key);
  return values;
}

}  // namespace

rendering::Camera ParseCameraYaml(const std::string& text, const std::string& source,
                                  const std::string& field_prefix) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ThrowInputError(source, field_prefix, std::string("not valid YAML: ") + e.what());
  }
  Where where{source, field_prefix};
  if (root.IsMap() && root.size() == 1 && root["camera"]) {
    root = root["camera"];
    where.prefix = where.Field("camera");
  }
  if (root.IsNull()) return rendering::Camera{};
  if (!root.IsMap()) where.Fail("", "a camera must be a map of fields, not " + Text(root));
  RejectUnknown(root, where,
                {"width", "height", "fx", "fy", "cx", "cy", "near", "far", "pose", "look_at"});

  // size first: the Kinect defaults of the intrinsics scale with it
  int width = 320, height = 240;
  if (root["width"]) width = Integer(root["width"], where, "width");
  if (root["height"]) height = Integer(root["height"], where, "height");
  if (width <= 0)
    where.Fail("width", std::to_string(width) + " must be a positive number of pixels");
  if (height <= 0) {
    where.Fail("height", std::to_string(height) + " must be a positive number of pixels");
  }
  rendering::Camera camera = rendering::MakeKinectCamera(width, height);
  const struct {
    const char* key;
    double* value;
  } scalars[] = {{"fx", &camera.fx}, {"fy", &camera.fy},     {"cx", &camera.cx},
                 {"cy", &camera.cy}, {"near", &camera.near}, {"far", &camera.far}};
  for (const auto& s : scalars) {
    if (root[s.key]) *s.value = Number(root[s.key], where, s.key);
  }

  // the pose: explicit, or looking at a target
  if (root["pose"] && root["look_at"])
    where.Fail("look_at", "give either pose or look_at, not both");
  if (const YAML::Node pose = root["pose"]) {
    const Where at{source, where.Field("pose")};
    if (!pose.IsMap()) at.Fail("", Text(pose) + " must be a map with position and orientation");
    RejectUnknown(pose, at, {"position", "orientation", "frame"});
    if (!pose["position"]) at.Fail("position", "is missing");
    Vector7d xyzq;
    xyzq << Numbers(pose["position"], at, "position", 3),
        pose["orientation"] ? Numbers(pose["orientation"], at, "orientation", 4)
                            : Eigen::VectorXd(Eigen::Vector4d(0, 0, 0, 1));
    Pose X;
    try {
      X = PoseFromXyzQxyzw(xyzq, at.Field("orientation"));
    } catch (const InputError& e) {
      throw InputError(source + ": " + e.what());
    }
    const std::string frame = pose["frame"] ? pose["frame"].as<std::string>() : "optical";
    if (frame == "optical") {
      camera.X_WC = X;
    } else if (frame == "opengl") {
      camera.X_WC = rendering::CalcOpticalCameraPose(X);
    } else {
      at.Fail("frame", "'" + frame + "' is neither optical nor opengl");
    }
  } else if (const YAML::Node look = root["look_at"]) {
    const Where at{source, where.Field("look_at")};
    if (!look.IsMap()) at.Fail("", Text(look) + " must be a map with eye and target");
    RejectUnknown(look, at, {"eye", "target", "up"});
    if (!look["eye"]) at.Fail("eye", "is missing");
    if (!look["target"]) at.Fail("target", "is missing");
    const Eigen::Vector3d eye = Numbers(look["eye"], at, "eye", 3);
    const Eigen::Vector3d target = Numbers(look["target"], at, "target", 3);
    const Eigen::Vector3d up =
        look["up"] ? Eigen::Vector3d(Numbers(look["up"], at, "up", 3)) : Eigen::Vector3d::UnitZ();
    try {
      camera.X_WC = rendering::LookAt(eye, target, up);
    } catch (const InputError& e) {
      at.Fail("", e.what());
    }
  }

  // the remaining checks (focal lengths, planes) name the field and value
  std::string error;
  if (!camera.IsValid(&error)) {
    throw InputError(source + ": " + (where.prefix.empty() ? "" : "in '" + where.prefix + "': ") +
                     error);
  }
  return camera;
}

rendering::Camera ReadCameraFile(const std::string& path) {
  return ParseCameraYaml(ReadWholeFile(path, "camera file"), path);
}

}  // namespace sagat::scenarios
