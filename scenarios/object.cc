#include "sagat/scenarios/object.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "sagat/common/error.h"
#include "sagat/common/internal/yaml_fields.h"
#include "sagat/common/mesh.h"
#include "sagat/common/mesh_repair.h"

namespace sagat::scenarios {

using ::sagat::internal::YamlFields;

namespace internal {

physics::CupParams ReadCupParams(const YamlFields& shape) {
  shape.RejectUnknown({"type", "bottom_radius", "top_radius", "radius", "height", "wall", "base",
                       "handle", "stem", "bar", "neck", "spout"});
  // every dimension is required, so that a truncated file cannot pass as a default cup
  physics::CupParams p;
  if (!shape.Has("radius") && !(shape.Has("bottom_radius") && shape.Has("top_radius")))
    shape.Fail("radius", "missing: give radius, or bottom_radius and top_radius");
  const double radius = shape.Has("radius") ? shape.Positive("radius") : 0;
  p.bottom_radius = shape.Has("bottom_radius") ? shape.Positive("bottom_radius") : radius;
  p.top_radius = shape.Has("top_radius") ? shape.Positive("top_radius") : radius;
  p.height = shape.Positive("height");
  p.wall = shape.Positive("wall");
  p.base = shape.Positive("base");
  if (shape.Has("handle")) {
    const YamlFields h = shape.Child("handle");
    h.RejectUnknown({"reach", "z_low", "z_high", "thickness", "width"});
    p.has_handle = true;
    p.handle.reach = h.Positive("reach");
    p.handle.z_low = h.Positive("z_low");
    p.handle.z_high = h.Positive("z_high");
    p.handle.thickness = h.Positive("thickness");
    p.handle.width = h.Positive("width");
  }
  if (shape.Has("stem")) {
    const YamlFields s = shape.Child("stem");
    s.RejectUnknown({"height", "radius", "foot_radius", "foot_thickness"});
    p.has_stem = true;
    p.stem.height = s.Positive("height");
    p.stem.radius = s.Positive("radius");
    p.stem.foot_radius = s.Positive("foot_radius");
    p.stem.foot_thickness = s.Positive("foot_thickness");
  }
  if (shape.Has("bar")) {
    const YamlFields b = shape.Child("bar");
    b.RejectUnknown({"length", "width", "thickness"});
    p.has_bar = true;
    p.bar_length = b.Positive("length");
    p.bar_width = b.Positive("width");
    p.bar_thickness = b.Positive("thickness");
  }
  if (shape.Has("neck")) {
    const YamlFields n = shape.Child("neck");
    n.RejectUnknown({"shoulder", "radius", "height"});
    p.has_neck = true;
    p.neck.shoulder = n.Positive("shoulder");
    p.neck.radius = n.Positive("radius");
    p.neck.height = n.Positive("height");
  }
  if (shape.Has("spout")) {
    const YamlFields s = shape.Child("spout");
    s.RejectUnknown({"length", "width", "thickness", "wall_height"});
    p.has_spout = true;
    p.spout.length = s.Positive("length");
    p.spout.width = s.Positive("width");
    p.spout.thickness = s.Positive("thickness");
    p.spout.wall_height = s.Positive("wall_height");
  }
  std::string error;
  if (!p.IsValid(&error)) shape.Fail("", error);
  return p;
}

namespace {

// [qx, qy, qz, qw] under `key` (identity if absent), checked and normalised.
Eigen::Quaterniond ReadOrientation(const YamlFields& f, const std::string& key) {
  if (!f.Has(key)) return Eigen::Quaterniond::Identity();
  const YAML::Node n = f.node()[key];
  if (!n.IsSequence() || n.size() != 4) f.Fail(key, "expected [qx, qy, qz, qw]");
  double c[4];
  for (int i = 0; i < 4; ++i) {
    try {
      c[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      f.Fail(key, "element " + std::to_string(i) + " is not a number");
    }
  }
  try {
    return CheckedUnitQuaternion(QuaternionFromXyzw(c[0], c[1], c[2], c[3]), "");
  } catch (const InputError& e) {
    f.Fail(key, e.what());
  }
}

Eigen::Vector3d PositiveVector3(const YamlFields& f, const std::string& key) {
  const Eigen::Vector3d v = f.Vector3(key);
  if (!(v.array() > 0).all()) {
    std::ostringstream s;
    s << "components must be positive, got [" << v.x() << ", " << v.y() << ", " << v.z() << "]";
    f.Fail(key, s.str());
  }
  return v;
}

bool IsKnownTask(const std::string& task) {
  const auto& known = KnownTasks();
  return std::find(known.begin(), known.end(), task) != known.end();
}

std::string KnownTaskList() {
  std::string list;
  for (const auto& t : KnownTasks()) list += (list.empty() ? "" : ", ") + t;
  return list;
}

std::string PartList(const std::vector<ObjectPart>& parts) {
  std::string list;
  for (const auto& p : parts) list += (list.empty() ? "" : ", ") + p.name;
  return list.empty() ? "none" : list;
}

ObjectPart ReadPart(const YamlFields& f) {
  f.RejectUnknown({"name", "type", "center", "orientation", "half_size", "radius", "half_height"});
  ObjectPart part;
  part.name = f.String("name");
  const std::string type = f.String("type");
  part.X_OP = MakePose(f.Vector3("center"), ReadOrientation(f, "orientation"));
  if (type == "box") {
    part.kind = ObjectPart::Kind::kBox;
    if (f.Has("radius") || f.Has("half_height"))
      f.Fail("type", "a box has half_size, not radius or half_height");
    part.half_size = PositiveVector3(f, "half_size");
  } else if (type == "cylinder") {
    part.kind = ObjectPart::Kind::kCylinder;
    if (f.Has("half_size")) f.Fail("type", "a cylinder has radius and half_height, not half_size");
    const double r = f.Positive("radius");
    part.half_size = Eigen::Vector3d(r, r, f.Positive("half_height"));
  } else {
    f.Fail("type", "unknown part type '" + type + "' (known: box, cylinder)");
  }
  return part;
}

OrientedBox BoxAroundPart(const ObjectPart& part, double margin) {
  OrientedBox box;
  box.X_OB = part.X_OP;
  box.half_size = part.half_size + Eigen::Vector3d::Constant(margin);
  return box;
}

OrientedBox ReadGraspRegion(const YamlFields& f, const std::vector<ObjectPart>& parts) {
  if (f.Has("part")) {
    f.RejectUnknown({"part", "margin"});
    const std::string name = f.String("part");
    const auto it = std::find_if(parts.begin(), parts.end(),
                                 [&](const ObjectPart& p) { return p.name == name; });
    if (it == parts.end())
      f.Fail("part", "unknown part '" + name + "' (parts: " + PartList(parts) + ")");
    const double margin = f.Double("margin", 0.0);
    if (margin < 0) f.Fail("margin", "must be ≥ 0");
    return BoxAroundPart(*it, margin);
  }
  f.RejectUnknown({"center", "half_size", "orientation"});
  OrientedBox box;
  box.X_OB = MakePose(f.Vector3("center"), ReadOrientation(f, "orientation"));
  box.half_size = PositiveVector3(f, "half_size");
  return box;
}

}  // namespace
}  // namespace internal

MeshParts FindMeshParts(const physics::ObjectGeometry& geometry) {
  constexpr double kPi = 3.14159265358979323846;
  MeshParts found;
  const Eigen::AlignedBox3d bounds = geometry.solid.CalcBounds();
  const double h = std::max(kPartCell, bounds.sizes().maxCoeff() / 80);
  const Eigen::Vector3i n = (bounds.sizes() / h).array().ceil().cast<int>().max(1);
  std::vector<uint8_t> solid(static_cast<size_t>(n.x()) * n.y() * n.z(), 0);
  auto at = [&](int i, int j, int k) { return (static_cast<size_t>(k) * n.y() + j) * n.x() + i; };
  auto centre = [&](int i, int j, int k) {
    return Eigen::Vector3d(bounds.min() + h * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
  };
  std::vector<double> winding;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  int count = 0;
  for (int j = 0; j < n.y(); ++j) {
    for (int i = 0; i < n.x(); ++i) {
      const Eigen::Vector3d c = centre(i, j, 0);
      if (geometry.solid.mesh) {
        geometry.solid.mesh->SampleColumn(c.x(), c.y(), c.z(), h, n.z(), &winding);
      }
      for (int k = 0; k < n.z(); ++k) {
        const bool inside =
            geometry.solid.mesh ? winding[k] >= 0.5 : geometry.solid.Contains(centre(i, j, k));
        if (!inside) continue;
        solid[at(i, j, k)] = 1;
        centroid += c.head<2>();
        ++count;
      }
    }
  }
  if (count == 0) return found;
  // the body's axis: through the cavity when there is one, else through the solid's centroid
  found.axis = geometry.cavity.empty()
                   ? Eigen::Vector2d(centroid / count)
                   : Eigen::Vector2d(geometry.cavity.bounds().center().head<2>());
  // the body's radius: the widest ring of the solid that covers most directions round the
  // axis (a handle covers few)
  constexpr int kSectors = 48;
  const int rings = static_cast<int>(std::ceil(bounds.sizes().head<2>().norm() / h)) + 1;
  std::vector<std::vector<uint8_t>> covered(rings, std::vector<uint8_t>(kSectors, 0));
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        if (!solid[at(i, j, k)]) continue;
        const Eigen::Vector2d d = centre(i, j, k).head<2>() - found.axis;
        const int ring = std::min(rings - 1, static_cast<int>(d.norm() / h));
        const double angle = std::atan2(d.y(), d.x()) + kPi;
        covered[ring][std::min(kSectors - 1, static_cast<int>(angle / (2 * kPi) * kSectors))] = 1;
      }
    }
  }
  int body_ring = 0;
  for (int r = 0; r < rings; ++r) {
    const int sectors = std::count(covered[r].begin(), covered[r].end(), 1);
    if (2 * sectors >= kSectors) body_ring = r;
  }
  const double radius = (body_ring + 1) * h;
  // the body: the solid within that radius
  double z_low = std::numeric_limits<double>::infinity(), z_high = -z_low;
  std::vector<int> label(solid.size(), -1);
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        if (!solid[at(i, j, k)]) continue;
        const Eigen::Vector3d c = centre(i, j, k);
        if ((c.head<2>() - found.axis).norm() <= radius) {
          z_low = std::min(z_low, c.z() - 0.5 * h);
          z_high = std::max(z_high, c.z() + 0.5 * h);
        } else if ((c.head<2>() - found.axis).norm() > radius + h) {
          label[at(i, j, k)] = 0;  // outside the body: a handle's candidate
        }
      }
    }
  }
  ObjectPart body;
  body.name = "body";
  body.kind = ObjectPart::Kind::kCylinder;
  body.X_OP.translation() << found.axis.x(), found.axis.y(), 0.5 * (z_low + z_high);
  body.half_size = Eigen::Vector3d(radius, radius, 0.5 * (z_high - z_low));
  found.parts.push_back(body);
  // the handle: the largest connected piece of solid outside the body
  int best = 0, best_size = 0, next = 1;
  for (size_t seed = 0; seed < label.size(); ++seed) {
    if (label[seed] != 0) continue;
    const int id = next++;
    std::vector<size_t> stack = {seed};
    label[seed] = id;
    int size = 0;
    while (!stack.empty()) {
      const size_t v = stack.back();
      stack.pop_back();
      ++size;
      const int i = static_cast<int>(v % n.x()), j = static_cast<int>((v / n.x()) % n.y()),
                k = static_cast<int>(v / (static_cast<size_t>(n.x()) * n.y()));
      const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
      for (const auto& s6 : d) {
        const int ii = i + s6[0], jj = j + s6[1], kk = k + s6[2];
        if (ii < 0 || jj < 0 || kk < 0 || ii >= n.x() || jj >= n.y() || kk >= n.z()) continue;
        if (label[at(ii, jj, kk)] != 0) continue;
        label[at(ii, jj, kk)] = id;
        stack.push_back(at(ii, jj, kk));
      }
    }
    if (size > best_size) best = id, best_size = size;
  }
  // a handle is a real piece of the object, not a burr of the rim
  if (best_size >= std::max(kMinHandleCells, static_cast<int>(kMinHandleFraction * count))) {
    Eigen::AlignedBox3d box;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int k = 0; k < n.z(); ++k) {
      for (int j = 0; j < n.y(); ++j) {
        for (int i = 0; i < n.x(); ++i) {
          if (label[at(i, j, k)] != best) continue;
          const Eigen::Vector3d c = centre(i, j, k);
          box.extend(c - Eigen::Vector3d::Constant(0.5 * h));
          box.extend(c + Eigen::Vector3d::Constant(0.5 * h));
          sum += c.head<2>() - found.axis;
        }
      }
    }
    ObjectPart handle;
    handle.name = "handle";
    handle.X_OP.translation() = box.center();
    handle.half_size = 0.5 * box.sizes();
    found.parts.push_back(handle);
    found.handle_azimuth = std::atan2(sum.y(), sum.x());
    found.has_handle = true;
  }
  if (!geometry.cavity.empty()) {
    // the opening: a disc across the cavity's top
    const Eigen::AlignedBox3d& c = geometry.cavity.bounds();
    ObjectPart opening;
    opening.name = "opening";
    opening.kind = ObjectPart::Kind::kCylinder;
    const double r = 0.25 * (c.sizes().x() + c.sizes().y());
    opening.X_OP.translation() << c.center().x(), c.center().y(), geometry.cavity.rim_z() - 0.002;
    opening.half_size = Eigen::Vector3d(r, r, 0.005);
    found.parts.insert(found.parts.begin() + 1, opening);
  }
  return found;
}

