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
  if (mesh) {
    // ray parity along +z, from a point nudged off the axes of the mesh's tessellation
    const Eigen::Vector2d q(p_O.x() + 1.37e-9, p_O.y() + 0.71e-9);
    int crossings = 0;
    for (const auto& t : mesh->triangles) {
      const Eigen::Vector3d& a = mesh->vertices[t[0]];
      const Eigen::Vector3d& b = mesh->vertices[t[1]];
      const Eigen::Vector3d& c = mesh->vertices[t[2]];
      const double d = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
      if (std::abs(d) < 1e-18) continue;
      const double u = ((b.x() - q.x()) * (c.y() - q.y()) - (c.x() - q.x()) * (b.y() - q.y())) / d;
      const double v = ((c.x() - q.x()) * (a.y() - q.y()) - (a.x() - q.x()) * (c.y() - q.y())) / d;
      const double w = 1 - u - v;
      if (u < 0 || v < 0 || w < 0) continue;
      if (u * a.z() + v * b.z() + w * c.z() > p_O.z()) ++crossings;
    }
    if (crossings % 2 == 1) return true;
  }
  return false;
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
  if (mesh) box.extend(mesh->CalcBounds());
  return box;
}

RigidMassProperties CalcMassProperties(const SolidDescription& solid, double density, double cell) {
  RigidMassProperties props;
  if (solid.mesh && solid.walls.empty() && solid.boxes.empty()) {
    const MassProperties m = sagat::CalcMassProperties(*solid.mesh, "mesh");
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
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const Eigen::Vector3d p = bounds.min() + cell * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        if (!solid.Contains(p)) continue;
        mass += dv;
        first += dv * p;
        second += dv * p * p.transpose();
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
      box.X_OB.translation() = mid.x() * e_r + mid.y() * e_z;
      box.half_extents = Eigen::Vector3d(0.5 * w.thickness, half_width, 0.5 * length);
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

// Vertical-ray parity voxeliser: for each column centre (x, y) the sorted heights at which the
// surface is crossed.
std::vector<double> ColumnCrossings(const TriangleMesh& mesh, const std::vector<int>& candidates,
                                    double x, double y) {
  std::vector<double> hits;
  for (const int index : candidates) {
    const auto& t = mesh.triangles[index];
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const double d = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(d) < 1e-20) continue;
    const double u = ((b.x() - x) * (c.y() - y) - (c.x() - x) * (b.y() - y)) / d;
    const double v = ((c.x() - x) * (a.y() - y) - (a.x() - x) * (c.y() - y)) / d;
    const double w = 1 - u - v;
    if (u < 0 || v < 0 || w < 0) continue;
    hits.push_back(u * a.z() + v * b.z() + w * c.z());
  }
  std::sort(hits.begin(), hits.end());
  return hits;
}

}  // namespace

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

// The voxels holding at least one inside sample of a supersampled column scan.
VoxelGrid VoxelizeSolid(const TriangleMesh& mesh, const VoxelOptions& options) {
  VoxelGrid grid;
  grid.voxel = options.voxel;
  const double voxel = grid.voxel;
  const int ss = std::max(1, options.supersampling);
  const double fine = voxel / ss;
  Eigen::AlignedBox3d bounds = mesh.CalcBounds();
  grid.origin = bounds.min() - Eigen::Vector3d::Constant(voxel);
  const Eigen::Vector3d& origin = grid.origin;
  grid.dims = ((bounds.max() - origin) / voxel).array().ceil().cast<int>() + 1;
  const Eigen::Vector3i& dims = grid.dims;
  grid.solid.assign(static_cast<size_t>(dims.x()) * dims.y() * dims.z(), 0);

  // bin triangles by the fine columns their xy bounds touch
  const Eigen::Vector2i fine_dims(dims.x() * ss, dims.y() * ss);
  std::vector<std::vector<int>> bins(static_cast<size_t>(fine_dims.x()) * fine_dims.y());
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    Eigen::AlignedBox2d box;
    for (int k = 0; k < 3; ++k) box.extend(mesh.vertices[mesh.triangles[t][k]].head<2>());
    const Eigen::Vector2d lo = (box.min() - origin.head<2>()) / fine;
    const Eigen::Vector2d hi = (box.max() - origin.head<2>()) / fine;
    for (int j = std::max(0, static_cast<int>(std::floor(lo.y() - 0.5)));
         j <= std::min(fine_dims.y() - 1, static_cast<int>(std::ceil(hi.y() - 0.5))); ++j) {
      for (int i = std::max(0, static_cast<int>(std::floor(lo.x() - 0.5)));
           i <= std::min(fine_dims.x() - 1, static_cast<int>(std::ceil(hi.x() - 0.5))); ++i) {
        bins[static_cast<size_t>(j) * fine_dims.x() + i].push_back(t);
      }
    }
  }
  // mark voxels holding at least one inside sample; samples are nudged off the voxel lattice
  const double nudge = 0.0137 * fine;
  for (int fj = 0; fj < fine_dims.y(); ++fj) {
    for (int fi = 0; fi < fine_dims.x(); ++fi) {
      const double x = origin.x() + (fi + 0.5) * fine + nudge;
      const double y = origin.y() + (fj + 0.5) * fine + 0.61 * nudge;
      const std::vector<double> hits =
          ColumnCrossings(mesh, bins[static_cast<size_t>(fj) * fine_dims.x() + fi], x, y);
      if (hits.size() % 2 != 0) continue;  // grazing column: skip rather than guess
      for (size_t h = 0; h + 1 < hits.size(); h += 2) {
        const int k0 = static_cast<int>(std::ceil((hits[h] - origin.z()) / fine - 0.5));
        const int k1 = static_cast<int>(std::floor((hits[h + 1] - origin.z()) / fine - 0.5));
        for (int fk = std::max(0, k0); fk <= std::min(dims.z() * ss - 1, k1); ++fk) {
          grid.solid[grid.at(fi / ss, fj / ss, fk / ss)] = 1;
        }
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
  if (!IsWatertight(*mesh)) {
    ThrowInputError(what, "",
                    "mesh is not watertight (every edge must join exactly two triangles); "
                    "repair it (e.g. close holes) before using it as a container");
  }
  sagat::CalcMassProperties(*mesh, what);  // throws on degenerate or inside-out meshes
  VoxelGrid grid = VoxelizeSolid(*mesh, options);
  ObjectGeometry g;
  g.collision = MergeIntoBoxes(grid);
  if (g.collision.empty()) ThrowInputError(what, "", "mesh is thinner than one voxel everywhere");
  if (options.find_cavity) {
    std::vector<uint8_t> cavity = FindCavityVoxels(grid);
    g.cavity = Cavity::Voxels(grid.origin, grid.voxel, grid.dims, std::move(cavity));
  }
  g.visual.push_back(*mesh);
  g.solid.mesh = std::move(mesh);
  return g;
}

}  // namespace sagat::physics
