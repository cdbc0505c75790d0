#include "sagat/physics/geometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sagat/common/error.h"

namespace sagat::physics {
namespace {

constexpr double kPi = 3.14159265358979323846;
// overlap between neighbouring boxes of a ring, so that their union has no seams (m)
constexpr double kRingOverlap = 0.5e-3;

// Surface of revolution of a closed polygon in the (r, z) half-plane; vertices on the axis
// (r = 0) become poles. Returns a closed mesh with outward-facing triangles.
TriangleMesh RevolvePolygon(const std::vector<Eigen::Vector2d>& polygon, int segments) {
  TriangleMesh mesh;
  const int n = static_cast<int>(polygon.size());
  std::vector<int> first(n);
  std::vector<bool> pole(n);
  for (int i = 0; i < n; ++i) {
    const double r = std::max(0.0, polygon[i].x());
    const double z = polygon[i].y();
    first[i] = static_cast<int>(mesh.vertices.size());
    pole[i] = r < 1e-12;
    if (pole[i]) {
      mesh.vertices.emplace_back(0, 0, z);
    } else {
      for (int k = 0; k < segments; ++k) {
        const double phi = 2 * kPi * k / segments;
        mesh.vertices.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
      }
    }
  }
  auto at = [&](int i, int k) { return pole[i] ? first[i] : first[i] + (k % segments); };
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if (pole[i] && pole[j]) continue;
    for (int k = 0; k < segments; ++k) {
      const int a = at(i, k), b = at(i, k + 1), c = at(j, k + 1), d = at(j, k);
      if (!pole[i]) mesh.triangles.emplace_back(a, b, c);
      if (!pole[j]) mesh.triangles.emplace_back(a, c, d);
    }
  }
  // orient outward
  double signed_volume = 0;
  for (const auto& t : mesh.triangles) {
    signed_volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  if (signed_volume < 0) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  }
  return mesh;
}

Eigen::Vector2d Normal(const WallSegment& w) {
  const Eigen::Vector2d d = (w.b - w.a).normalized();
  return Eigen::Vector2d(-d.y(), d.x());
}

void CheckSegment(const WallSegment& w, size_t index) {
  const std::string field = "walls[" + std::to_string(index) + "]";
  if (!w.a.allFinite() || !w.b.allFinite() || (w.b - w.a).norm() < 1e-6) {
    ThrowInputError("", field, "a wall segment needs two distinct finite (r, z) ends");
  }
  if (!(w.thickness > 0) || !std::isfinite(w.thickness)) {
    std::ostringstream s;
    s << "thickness must be positive, got " << w.thickness;
    ThrowInputError("", field, s.str());
  }
  if (w.a.x() < 0 || w.b.x() < 0) ThrowInputError("", field, "radii must be ≥ 0");
}

}  // namespace

bool BoxPiece::Contains(const Eigen::Vector3d& p_O) const {
  const Eigen::Vector3d p_B = X_OB.inverse() * p_O;
  return (p_B.cwiseAbs().array() <= half_extents.array()).all();
}

TriangleMesh BoxPiece::ToMesh() const {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    m.vertices.push_back(X_OB * corner.cwiseProduct(half_extents));
  }
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) m.triangles.emplace_back(f[0], f[1], f[2]);
  return m;
}

bool WallSegment::Contains(const Eigen::Vector3d& p_O) const {
  const Eigen::Vector2d q(std::hypot(p_O.x(), p_O.y()), p_O.z());
  const Eigen::Vector2d d = b - a;
  const double length = d.norm();
  const double s = (q - a).dot(d) / length;
  if (s < 0 || s > length) return false;
  return std::abs((q - a).dot(Normal(*this))) <= 0.5 * thickness;
}

Cavity Cavity::Revolved(std::vector<double> z, std::vector<double> radius) {
  SAGAT_DEMAND(z.size() == radius.size() && z.size() >= 2);
  for (size_t i = 1; i < z.size(); ++i) SAGAT_DEMAND(z[i] > z[i - 1]);
  Cavity c;
  c.kind_ = Kind::kRevolved;
  c.floor_z_ = z.front();
  c.rim_z_ = z.back();
  const double r_max = *std::max_element(radius.begin(), radius.end());
  c.bounds_ = Eigen::AlignedBox3d(Eigen::Vector3d(-r_max, -r_max, c.floor_z_),
                                  Eigen::Vector3d(r_max, r_max, c.rim_z_));
  c.z_ = std::move(z);
  c.radius_ = std::move(radius);
  return c;
}