namespace internal {
namespace {

// Fills in parts (from the cup parameters) and the regions a file left out. A mesh's parts
// come from its geometry (FindMeshParts, in BuildObjectModel): until then it is left as it is.
void CompleteParts(ObjectSpec* spec) {
  const std::string what = spec->file.empty() ? spec->name : spec->file;
  if (spec->parts.empty()) {
    if (spec->shape != ObjectSpec::Shape::kCup) return;
    spec->parts = DeriveCupParts(spec->cup);
    spec->parts_derived = true;
  }
  for (const auto& [task, part] : DeriveActionRegions(spec->parts))
    spec->action_region.emplace(task, part);
  for (const auto& [task, box] : DeriveGraspRegions(spec->parts, what))
    spec->grasp_region.emplace(task, box);
  for (const auto& [task, part] : spec->action_region) {
    if (spec->FindPart(part) == nullptr) {
      ThrowInputError(what, "action_region." + task,
                      "unknown part '" + part + "' (parts: " + PartList(spec->parts) + ")");
    }
  }
}

}  // namespace

}  // namespace internal

ObjectSpec LoadObjectSpec(const std::string& path) {
  const YamlFields f = YamlFields::Load(path);
  f.RejectUnknown({"name", "description", "shape", "mesh", "density", "mass", "friction",
                   "restitution", "color", "parts", "action_region", "grasp_region"});
  ObjectSpec spec;
  spec.file = path;
  spec.name = f.String("name");
  spec.description = f.String("description", "");
  if (f.Has("shape") == f.Has("mesh")) {
    f.Fail("shape", "give exactly one of 'shape' (procedural) or 'mesh'");
  }
  if (f.Has("shape")) {
    const YamlFields shape = f.Child("shape");
    const std::string type = shape.String("type");
    if (type != "cup") shape.Fail("type", "unknown shape type '" + type + "' (known: cup)");
    spec.shape = ObjectSpec::Shape::kCup;
    spec.cup = internal::ReadCupParams(shape);
  } else {
    const YamlFields mesh = f.Child("mesh");
    mesh.RejectUnknown({"file", "node", "scale", "units", "place", "pose", "voxel"});
    spec.shape = ObjectSpec::Shape::kMesh;
    std::filesystem::path mesh_path = mesh.String("file");
    if (mesh_path.is_relative()) mesh_path = std::filesystem::path(path).parent_path() / mesh_path;
    spec.mesh_path = mesh_path.lexically_normal().string();
    spec.mesh_node = mesh.String("node", "");
    if (mesh.Has("units") && mesh.Has("scale")) mesh.Fail("units", "give units or scale, not both");
    if (mesh.Has("units")) {
      const std::string units = mesh.String("units");
      const std::map<std::string, double> known = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}};
      const auto it = known.find(units);
      if (it == known.end()) mesh.Fail("units", "unknown units '" + units + "' (known: m, cm, mm)");
      spec.mesh_scale = it->second;
    } else {
      spec.mesh_scale = mesh.Positive("scale", 1.0);
    }
    // a file that gives a pose places the mesh by it; otherwise the mesh is stood on its rest
    const std::string place = mesh.String("place", mesh.Has("pose") ? "pose" : "rest");
    if (place == "rest") {
      if (mesh.Has("pose")) mesh.Fail("pose", "a pose is read only with 'place: pose'");
      spec.mesh_place = ObjectSpec::MeshPlace::kRest;
    } else if (place == "pose") {
      spec.mesh_place = ObjectSpec::MeshPlace::kPose;
      spec.X_OM = mesh.ReadPose("pose", Pose::Identity());
    } else {
      mesh.Fail("place", "unknown placement '" + place + "' (known: rest, pose)");
    }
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
  if ((spec.color.array() < 0).any() || (spec.color.array() > 1).any())
    f.Fail("color", "components must be in [0, 1]");
  // semantic parts, then the regions that name them
  for (const YamlFields& item : f.Items("parts")) {
    ObjectPart part = internal::ReadPart(item);
    if (spec.FindPart(part.name) != nullptr)
      item.Fail("name", "duplicate part '" + part.name + "'");
    spec.parts.push_back(std::move(part));
  }
  if (f.Has("parts") && spec.parts.empty()) f.Fail("parts", "empty list");
  if (spec.parts.empty() && spec.shape == ObjectSpec::Shape::kCup) {
    spec.parts = DeriveCupParts(spec.cup);
    spec.parts_derived = true;
  }
  const bool parts_known = !spec.parts.empty();
  if (f.Has("action_region")) {
    const YamlFields a = f.Child("action_region");
    if (!a.node().IsMap()) f.Fail("action_region", "expected a mapping task: part");
    for (const auto& entry : a.node()) {
      const std::string task = entry.first.Scalar();
      if (!internal::IsKnownTask(task))
        a.Fail(task, "unknown task (known: " + internal::KnownTaskList() + ")");
      const std::string part = a.String(task);
      if (parts_known && spec.FindPart(part) == nullptr) {
        a.Fail(task, "unknown part '" + part + "' (parts: " + internal::PartList(spec.parts) + ")");
      }
      spec.action_region[task] = part;
    }
  }
  if (f.Has("grasp_region")) {
    const YamlFields g = f.Child("grasp_region");
    if (!g.node().IsMap()) f.Fail("grasp_region", "expected a mapping task: box");
    for (const auto& entry : g.node()) {
      const std::string task = entry.first.Scalar();
      if (!internal::IsKnownTask(task))
        g.Fail(task, "unknown task (known: " + internal::KnownTaskList() + ")");
      spec.grasp_region[task] = internal::ReadGraspRegion(g.Child(task), spec.parts);
    }
  }
  internal::CompleteParts(&spec);
  return spec;
}

