#include "scenarios/object.h"

#include <filesystem>

#include "common/error.h"
#include "common/mesh.h"
#include "scenarios/internal/yaml_fields.h"

namespace sagat::scenarios {

namespace internal {

physics::CupParams ReadCupParams(const Fields& shape) {
  shape.RejectUnknown({"type", "bottom_radius", "top_radius", "radius", "height", "wall", "base",
                       "handle", "stem", "bar"});
  physics::CupParams p;
  const double radius = shape.Positive("radius", p.bottom_radius);
  p.bottom_radius = shape.Positive("bottom_radius", radius);
  p.top_radius = shape.Positive("top_radius", radius);
  p.height = shape.Positive("height", p.height);
  p.wall = shape.Positive("wall", p.wall);
  p.base = shape.Positive("base", p.base);
  if (shape.Has("handle")) {
    const Fields h = shape.Child("handle");
    h.RejectUnknown({"reach", "z_low", "z_high", "thickness", "width"});
    p.has_handle = true;
    p.handle.reach = h.Positive("reach", p.handle.reach);
    p.handle.z_low = h.Positive("z_low", p.handle.z_low);
    p.handle.z_high = h.Positive("z_high", p.handle.z_high);
    p.handle.thickness = h.Positive("thickness", p.handle.thickness);
    p.handle.width = h.Positive("width", p.handle.width);
  }
  if (shape.Has("stem")) {
    const Fields s = shape.Child("stem");
    s.RejectUnknown({"height", "radius", "foot_radius", "foot_thickness"});
    p.has_stem = true;
    p.stem.height = s.Positive("height", p.stem.height);
    p.stem.radius = s.Positive("radius", p.stem.radius);
    p.stem.foot_radius = s.Positive("foot_radius", p.stem.foot_radius);
    p.stem.foot_thickness = s.Positive("foot_thickness", p.stem.foot_thickness);
  }
  if (shape.Has("bar")) {
    const Fields b = shape.Child("bar");
    b.RejectUnknown({"length", "width", "thickness"});
    p.has_bar = true;
    p.bar_length = b.Positive("length", p.bar_length);
    p.bar_width = b.Positive("width", p.bar_width);
    p.bar_thickness = b.Positive("thickness", p.bar_thickness);
  }
  std::string error;
  if (!p.IsValid(&error)) shape.Fail("", error);
  return p;
}

}  // namespace internal

ObjectSpec LoadObjectSpec(const std::string& path) {
  const internal::Fields f = internal::Fields::Load(path);
  f.RejectUnknown({"name", "description", "shape", "mesh", "density", "mass", "friction",
                   "restitution", "color"});
  ObjectSpec spec;
  spec.file = path;
  spec.name = f.String("name");
  spec.description = f.String("description", "");
  if (f.Has("shape") == f.Has("mesh")) {
    f.Fail("shape", "give exactly one of 'shape' (procedural) or 'mesh'");
  }
  if (f.Has("shape")) {
    const internal::Fields shape = f.Child("shape");
    const std::string type = shape.String("type");
    if (type != "cup") shape.Fail("type", "unknown shape type '" + type + "' (known: cup)");
    spec.shape = ObjectSpec::Shape::kCup;
    spec.cup = internal::ReadCupParams(shape);
  } else {
    const internal::Fields mesh = f.Child("mesh");
    mesh.RejectUnknown({"file", "scale", "pose", "voxel"});
    spec.shape = ObjectSpec::Shape::kMesh;
    std::filesystem::path mesh_path = mesh.String("file");
    if (mesh_path.is_relative()) mesh_path = std::filesystem::path(path).parent_path() / mesh_path;
    spec.mesh_path = mesh_path.string();
    spec.mesh_scale = mesh.Positive("scale", 1.0);
    spec.X_OM = mesh.ReadPose("pose", Pose::Identity());
    spec.voxel = mesh.Positive("voxel", spec.voxel);
    if (spec.voxel < 0.5e-3 || spec.voxel > 0.02) mesh.Fail("voxel", "must be in [0.5 mm, 20 mm]");
  }
  spec.density = f.Positive("density", spec.density);
  if (f.Has("mass")) spec.mass = f.Positive("mass");
  spec.friction = f.Double("friction", spec.friction);
  if (spec.friction < 0) f.Fail("friction", "must be ≥ 0");
  spec.restitution = f.Double("restitution", spec.restitution);
  if (spec.restitution < 0 || spec.restitution > 1) f.Fail("restitution", "must be in [0, 1]");
  spec.color = f.Vector3("color", spec.color);
  if ((spec.color.array() < 0).any() || (spec.color.array() > 1).any()) f.Fail("color", "components must be in [0, 1]");
  return spec;
}

physics::RigidBodyDesc ObjectModel::BodyDesc() const {
  physics::RigidBodyDesc desc;
  desc.collision = geometry.collision;
  desc.mass = mass;
  desc.friction = spec.friction;
  desc.restitution = spec.restitution;
  return desc;
}

std::shared_ptr<const ObjectModel> BuildObjectModel(const ObjectSpec& spec) {
  auto model = std::make_shared<ObjectModel>();
  model->spec = spec;
  const std::string what = spec.file.empty() ? spec.name : spec.file;
  if (spec.shape == ObjectSpec::Shape::kCup) {
    model->geometry = physics::BuildCup(spec.cup, what);
  } else {
    auto mesh = std::make_shared<TriangleMesh>(CleanMesh(LoadMesh(spec.mesh_path, spec.mesh_scale), 1e-7));
    mesh->Transform(spec.X_OM);
    physics::VoxelOptions options;
    options.voxel = spec.voxel;
    model->geometry = physics::DecomposeMesh(mesh, options, what + " (mesh " + spec.mesh_path + ")");
  }
  model->mass = physics::CalcMassProperties(model->geometry.solid, spec.density, 1e-3);
  if (spec.mass > 0) {
    const double scale = spec.mass / model->mass.mass;
    model->mass.mass = spec.mass;
    model->mass.inertia_O *= scale;
  }
  return model;
}

std::shared_ptr<const ObjectModel> LoadObject(const std::string& path) {
  return BuildObjectModel(LoadObjectSpec(path));
}

}  // namespace sagat::scenarios