Cavity Cavity::Voxels(const Eigen::Vector3d& origin, double voxel, const Eigen::Vector3i& dims,
                      std::vector<uint8_t> occupied) {
  SAGAT_DEMAND(static_cast<long>(occupied.size()) ==
               static_cast<long>(dims.x()) * dims.y() * dims.z());
  Cavity c;
  c.kind_ = Kind::kVoxels;
  c.origin_ = origin;
  c.voxel_ = voxel;
  c.dims_ = dims;
  c.occupied_ = std::move(occupied);
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i) {
        if (!c.occupied_[(static_cast<size_t>(k) * dims.y() + j) * dims.x() + i]) continue;
        const Eigen::Vector3d lo = origin + voxel * Eigen::Vector3d(i, j, k);
        c.bounds_.extend(lo);
        c.bounds_.extend(lo + Eigen::Vector3d::Constant(voxel));
      }
    }
  }
  if (!c.bounds_.isEmpty()) {
    c.floor_z_ = c.bounds_.min().z();
    c.rim_z_ = c.bounds_.max().z();
  }
  return c;
}

bool Cavity::Contains(const Eigen::Vector3d& p_O) const {
  switch (kind_) {
    case Kind::kNone:
      return false;
    case Kind::kRevolved: {
      if (p_O.z() < z_.front() || p_O.z() > z_.back()) return false;
      const auto upper = std::upper_bound(z_.begin(), z_.end(), p_O.z());
      const size_t i = std::min<size_t>(static_cast<size_t>(upper - z_.begin()), z_.size() - 1);
      const double s = (p_O.z() - z_[i - 1]) / (z_[i] - z_[i - 1]);
      const double r = (1 - s) * radius_[i - 1] + s * radius_[i];
      return p_O.x() * p_O.x() + p_O.y() * p_O.y() <= r * r;
    }
    case Kind::kVoxels: {
      const Eigen::Vector3d cell = (p_O - origin_) / voxel_;
      const Eigen::Vector3i index = cell.array().floor().cast<int>();
      if ((index.array() < 0).any() || (index.array() >= dims_.array()).any()) return false;
      return occupied_[(static_cast<size_t>(index.z()) * dims_.y() + index.y()) * dims_.x() +
                       index.x()] != 0;
    }
  }
  return false;
}

double Cavity::CalcVolume() const {
  switch (kind_) {
    case Kind::kNone:
      return 0;
    case Kind::kRevolved: {
      double volume = 0;
      for (size_t i = 1; i < z_.size(); ++i) {
        const double r0 = radius_[i - 1], r1 = radius_[i];
        volume += kPi * (z_[i] - z_[i - 1]) * (r0 * r0 + r0 * r1 + r1 * r1) / 3;
      }
      return volume;
    }
    case Kind::kVoxels:
      return std::count(occupied_.begin(), occupied_.end(), 1) * voxel_ * voxel_ * voxel_;
  }
  return 0;
}

bool SolidDescription::Contains(const Eigen::Vector3d& p_O) const {
  for (const auto& w : walls) {
    if (w.Contains(p_O)) return true;
  }
  for (const auto& b : boxes) {
    if (b.Contains(p_O)) return true;
  }
  return mesh && mesh->Contains(p_O);
}

Eigen::AlignedBox3d SolidDescription::CalcBounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& w : walls) {
    const double r = std::max(w.a.x(), w.b.x()) + w.thickness;
    const double z0 = std::min(w.a.y(), w.b.y()) - w.thickness;
    const double z1 = std::max(w.a.y(), w.b.y()) + w.thickness;
    box.extend(Eigen::Vector3d(-r, -r, z0));
    box.extend(Eigen::Vector3d(r, r, z1));
  }
  for (const auto& b : boxes) box.extend(b.ToMesh().CalcBounds());
  if (mesh) box.extend(mesh->bounds());
  return box;
}

