#pragma once
/// @file
/// Triangle meshes: loading (through assimp: OBJ, STL, PLY, glTF, DAE, OFF and the other formats
/// it reads), checks and mass properties.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sagat {

/// An indexed triangle mesh (metres). Triangles are counter-clockwise seen from outside.
/// Value type.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  bool empty() const { return triangles.empty(); }
  Eigen::AlignedBox3d CalcBounds() const;
  /// Applies X to every vertex in place.
  void Transform(const Eigen::Isometry3d& X);
  /// Appends another mesh (indices shifted).
  void Append(const TriangleMesh& other);
};

/// Mass properties of a solid of unit density bounded by a closed mesh.
struct MassProperties {
  double volume = 0;                                   ///< m³
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< in the mesh frame (m)
  /// Inertia tensor about the centroid, per unit density (m⁵), in mesh-frame axes.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// The mesh formats LoadMesh reads, for messages; assimp reads some more (3DS, FBX, AC3D, ...).
inline constexpr const char* kMeshFormats = ".obj, .stl, .ply, .gltf, .glb, .dae, .off";

/// Loads a mesh with assimp, scaling every vertex by `scale` (e.g. 0.01 for centimetres). Every
/// mesh of the file's scene graph is taken, in the frame of the file (node transforms applied);
/// polygons are triangulated, points and lines dropped, and vertices that differ only in
/// normals or texture coordinates joined. A non-empty `node` takes only the meshes of that node of
/// the scene graph and its children (one object of a file that holds several).
/// @throws InputError naming the file if it is missing, names no node `node`, not a regular file,
/// of a format assimp
///   does not read, malformed (with assimp's reason), or has no triangle or a non-finite vertex.
TriangleMesh LoadMesh(const std::string& path, double scale = 1.0, const std::string& node = "");

/// Integrates volume, centroid and inertia over the solid (divergence theorem on the
/// triangles).
/// @throws InputError naming `what` if the signed volume is not positive (empty, degenerate,
///   open or inside-out mesh).
MassProperties CalcMassProperties(const TriangleMesh& mesh, const std::string& what = "mesh");

/// True when every edge is shared by exactly two triangles that traverse it in opposite
/// directions (closed, consistently oriented, 2-manifold).
bool IsWatertight(const TriangleMesh& mesh);

/// Removes triangles of (near) zero area and vertices no triangle uses; merges vertices closer
/// than `weld_distance` (m). Returns the cleaned mesh.
TriangleMesh CleanMesh(const TriangleMesh& mesh, double weld_distance = 1e-9);

/// Writes an ASCII OBJ file (atomically). @throws InputError if it cannot be written.
void WriteObj(const std::string& path, const TriangleMesh& mesh);

}  // namespace sagat
