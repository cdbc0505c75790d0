#include "scenarios/render_scene_file.h"

#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "common/error.h"
#include "rendering/labels.h"
#include "rendering/shapes.h"
#include "scenarios/camera_file.h"

namespace sagat::scenarios {
namespace {

// a node with the file and field path it came from, for messages
struct Node {
  YAML::Node yaml;
  std::string file;
  std::string path;

  std::string Field(const std::string& key) const {
    return path.empty() ? key : key.empty() ? path : path + "." + key;
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& detail) const {
    ThrowInputError(file, Field(key), detail);
  }
  Node Child(const std::string& key) const { return Node{yaml[key], file, Field(key)}; }
  bool Has(const std::string& key) const { return static_cast<bool>(yaml[key]); }
  std::string Text() const {
    if (yaml.IsScalar()) return "'" + yaml.Scalar() + "'";
    std::ostringstream out;
    out << "'" << YAML::Dump(yaml) << "'";
    return out.str();
  }

  void RejectUnknown(const std::vector<std::string>& known) const {
    if (!yaml.IsMap()) Fail("", Text() + " must be a map");
    for (const auto& item : yaml) {
      const std::string key = item.first.as<std::string>();
      bool ok = false;
      for (const auto& k : known) ok = ok || k == key;
      if (!ok) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        Fail(key, "unknown key (known: " + list + ")");
      }
    }
  }
  double Number() const {
    double value = 0;
    if (!yaml.IsScalar() || !YAML::convert<double>::decode(yaml, value) || !std::isfinite(value)) {
      Fail("", Text() + " is not a finite number");
    }
    return value;
  }
  double Positive(const std::string& key) const {
    if (!Has(key)) Fail(key, "is missing");
    const double value = Child(key).Number();
    if (!(value > 0)) Child(key).Fail("", Child(key).Text() + " must be positive");
    return value;
  }
  Eigen::VectorXd Numbers(int count) const {
    if (!yaml.IsSequence() || static_cast<int>(yaml.size()) != count) {
      Fail("", Text() + " must be a list of " + std::to_string(count) + " numbers");
    }
    Eigen::VectorXd values(count);
    for (int i = 0; i < count; ++i) values[i] = Node{yaml[i], file, path}.Number();
    return values;
  }
  std::string String() const {
    if (!yaml.IsScalar()) Fail("", Text() + " must be a string");
    return yaml.Scalar();
  }
  Eigen::Vector3f Color() const {
    const Eigen::Vector3d c = Numbers(3);
    if (c.minCoeff() < 0 || c.maxCoeff() > 1) Fail("", Text() + " must lie in [0, 1]");
    return c.cast<float>();
  }
  rendering::Label Label() const {
    try {
      return rendering::ParseLabel(String(), "");
    } catch (const InputError& e) {
      // ParseLabel names no field: put ours in front
      Fail("", std::string(e.what()));
    }
  }
};

std::string FolderOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

TriangleMesh MakeShape(const Node& m) {
  const std::string shape = m.Child("shape").String();
  if (shape == "box") {
    if (!m.Has("size")) m.Fail("size", "is missing (a box needs size: [x, y, z])");
    const Eigen::Vector3d size = m.Child("size").Numbers(3);
    if (!(size.minCoeff() > 0))
      m.Child("size").Fail("", m.Child("size").Text() + " must be positive");
    return rendering::MakeBoxMesh(size);
  }
  if (shape == "cylinder")
    return rendering::MakeCylinderMesh(m.Positive("radius"), m.Positive("height"));
  if (shape == "sphere") return rendering::MakeSphereMesh(m.Positive("radius"), 2);
  m.Child("shape").Fail("", "'" + shape + "' is not a shape (box, cylinder, sphere)");
}

}  // namespace