bool OrientedBox::Contains(const Eigen::Vector3d& p_O) const {
  const Eigen::Vector3d p_B = X_OB.inverse() * p_O;
  return (p_B.cwiseAbs().array() <= half_size.array()).all();
}

bool OrientedBox::IsValid(std::string* error) const {
  if (!(half_size.allFinite() && (half_size.array() > 0).all())) {
    if (error) {
      std::ostringstream s;
      s << "field 'half_size': each must be positive and finite, got [" << half_size.transpose()
        << "]";
      *error = s.str();
    }
    return false;
  }
  if (!X_OB.matrix().allFinite()) {
    if (error) *error = "field 'X_OB': not finite";
    return false;
  }
  return true;
}

bool ObjectPart::Contains(const Eigen::Vector3d& p_O, double margin) const {
  const Eigen::Vector3d p_P = X_OP.inverse() * p_O;
  if (kind == Kind::kBox) {
    return (p_P.cwiseAbs().array() <= (half_size.array() + margin)).all();
  }
  return p_P.head<2>().norm() <= half_size.x() + margin &&
         std::abs(p_P.z()) <= half_size.z() + margin;
}

double ObjectPart::CalcVolume() const {
  if (kind == Kind::kBox) return 8 * half_size.prod();
  return M_PI * half_size.x() * half_size.x() * 2 * half_size.z();
}

