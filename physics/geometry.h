#pragma once
/// @file
/// Collision and visual geometry of rigid objects, in the object frame O (metres, z up, origin
/// at the centre of the base). Every collision piece is a box: Bullet's sphere–box and box–box
/// algorithms are exact at millimetre scale, while sphere–hull pairs go through GJK and leak
/// particles (see the README's physical model). Concave containers are unions of boxes that
/// follow the cavity, never convex hulls.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sagat/common/mesh.h"
#include "sagat/common/pose.h"
#include "sagat/physics/mesh_solid.h"

namespace sagat::physics {

/// One collision box: pose of its centre in the object frame and half extents (m).
struct BoxPiece {
  Pose X_OB = Pose::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();

  bool Contains(const Eigen::Vector3d& p_O) const;
  TriangleMesh ToMesh() const;
};

/// A segment of a revolved wall in the (r, z) half-plane with a thickness (m): revolving it
/// about the z axis gives a ring (or, touching the axis, a disc) of solid.
struct WallSegment {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  ///< (r, z) of one end of the mid-line
  Eigen::Vector2d b = Eigen::Vector2d::Zero();  ///< (r, z) of the other end
  double thickness = 0;

  bool Contains(const Eigen::Vector3d& p_O) const;
};

/// The region a container holds liquid in, in the object frame. Either a revolved profile
/// r_max(z) (procedural containers) or a voxel grid (mesh containers). Immutable; thread-safe.
class Cavity {
 public:
  /// No cavity (a solid object).
  Cavity() = default;
  /// Revolved cavity: points with z in [z.front(), z.back()] and radius below the profile
  /// interpolated linearly. @pre z increasing, radii ≥ 0, same sizes.
  static Cavity Revolved(std::vector<double> z, std::vector<double> radius);
  /// Voxel cavity: cells of `voxel` size from `origin`, occupancy flags in x-fastest order.
  static Cavity Voxels(const Eigen::Vector3d& origin, double voxel, const Eigen::Vector3i& dims,
                       std::vector<uint8_t> occupied);

  bool empty() const { return kind_ == Kind::kNone; }
  bool Contains(const Eigen::Vector3d& p_O) const;
  /// Volume (m³).
  double CalcVolume() const;
  /// Height of the cavity's floor and rim (m) in the object frame.
  double floor_z() const { return floor_z_; }
  double rim_z() const { return rim_z_; }
  /// Bounding box of the cavity.
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }

 private:
  enum class Kind { kNone, kRevolved, kVoxels };
  Kind kind_ = Kind::kNone;
  std::vector<double> z_, radius_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double voxel_ = 0;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<uint8_t> occupied_;
  double floor_z_ = 0, rim_z_ = 0;
  Eigen::AlignedBox3d bounds_;
};

/// What defines the solid for inside tests and mass integration: revolved wall segments and
/// boxes (procedural objects), or a mesh's winding-number solid (mesh objects).
struct SolidDescription {
  std::vector<WallSegment> walls;
  std::vector<BoxPiece> boxes;
  std::shared_ptr<const MeshSolid> mesh;  // shared read-only: meshes can be large
  /// True when the mesh is closed and no two shells overlap: its mass properties are then
  /// integrated exactly over its triangles, else on a grid of the winding number.
  bool mesh_is_simple = false;
  /// The largest winding number a voxel sample of the mesh saw: 2 or more where shells overlap.
  double mesh_max_winding = 0;

  bool Contains(const Eigen::Vector3d& p_O) const;
  Eigen::AlignedBox3d CalcBounds() const;
};

/// Everything physics and rendering need to know about an object's shape. Value type,
/// immutable once built, shared read-only across rollouts.
struct ObjectGeometry {
  std::vector<BoxPiece> collision;   ///< union of boxes, object frame
  std::vector<TriangleMesh> visual;  ///< closed surface components, object frame
  Cavity cavity;                     ///< empty for solids
  SolidDescription solid;
};

/// Mass properties of a solid of given density (kg/m³), by integration on a grid of `cell`
/// size: mass (kg), centre of mass and inertia about it (kg m²) in the object frame.
struct RigidMassProperties {
  double mass = 0;
  Eigen::Vector3d com_O = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_O = Eigen::Matrix3d::Zero();
};
RigidMassProperties CalcMassProperties(const SolidDescription& solid, double density,
                                       double cell = 0.5e-3);

/// Options for revolving wall segments into boxes and surface meshes.
struct RevolveOptions {
  int collision_segments = 24;  ///< boxes per ring
  int disc_segments = 8;        ///< wedges per disc (a segment touching the axis)
  int visual_segments = 48;     ///< facets per ring of the surface mesh
};

/// Builds a revolved object: each wall segment becomes a ring of boxes (or pie wedges when it
/// touches the axis) and a closed ring mesh; `boxes` are added as they are (handles, spouts).
/// The cavity is the revolved profile (z, r) given.
/// @throws InputError if a segment is degenerate or a thickness is not positive.
ObjectGeometry BuildRevolvedObject(const std::vector<WallSegment>& walls,
                                   const std::vector<BoxPiece>& boxes,
                                   const std::vector<double>& cavity_z,
                                   const std::vector<double>& cavity_radius,
                                   const RevolveOptions& options = {});

/// Options for decomposing a mesh into boxes.
struct VoxelOptions {
  double voxel = 3e-3;      ///< voxel edge (m)
  int supersampling = 2;    ///< inside samples per voxel edge; a voxel is solid if any is
  bool find_cavity = true;  ///< find the open cavity (a container) by horizontal enclosure
};

/// Open boundary loops wider than this (or 4 voxels) whose centre has a winding number below
/// kBuriedLoopWinding (in the open, not pushed into a wall) are refused by DecomposeMesh.
inline constexpr double kMaxExposedLoop = 0.01;  // m
inline constexpr double kBuriedLoopWinding = 0.75;
/// The most inside samples DecomposeMesh takes (voxels × supersampling³).
inline constexpr double kMaxVoxelSamples = 2e8;

/// Decomposes a mesh into a union of boxes: voxelise its winding-number solid (MeshSolid:
/// overlapping shells unite, small holes and seams close), merge voxels greedily into boxes,
/// and find the cavity as the empty voxels enclosed horizontally by solid and floored by it.
/// @pre the mesh's shells are consistently wound (RepairMesh).
/// @throws InputError naming `what` if the mesh is empty, encloses no voxel of solid, or has an
///   open boundary loop in the open wider than kMaxExposedLoop (or 4 voxels).
ObjectGeometry DecomposeMesh(std::shared_ptr<const TriangleMesh> mesh, const VoxelOptions& options,
                             const std::string& what = "mesh");

}  // namespace sagat::physics