RenderScene ReadRenderSceneFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    ThrowInputError(path, "", "cannot open render scene file");
  } catch (const YAML::Exception& e) {
    ThrowInputError(path, "", std::string("not valid YAML: ") + e.what());
  }
  const Node top{root, path, ""};
  top.RejectUnknown({"camera", "meshes", "particles"});
  RenderScene scene;

  // the camera: the format of camera files, nested
  if (top.Has("camera")) {
    scene.camera = ParseCameraYaml(YAML::Dump(root["camera"]), path, "camera");
  }

  // meshes: procedural shapes or files, each file and scale loaded once
  std::map<std::pair<std::string, double>, int> loaded;
  if (top.Has("meshes")) {
    const Node meshes = top.Child("meshes");
    if (!meshes.yaml.IsSequence()) meshes.Fail("", "must be a list of meshes");
    for (size_t k = 0; k < meshes.yaml.size(); ++k) {
      const Node m{meshes.yaml[k], path, "meshes[" + std::to_string(k) + "]"};
      m.RejectUnknown({"name", "shape", "size", "radius", "height", "file", "scale", "position",
                       "orientation", "label", "color", "in_color"});
      rendering::MeshInstance instance;
      if (m.Has("shape") == m.Has("file")) m.Fail("", "give either shape or file");
      if (m.Has("file")) {
        std::string file = m.Child("file").String();
        if (file.empty() || file[0] != '/') file = FolderOf(path) + "/" + file;
        const double scale = m.Has("scale") ? m.Positive("scale") : 1.0;
        const auto key = std::make_pair(file, scale);
        auto it = loaded.find(key);
        if (it == loaded.end()) {
          try {
            scene.meshes.push_back(LoadMesh(file, scale));
          } catch (const InputError& e) {
            m.Fail("file", e.what());
          }
          it = loaded.emplace(key, static_cast<int>(scene.meshes.size()) - 1).first;
        }
        instance.mesh.value = it->second;
      } else {
        scene.meshes.push_back(MakeShape(m));
        instance.mesh.value = static_cast<int>(scene.meshes.size()) - 1;
      }
      // the pose, ROS order
      if (!m.Has("position")) m.Fail("position", "is missing");
      Vector7d xyzq;
      xyzq << m.Child("position").Numbers(3), m.Has("orientation")
                                                  ? m.Child("orientation").Numbers(4)
                                                  : Eigen::VectorXd(Eigen::Vector4d(0, 0, 0, 1));
      try {
        instance.X_WM = PoseFromXyzQxyzw(xyzq, m.Field("orientation"));
      } catch (const InputError& e) {
        throw InputError(path + ": " + e.what());
      }
      if (m.Has("label")) instance.label = m.Child("label").Label();
      if (m.Has("color")) instance.color = m.Child("color").Color();
      if (m.Has("in_color")) {
        const std::string flag = m.Child("in_color").String();
        if (flag != "true" && flag != "false")
          m.Fail("in_color", "'" + flag + "' is not true or false");
        instance.in_color = flag == "true";
      }
      scene.snapshot.meshes.push_back(instance);
      scene.instance_names.push_back(m.Has("name") ? m.Child("name").String() : m.path);
    }
  }

  // particles: explicit positions and/or a grid
  if (top.Has("particles")) {
    const Node sets = top.Child("particles");
    if (!sets.yaml.IsSequence()) sets.Fail("", "must be a list of particle sets");
    for (size_t k = 0; k < sets.yaml.size(); ++k) {
      const Node p{sets.yaml[k], path, "particles[" + std::to_string(k) + "]"};
      p.RejectUnknown({"radius", "label", "color", "positions", "grid"});
      rendering::ParticleSet set;
      set.radius = p.Positive("radius");
      if (p.Has("label")) set.label = p.Child("label").Label();
      if (p.Has("color")) set.color = p.Child("color").Color();
      if (p.Has("positions")) {
        const Node positions = p.Child("positions");
        if (!positions.yaml.IsSequence()) positions.Fail("", "must be a list of [x, y, z]");
        for (size_t i = 0; i < positions.yaml.size(); ++i) {
          set.positions_W.push_back(
              Node{positions.yaml[i], path, positions.path + "[" + std::to_string(i) + "]"}.Numbers(
                  3));
        }
      }
      if (p.Has("grid")) {
        const Node grid = p.Child("grid");
        grid.RejectUnknown({"min", "max", "count"});
        for (const char* key : {"min", "max", "count"}) {
          if (!grid.Has(key)) grid.Fail(key, "is missing");
        }
        const Eigen::Vector3d lo = grid.Child("min").Numbers(3);
        const Eigen::Vector3d hi = grid.Child("max").Numbers(3);
        const Eigen::Vector3d count = grid.Child("count").Numbers(3);
        if (count.minCoeff() < 1 || count.maxCoeff() > 1000 ||
            count != count.array().floor().matrix()) {
          grid.Fail("count", grid.Child("count").Text() + " must be integers in [1, 1000]");
        }
        const Eigen::Vector3i n = count.cast<int>();
        for (int i = 0; i < n.x(); ++i) {
          for (int j = 0; j < n.y(); ++j) {
            for (int l = 0; l < n.z(); ++l) {
              const Eigen::Vector3d s(n.x() > 1 ? double(i) / (n.x() - 1) : 0.5,
                                      n.y() > 1 ? double(j) / (n.y() - 1) : 0.5,
                                      n.z() > 1 ? double(l) / (n.z() - 1) : 0.5);
              set.positions_W.push_back(lo + s.cwiseProduct(hi - lo));
            }
          }
        }
      }
      scene.snapshot.particles.push_back(std::move(set));
    }
  }
  return scene;
}

rendering::SceneSnapshot UploadRenderScene(const RenderScene& scene,
                                           rendering::Renderer* renderer) {
  SAGAT_DEMAND(renderer != nullptr);
  std::vector<rendering::MeshId> ids;
  ids.reserve(scene.meshes.size());
  for (const auto& mesh : scene.meshes) ids.push_back(renderer->AddMesh(mesh));
  rendering::SceneSnapshot snapshot = scene.snapshot;
  for (auto& instance : snapshot.meshes) {
    SAGAT_DEMAND(instance.mesh.value >= 0 && instance.mesh.value < static_cast<int>(ids.size()));
    instance.mesh = ids[instance.mesh.value];
  }
  return snapshot;
}

}  // namespace sagat::scenarios