Eigen::AlignedBox3d ObjectPart::CalcBounds() const {
  Eigen::AlignedBox3d b;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? half_size.x() : -half_size.x(),
                                 (i & 2) ? half_size.y() : -half_size.y(),
                                 (i & 4) ? half_size.z() : -half_size.z());
    b.extend(X_OP * corner);
  }
  return b;
}

const ObjectPart* ObjectSpec::FindPart(const std::string& part_name) const {
  for (const ObjectPart& p : parts) {
    if (p.name == part_name) return &p;
  }
  return nullptr;
}

const ObjectPart& ObjectSpec::ActionRegionPart(const std::string& task) const {
  const std::string what = file.empty() ? name : file;
  const auto it = action_region.find(task);
  if (it == action_region.end())
    ThrowInputError(what, "action_region." + task, "no action region for task '" + task + "'");
  const ObjectPart* part = FindPart(it->second);
  if (part == nullptr)
    ThrowInputError(what, "action_region." + task,
                    "unknown part '" + it->second + "' (parts: " + internal::PartList(parts) + ")");
  return *part;
}

const OrientedBox& ObjectSpec::GraspRegion(const std::string& task) const {
  const auto it = grasp_region.find(task);
  if (it == grasp_region.end()) {
    ThrowInputError(file.empty() ? name : file, "grasp_region." + task,
                    "no grasp region for task '" + task + "'");
  }
  return it->second;
}

