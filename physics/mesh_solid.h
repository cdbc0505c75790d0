#pragma once
/// @file
/// The solid a real-world mesh bounds, by its generalised winding number (Jacobson et al. 2013):
/// w(p) is the signed solid angle of the surface seen from p over 4π, and p is inside when
/// w ≥ ½. It is 1 inside a closed outward mesh and 0 outside, it adds over shells (so shells that
/// overlap unite, w = 2), and it stays near 1 across small holes and seams, so a handle tube
/// whose open ends are pushed into a wall, or a 2 mm gap, needs no repair.
///
/// w is computed exactly, fast: the mesh closed by a fan over each boundary loop (a cap) is a
/// closed surface, whose winding number is the signed count of crossings of a vertical ray;
/// the caps' own winding number, subtracted, is summed triangle by triangle near them.

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sagat/common/mesh.h"

namespace sagat::physics {

/// Winding-number inside test of an oriented mesh (RepairMesh). Immutable; thread-safe.
class MeshSolid {
 public:
  /// @pre `mesh` is non-empty and its shells are consistently wound.
  explicit MeshSolid(std::shared_ptr<const TriangleMesh> mesh);

  /// w(p): exact within kExactCapRadii cap radii of every boundary loop (everywhere when the
  /// caps have few triangles); beyond, each cap adds at most 0.03 of error.
  double WindingNumber(const Eigen::Vector3d& p) const;
  bool Contains(const Eigen::Vector3d& p) const { return WindingNumber(p) >= 0.5; }
  /// w at (x, y, z_first + i dz) for i < count, into `winding` (resized): one ray for them all.
  void SampleColumn(double x, double y, double z_first, double dz, int count,
                    std::vector<double>* winding) const;

  const TriangleMesh& mesh() const { return *mesh_; }
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }
  /// True when the mesh has no open edge (no cap was needed).
  bool closed() const { return caps_.empty(); }

  /// A boundary loop: its centre, radius (m) and the mesh's winding number at its centre, about
  /// ½ for a loop in the open (a rim of a surface without thickness, a hole) and ≥ 1 for one
  /// buried in solid (a handle's open end pushed into a wall).
  struct OpenLoop {
    Eigen::Vector3d centre;
    double radius = 0;
    double winding_at_centre = 0;
  };
  std::vector<OpenLoop> OpenLoops() const;

  static constexpr double kExactCapRadii = 3.0;

 private:
  struct Cap {
    int first = 0, count = 0;  // triangles in closed_
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0;
  };
  // crossings of the vertical line through (x, y): (height, ±1), sorted by height
  std::vector<std::pair<double, int>> Crossings(double x, double y) const;
  size_t BinOf(double x, double y) const;

  std::shared_ptr<const TriangleMesh> mesh_;
  TriangleMesh closed_;  // the mesh and its caps
  std::vector<Cap> caps_;
  int cap_triangles_ = 0;
  Eigen::AlignedBox3d bounds_;
  // triangles of closed_ binned by the xy cells their bounds touch
  Eigen::Vector2d bin_origin_ = Eigen::Vector2d::Zero();
  double bin_size_ = 1;
  Eigen::Vector2i bin_dims_ = Eigen::Vector2i::Ones();
  std::vector<std::vector<int>> bins_;
};

}  // namespace sagat::physics