RigidMassProperties CalcMassProperties(const SolidDescription& solid, double density, double cell) {
  RigidMassProperties props;
  if (solid.mesh && solid.mesh_is_simple && solid.walls.empty() && solid.boxes.empty()) {
    const MassProperties m = sagat::CalcMassProperties(solid.mesh->mesh(), "mesh");
    props.mass = density * m.volume;
    props.com_O = m.centroid;
    props.inertia_O = density * m.inertia;
    return props;
  }
  // midpoint rule on a grid over the bounds
  const Eigen::AlignedBox3d bounds = solid.CalcBounds();
  const Eigen::Vector3i n =
      ((bounds.max() - bounds.min()) / cell).array().ceil().cast<int>().max(1);
  const double dv = cell * cell * cell;
  double mass = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  const bool mesh_only = solid.mesh && solid.walls.empty() && solid.boxes.empty();
  if (mesh_only) {
    // the winding number along one ray per column
    std::vector<double> winding;
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const Eigen::Vector2d xy =
            bounds.min().head<2>() + cell * Eigen::Vector2d(i + 0.5, j + 0.5);
        const double z0 = bounds.min().z() + 0.5 * cell;
        solid.mesh->SampleColumn(xy.x(), xy.y(), z0, cell, n.z(), &winding);
        for (int k = 0; k < n.z(); ++k) {
          if (winding[k] < 0.5) continue;
          const Eigen::Vector3d p(xy.x(), xy.y(), z0 + cell * k);
          mass += dv;
          first += dv * p;
          second += dv * p * p.transpose();
        }
      }
    }
  } else {
    for (int k = 0; k < n.z(); ++k) {
      for (int j = 0; j < n.y(); ++j) {
        for (int i = 0; i < n.x(); ++i) {
          const Eigen::Vector3d p =
              bounds.min() + cell * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
          if (!solid.Contains(p)) continue;
          mass += dv;
          first += dv * p;
          second += dv * p * p.transpose();
        }
      }
    }
  }
  if (!(mass > 0)) ThrowInputError("", "shape", "the solid encloses no volume");
  props.com_O = first / mass;
  Eigen::Matrix3d second_c = second - mass * props.com_O * props.com_O.transpose();
  // each cell's own inertia (cell²/6 per unit mass about its centre, as a cube)
  second_c += mass * cell * cell / 12.0 * Eigen::Matrix3d::Identity();
  props.inertia_O = density * (second_c.trace() * Eigen::Matrix3d::Identity() - second_c);
  props.mass = density * mass;
  return props;
}

ObjectGeometry BuildRevolvedObject(const std::vector<WallSegment>& walls,
                                   const std::vector<BoxPiece>& boxes,
                                   const std::vector<double>& cavity_z,
                                   const std::vector<double>& cavity_radius,
                                   const RevolveOptions& options) {
  ObjectGeometry g;
  for (size_t index = 0; index < walls.size(); ++index) {
    const WallSegment& w = walls[index];
    CheckSegment(w, index);
    // discs need few wedges: they overlap near the axis anyway
    const bool disc = std::min(w.a.x(), w.b.x()) < 1e-9;
    const int n = disc ? options.disc_segments : options.collision_segments;
    const Eigen::Vector2d d = (w.b - w.a).normalized();
    const Eigen::Vector2d nrm = Normal(w);
    const double length = (w.b - w.a).norm();
    const Eigen::Vector2d mid = 0.5 * (w.a + w.b);
    // the widest radius the ring reaches sets the tangential half-width of its boxes
    const double r_max = std::max(w.a.x(), w.b.x()) + 0.5 * w.thickness * std::abs(nrm.x());
    const double half_width = r_max * std::tan(kPi / n) + kRingOverlap;
    // A flat disc's wedges reach past the axis: ending on it, every wedge's nearest face at the
    // axis would be its end, so a particle pressed there was pushed sideways by all of them at
    // once and sank through the disc.
    const bool flat_disc = disc && std::abs(d.y()) < 1e-9;
    const double past_axis = flat_disc ? half_width : 0.0;
    for (int k = 0; k < n; ++k) {
      const double phi = 2 * kPi * (k + 0.5) / n;
      const Eigen::Vector3d e_r(std::cos(phi), std::sin(phi), 0);
      const Eigen::Vector3d e_t(-std::sin(phi), std::cos(phi), 0);
      const Eigen::Vector3d e_z = Eigen::Vector3d::UnitZ();
      BoxPiece box;
      box.X_OB.linear().col(0) = nrm.x() * e_r + nrm.y() * e_z;
      box.X_OB.linear().col(1) = -e_t;
      box.X_OB.linear().col(2) = d.x() * e_r + d.y() * e_z;
      if (box.X_OB.linear().determinant() < 0) box.X_OB.linear().col(1) = e_t;
      box.X_OB.translation() = (mid.x() - 0.5 * past_axis) * e_r + mid.y() * e_z;
      box.half_extents = Eigen::Vector3d(0.5 * w.thickness, half_width, 0.5 * (length + past_axis));
      g.collision.push_back(box);
    }
    const std::vector<Eigen::Vector2d> rectangle = {
        w.a - 0.5 * w.thickness * nrm, w.b - 0.5 * w.thickness * nrm, w.b + 0.5 * w.thickness * nrm,
        w.a + 0.5 * w.thickness * nrm};
    g.visual.push_back(RevolvePolygon(rectangle, options.visual_segments));
  }
  for (const auto& box : boxes) {
    if (!(box.half_extents.array() > 0).all()) {
      ThrowInputError("", "boxes", "box half extents must be positive");
    }
    g.collision.push_back(box);
    g.visual.push_back(box.ToMesh());
  }
  if (!cavity_z.empty()) g.cavity = Cavity::Revolved(cavity_z, cavity_radius);
  g.solid.walls = walls;
  g.solid.boxes = boxes;
  return g;
}