std::vector<ObjectPart> DeriveCupParts(const physics::CupParams& cup) {
  std::vector<ObjectPart> parts;
  const double z0 = cup.has_stem ? cup.stem.height : 0.0;
  const double r_max = std::max(cup.bottom_radius, cup.top_radius);
  auto cylinder = [](const std::string& name, double z_low, double z_high, double r) {
    ObjectPart p;
    p.name = name;
    p.kind = ObjectPart::Kind::kCylinder;
    p.X_OP.translation() = Eigen::Vector3d(0, 0, 0.5 * (z_low + z_high));
    p.half_size = Eigen::Vector3d(r, r, 0.5 * (z_high - z_low));
    return p;
  };
  parts.push_back(cylinder(cup.has_bar ? "bowl" : "body", z0, z0 + cup.height, r_max));
  // the opening: a disc at the mouth (the rim, or the top of a neck)
  const double z_mouth = z0 + cup.CalcRimHeight();
  const double r_mouth = (cup.has_neck ? cup.neck.radius : cup.top_radius) - cup.wall;
  parts.push_back(cylinder("opening", z_mouth - 0.007, z_mouth + 0.003, r_mouth));
  if (cup.has_handle) {
    const physics::HandleParams& h = cup.handle;
    const double r_low =
        cup.bottom_radius + (cup.top_radius - cup.bottom_radius) * h.z_low / cup.height;
    const double r_high =
        cup.bottom_radius + (cup.top_radius - cup.bottom_radius) * h.z_high / cup.height;
    const double x_in = std::min(r_low, r_high);
    const double x_out = 0.5 * (r_low + r_high) + h.reach + 0.5 * h.thickness;
    ObjectPart p;
    p.name = "handle";
    p.X_OP.translation() =
        Eigen::Vector3d(0.5 * (x_in + x_out), 0, z0 + 0.5 * (h.z_low + h.z_high));
    p.half_size = Eigen::Vector3d(0.5 * (x_out - x_in), 0.5 * h.width,
                                  0.5 * (h.z_high - h.z_low + h.thickness));
    parts.push_back(p);
  }
  if (cup.has_bar) {
    ObjectPart p;
    p.name = "handle";
    const double x_in = cup.top_radius;
    const double x_out = cup.top_radius - 0.5 * cup.wall + cup.bar_length;
    p.X_OP.translation() =
        Eigen::Vector3d(0.5 * (x_in + x_out), 0, z0 + cup.height - 0.5 * cup.bar_thickness);
    p.half_size =
        Eigen::Vector3d(0.5 * (x_out - x_in), 0.5 * cup.bar_width, 0.5 * cup.bar_thickness);
    parts.push_back(p);
  }
  if (cup.has_stem) parts.push_back(cylinder("stem", 0, z0, cup.stem.foot_radius));
  if (cup.has_neck) {
    parts.push_back(cylinder("neck", z0 + cup.height, z_mouth, cup.top_radius));
  }
  if (cup.has_spout) {
    const physics::SpoutParams& s = cup.spout;
    ObjectPart p;
    p.name = "spout";
    const double x_in = cup.top_radius, x_out = cup.top_radius + s.length;
    p.X_OP.translation() = Eigen::Vector3d(-0.5 * (x_in + x_out), 0,
                                           z0 + cup.height + 0.5 * (s.wall_height - s.thickness));
    p.half_size = Eigen::Vector3d(0.5 * s.length, 0.5 * s.width + s.thickness,
                                  0.5 * (s.wall_height + s.thickness));
    parts.push_back(p);
  }
  return parts;
}

