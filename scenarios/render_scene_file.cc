#include "sagat/scenarios/render_scene_file.h"

#include <map>
#include <utility>

#include "sagat/common/error.h"
#include "sagat/common/internal/yaml_fields.h"
#include "sagat/rendering/labels.h"
#include "sagat/rendering/shapes.h"
#include "sagat/scenarios/camera_file.h"

namespace sagat::scenarios {
namespace {

using ::sagat::internal::YamlFields;

std::string FolderOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

Eigen::Vector3f ReadColor(const YamlFields& f, const std::string& key) {
  const Eigen::Vector3d c = f.Vector3(key);
  if (c.minCoeff() < 0 || c.maxCoeff() > 1)
    f.Fail(key, f.Child(key).Text() + " must lie in [0, 1]");
  return c.cast<float>();
}

rendering::Label ReadLabel(const YamlFields& f, const std::string& key) {
  try {
    return rendering::ParseLabel(f.String(key), "");
  } catch (const InputError& e) {
    // ParseLabel names no field: put ours in front
    f.Fail(key, std::string(e.what()));
  }
}

TriangleMesh MakeShape(const YamlFields& m) {
  const std::string shape = m.String("shape");
  if (shape == "box") {
    if (!m.Has("size")) m.Fail("size", "missing (a box needs size: [x, y, z])");
    const Eigen::Vector3d size = m.Vector3("size");
    if (!(size.minCoeff() > 0)) m.Fail("size", m.Child("size").Text() + " must be positive");
    return rendering::MakeBoxMesh(size);
  }
  if (shape == "cylinder")
    return rendering::MakeCylinderMesh(m.Positive("radius"), m.Positive("height"));
  if (shape == "sphere") return rendering::MakeSphereMesh(m.Positive("radius"), 2);
  m.Fail("shape", "'" + shape + "' is not a shape (box, cylinder, sphere)");
}

}  // namespace

RenderScene ReadRenderSceneFile(const std::string& path) {
  const YamlFields top = YamlFields::Load(path, "render scene file");
  top.RejectUnknown({"camera", "meshes", "particles"});
  RenderScene scene;

  // the camera: the format of camera files, nested
  if (top.Has("camera")) {
    scene.camera = ParseCameraYaml(YAML::Dump(top.node()["camera"]), path, "camera");
  }

  // meshes: procedural shapes or files, each file and scale loaded once
  std::map<std::pair<std::string, double>, int> loaded;
  for (const YamlFields& m : top.Items("meshes")) {
    m.RejectUnknown({"name", "shape", "size", "radius", "height", "file", "scale", "position",
                     "orientation", "label", "color", "in_color"});
    rendering::MeshInstance instance;
    if (m.Has("shape") == m.Has("file")) m.Fail("", "give either shape or file");
    if (m.Has("file")) {
      std::string file = m.String("file");
      if (file.empty() || file[0] != '/') file = FolderOf(path) + "/" + file;
      const double scale = m.Positive("scale", 1.0);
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
    instance.X_WM = m.AsPose();
    if (m.Has("label")) instance.label = ReadLabel(m, "label");
    if (m.Has("color")) instance.color = ReadColor(m, "color");
    if (m.Has("in_color")) {
      const std::string flag = m.String("in_color");
      if (flag != "true" && flag != "false")
        m.Fail("in_color", "'" + flag + "' is not true or false");
      instance.in_color = flag == "true";
    }
    scene.snapshot.meshes.push_back(instance);
    scene.instance_names.push_back(m.String("name", m.path()));
  }

  // particles: explicit positions and/or a grid
  for (const YamlFields& p : top.Items("particles")) {
    p.RejectUnknown({"radius", "label", "color", "positions", "grid"});
    rendering::ParticleSet set;
    set.radius = p.Positive("radius");
    if (p.Has("label")) set.label = ReadLabel(p, "label");
    if (p.Has("color")) set.color = ReadColor(p, "color");
    for (const YamlFields& position : p.Items("positions")) {
      set.positions_W.push_back(position.AsNumbers(3));
    }
    if (p.Has("grid")) {
      const YamlFields grid = p.Child("grid");
      grid.RejectUnknown({"min", "max", "count"});
      const Eigen::Vector3d lo = grid.Vector3("min");
      const Eigen::Vector3d hi = grid.Vector3("max");
      const Eigen::Vector3d count = grid.Vector3("count");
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