namespace {

// A solid voxel grid over a mesh's bounds, one voxel of margin around them.
struct VoxelGrid {
  Eigen::Vector3d origin;
  double voxel = 0;
  Eigen::Vector3i dims;
  std::vector<uint8_t> solid;
  size_t at(int i, int j, int k) const {
    return (static_cast<size_t>(k) * dims.y() + j) * dims.x() + i;
  }
};

// The voxels holding at least one inside sample (w ≥ ½) of a supersampled column scan.
VoxelGrid VoxelizeSolid(const MeshSolid& solid, const VoxelOptions& options,
                        const std::string& what, double* max_winding) {
  VoxelGrid grid;
  grid.voxel = options.voxel;
  const double voxel = grid.voxel;
  const int ss = std::max(1, options.supersampling);
  const double fine = voxel / ss;
  const Eigen::AlignedBox3d& bounds = solid.bounds();
  grid.origin = bounds.min() - Eigen::Vector3d::Constant(voxel);
  const Eigen::Vector3d& origin = grid.origin;
  const Eigen::Vector3d cells = ((bounds.max() - origin) / voxel).array().ceil() + 1;
  if (!(cells.prod() * ss * ss * ss <= kMaxVoxelSamples)) {
    std::ostringstream s;
    s << "a " << voxel << " m voxel grid over the mesh needs " << cells.prod() * ss * ss * ss
      << " samples, over the limit of " << kMaxVoxelSamples << "; give a larger mesh.voxel";
    ThrowInputError(what, "mesh.voxel", s.str());
  }
  grid.dims = cells.cast<int>();
  const Eigen::Vector3i& dims = grid.dims;
  grid.solid.assign(static_cast<size_t>(dims.x()) * dims.y() * dims.z(), 0);
  // samples are nudged off the voxel lattice, where tessellated meshes put their vertices
  const double nudge = 0.0137 * fine;
  const int samples = dims.z() * ss;
  std::vector<double> winding;
  *max_winding = 0;
  for (int fj = 0; fj < dims.y() * ss; ++fj) {
    for (int fi = 0; fi < dims.x() * ss; ++fi) {
      const double x = origin.x() + (fi + 0.5) * fine + nudge;
      const double y = origin.y() + (fj + 0.5) * fine + 0.61 * nudge;
      solid.SampleColumn(x, y, origin.z() + 0.5 * fine, fine, samples, &winding);
      for (int fk = 0; fk < samples; ++fk) {
        *max_winding = std::max(*max_winding, winding[fk]);
        if (winding[fk] >= 0.5) grid.solid[grid.at(fi / ss, fj / ss, fk / ss)] = 1;
      }
    }
  }
  return grid;
}

// A greedy merge of the solid voxels into boxes: grow along x, then y, then z.
std::vector<BoxPiece> MergeIntoBoxes(const VoxelGrid& grid) {
  const Eigen::Vector3i& dims = grid.dims;
  std::vector<BoxPiece> boxes;
  std::vector<uint8_t> used(grid.solid.size(), 0);
  auto free_solid = [&](int i, int j, int k) {
    return grid.solid[grid.at(i, j, k)] && !used[grid.at(i, j, k)];
  };
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i) {
        if (!free_solid(i, j, k)) continue;
        int i1 = i;
        while (i1 + 1 < dims.x() && free_solid(i1 + 1, j, k)) ++i1;
        int j1 = j;
        auto row_free = [&](int jj, int kk) {
          for (int ii = i; ii <= i1; ++ii) {
            if (!free_solid(ii, jj, kk)) return false;
          }
          return true;
        };
        while (j1 + 1 < dims.y() && row_free(j1 + 1, k)) ++j1;
        int k1 = k;
        auto slab_free = [&](int kk) {
          for (int jj = j; jj <= j1; ++jj) {
            if (!row_free(jj, kk)) return false;
          }
          return true;
        };
        while (k1 + 1 < dims.z() && slab_free(k1 + 1)) ++k1;
        for (int kk = k; kk <= k1; ++kk) {
          for (int jj = j; jj <= j1; ++jj) {
            for (int ii = i; ii <= i1; ++ii) used[grid.at(ii, jj, kk)] = 1;
          }
        }
        BoxPiece box;
        const Eigen::Vector3d lo = grid.origin + grid.voxel * Eigen::Vector3d(i, j, k);
        const Eigen::Vector3d hi =
            grid.origin + grid.voxel * Eigen::Vector3d(i1 + 1, j1 + 1, k1 + 1);
        box.X_OB.translation() = 0.5 * (lo + hi);
        box.half_extents = 0.5 * (hi - lo);
        boxes.push_back(box);
      }
    }
  }
  return boxes;
}