std::map<std::string, std::string> DeriveActionRegions(const std::vector<ObjectPart>& parts) {
  auto has = [&](const std::string& name) {
    return std::any_of(parts.begin(), parts.end(),
                       [&](const ObjectPart& p) { return p.name == name; });
  };
  const std::string body = has("body") ? "body" : (has("bowl") ? "bowl" : "");
  std::map<std::string, std::string> regions;
  if (has("opening")) regions["pour"] = "opening";
  if (!body.empty()) regions["shake"] = body;
  if (has("handle"))
    regions["handover"] = "handle";
  else if (!body.empty())
    regions["handover"] = body;
  return regions;
}

std::map<std::string, OrientedBox> DeriveGraspRegions(const std::vector<ObjectPart>& parts,
                                                      const std::string& what) {
  const ObjectPart* body = nullptr;
  const ObjectPart* handle = nullptr;
  Eigen::AlignedBox3d all;
  for (const ObjectPart& p : parts) {
    if (p.name == "body" || p.name == "bowl") body = &p;
    if (p.name == "handle") handle = &p;
    all.extend(p.CalcBounds());
  }
  if (body == nullptr)
    ThrowInputError(what, "parts",
                    "no 'body' or 'bowl' part to derive grasp regions from (parts: " +
                        internal::PartList(parts) + ")");
  constexpr double kMargin = 0.01;
  const Eigen::AlignedBox3d b = body->CalcBounds();
  OrientedBox whole;
  whole.X_OB.translation() = b.center();
  whole.half_size = 0.5 * b.sizes() + Eigen::Vector3d::Constant(kMargin);
  std::map<std::string, OrientedBox> regions;
  const OrientedBox hold = handle ? internal::BoxAroundPart(*handle, kMargin) : whole;
  regions["pour"] = hold;
  regions["shake"] = hold;
  OrientedBox handover;
  if (handle != nullptr) {
    // the body away from the handle: x from −(r + margin) to 0.3 r
    const double r = 0.5 * b.sizes().x();
    const double x_low = b.min().x() - kMargin, x_high = b.center().x() + 0.3 * r;
    handover.X_OB.translation() << 0.5 * (x_low + x_high), b.center().y(), b.center().z();
    handover.half_size << 0.5 * (x_high - x_low), 0.5 * b.sizes().y() + kMargin,
        0.5 * b.sizes().z() + kMargin;
  } else {
    // the top of the object (its rim or neck); the receiver takes the body below, clear of
    // the pads by kReceiverGap, and needs at least kMinReceiverHeight of it
    const double z_high = all.max().z();
    const double z_low =
        z_high - std::max(kHandoverBandFraction * all.sizes().z(), kMinHandoverBand);
    if (z_low - kReceiverGap - b.min().z() < kMinReceiverHeight) return regions;  // no handover
    handover.X_OB.translation() << b.center().x(), b.center().y(), 0.5 * (z_low + z_high + kMargin);
    handover.half_size << 0.5 * b.sizes().x() + kMargin, 0.5 * b.sizes().y() + kMargin,
        0.5 * (z_high + kMargin - z_low);
  }
  regions["handover"] = handover;
  return regions;
}

physics::RigidBodyDesc ObjectModel::BodyDesc() const {
  physics::RigidBodyDesc desc;
  desc.collision = geometry.collision;
  desc.mass = mass;
  desc.friction = spec.friction;
  desc.restitution = spec.restitution;
  return desc;
}

namespace {

// Refuses an object larger than kMaxObjectSize: its grids (voxels, mass) would take minutes.
void CheckObjectSize(const Eigen::AlignedBox3d& bounds, const std::string& what,
                     const std::string& field) {
  const double size = bounds.sizes().maxCoeff();
  if (!(size <= kMaxObjectSize)) {
    std::ostringstream s;
    s << "the object is " << size << " m across, over the limit of " << kMaxObjectSize
      << " m (a mesh in millimetres read as metres? set mesh.units)";
    ThrowInputError(what, field, s.str());
  }
}

// The object frame from the mesh frame: the file's pose, or the mesh's rest on a plane.
Pose PlaceMesh(const ObjectSpec& spec, const TriangleMesh& mesh, physics::RestPose* rest) {
  const std::string what = spec.file.empty() ? spec.name : spec.file;
  if (spec.mesh_place == ObjectSpec::MeshPlace::kRest) {
    // the centre of mass on a coarse grid is enough to tell the stable faces
    physics::SolidDescription solid;
    solid.mesh =
        std::make_shared<const physics::MeshSolid>(std::make_shared<const TriangleMesh>(mesh));
    const double cell = std::max(1e-3, mesh.CalcBounds().sizes().maxCoeff() / 100);
    const Eigen::Vector3d com = physics::CalcMassProperties(solid, 1.0, cell).com_O;
    *rest = physics::FindRestPose(mesh, com, what + " (mesh " + spec.mesh_path + ")");
    return rest->X_OM;
  }
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& v : mesh.vertices) lowest = std::min(lowest, (spec.X_OM * v).z());
  constexpr double kBelowBaseTolerance = 1e-3;  // m
  if (lowest < -kBelowBaseTolerance) {
    std::ostringstream s;
    s << "with this pose the mesh reaches z = " << 100 * lowest
      << " cm, below the base plane z = 0 it must stand on; use 'place: rest' or move it up";
    ThrowInputError(what, "mesh.pose", s.str());
  }
  return spec.X_OM;
}

}  // namespace