// The cavity voxels: empty, with solid below and solid along ±x and ±y in their layer.
std::vector<uint8_t> FindCavityVoxels(const VoxelGrid& grid) {
  const Eigen::Vector3i& dims = grid.dims;
  std::vector<uint8_t> cavity(grid.solid.size(), 0);
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i) {
        if (grid.solid[grid.at(i, j, k)]) continue;
        auto hit = [&](int di, int dj, int dk) {
          for (int ii = i + di, jj = j + dj, kk = k + dk;
               ii >= 0 && jj >= 0 && kk >= 0 && ii < dims.x() && jj < dims.y() && kk < dims.z();
               ii += di, jj += dj, kk += dk) {
            if (grid.solid[grid.at(ii, jj, kk)]) return true;
          }
          return false;
        };
        if (hit(0, 0, -1) && hit(1, 0, 0) && hit(-1, 0, 0) && hit(0, 1, 0) && hit(0, -1, 0)) {
          cavity[grid.at(i, j, k)] = 1;
        }
      }
    }
  }
  return cavity;
}

}  // namespace

ObjectGeometry DecomposeMesh(std::shared_ptr<const TriangleMesh> mesh, const VoxelOptions& options,
                             const std::string& what) {
  if (!mesh || mesh->empty()) ThrowInputError(what, "", "mesh is empty");
  auto solid = std::make_shared<const MeshSolid>(mesh);
  // a loop in the open wider than a few voxels is no seam: the winding number would fill it
  const double widest_open_loop = std::max(kMaxExposedLoop, 4 * options.voxel);
  for (const MeshSolid::OpenLoop& loop : solid->OpenLoops()) {
    if (loop.winding_at_centre >= kBuriedLoopWinding || 2 * loop.radius <= widest_open_loop) {
      continue;
    }
    std::ostringstream s;
    s.precision(3);
    s << "the mesh has an open boundary loop " << 200 * loop.radius << " cm across at ("
      << 100 * loop.centre.x() << ", " << 100 * loop.centre.y() << ", " << 100 * loop.centre.z()
      << ") cm that no solid covers: a surface without wall thickness, or a hole wider than "
      << 100 * widest_open_loop
      << " cm; it can hold no liquid (give the walls thickness, or close the hole)";
    ThrowInputError(what, "", s.str());
  }
  double max_winding = 0;
  VoxelGrid grid = VoxelizeSolid(*solid, options, what, &max_winding);
  ObjectGeometry g;
  g.collision = MergeIntoBoxes(grid);
  if (g.collision.empty()) {
    ThrowInputError(what, "",
                    "the mesh encloses no solid a voxel can see: its winding number stays below "
                    "1/2 everywhere (a single surface without wall thickness, or thinner than "
                    "the voxel)");
  }
  if (options.find_cavity) {
    std::vector<uint8_t> cavity = FindCavityVoxels(grid);
    g.cavity = Cavity::Voxels(grid.origin, grid.voxel, grid.dims, std::move(cavity));
  }
  g.visual.push_back(*mesh);
  // overlapping shells (w ≥ 3/2 somewhere) would count twice in the surface integrals
  g.solid.mesh_is_simple = solid->closed() && max_winding < 1.5;
  g.solid.mesh_max_winding = max_winding;
  if (g.solid.mesh_is_simple) sagat::CalcMassProperties(*mesh, what);  // throws if degenerate
  g.solid.mesh = std::move(solid);
  return g;
}

}  // namespace sagat::physics