std::shared_ptr<const ObjectModel> BuildObjectModel(const ObjectSpec& spec) {
  auto model = std::make_shared<ObjectModel>();
  model->spec = spec;
  const std::string what = spec.file.empty() ? spec.name : spec.file;
  if (spec.shape == ObjectSpec::Shape::kCup) {
    model->geometry = physics::BuildCup(spec.cup, what);
    CheckObjectSize(model->geometry.solid.CalcBounds(), what, "shape");
  } else {
    const TriangleMesh repaired = RepairMesh(
        LoadMesh(spec.mesh_path, spec.mesh_scale, spec.mesh_node), 1e-7, &model->mesh_diagnosis);
    if (!repaired.empty()) CheckObjectSize(repaired.CalcBounds(), what, "mesh.scale");
    model->spec.X_OM = PlaceMesh(spec, repaired, &model->rest);
    physics::VoxelOptions options;
    options.voxel = spec.voxel;
    auto decompose = [&] {
      auto mesh = std::make_shared<TriangleMesh>(repaired);
      mesh->Transform(model->spec.X_OM);
      model->geometry =
          physics::DecomposeMesh(mesh, options, what + " (mesh " + spec.mesh_path + ")");
    };
    decompose();
    if (spec.parts.empty()) {
      MeshParts found = FindMeshParts(model->geometry);
      // a mesh stood on its rest is turned about its body's axis so that its handle points
      // along +x, as the object frame has it, and its parts found again
      constexpr double kAlignedHandle = 0.5 * 3.14159265358979323846 / 180;  // rad
      if (spec.mesh_place == ObjectSpec::MeshPlace::kRest && found.has_handle &&
          (std::abs(found.handle_azimuth) > kAlignedHandle ||
           found.axis.norm() > 0.5 * spec.voxel)) {
        Pose turn = Pose::Identity();
        turn.linear() =
            Eigen::AngleAxisd(-found.handle_azimuth, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        turn.translation() = -(turn.linear() * Eigen::Vector3d(found.axis.x(), found.axis.y(), 0));
        model->spec.X_OM = turn * model->spec.X_OM;
        decompose();
        found = FindMeshParts(model->geometry);
      }
      model->spec.parts = std::move(found.parts);
      model->spec.parts_derived = true;
    }
  }
  model->mass = physics::CalcMassProperties(model->geometry.solid, spec.density, 1e-3);
  if (spec.mass > 0) {
    const double scale = spec.mass / model->mass.mass;
    model->mass.mass = spec.mass;
    model->mass.inertia_O *= scale;
  }
  internal::CompleteParts(&model->spec);
  return model;
}

std::shared_ptr<const ObjectModel> LoadObject(const std::string& path) {
  return BuildObjectModel(LoadObjectSpec(path));
}

}  // namespace sagat::scenarios
