#pragma once
/// @file
/// What is wrong with a mesh as it comes from a model site or a scan, and the repairs that need
/// no guess: welding, dropping degenerate triangles and making every shell's winding agree.
/// Holes, seams and overlapping shells are left to the winding-number solid
/// (physics/mesh_solid.h), which tolerates them.

#include <string>

#include <Eigen/Core>

#include "sagat/common/mesh.h"

namespace sagat {

/// What RepairMesh found and did. Value type.
struct MeshDiagnosis {
  int input_vertices = 0;
  int input_triangles = 0;
  int welded_vertices = 0;       ///< vertices merged into a neighbour closer than the weld distance
  int degenerate_triangles = 0;  ///< zero-area triangles dropped
  int shells = 0;                ///< edge-connected components
  int open_edges = 0;            ///< edges no opposite triangle closes
  int boundary_loops = 0;        ///< connected chains of open edges (holes, seams, open ends)
  double largest_loop_size = 0;  ///< m: diagonal of the largest boundary loop's bounding box
  int nonmanifold_edges = 0;     ///< edges shared by more than two triangles
  int flipped_triangles = 0;     ///< triangles turned to agree with the rest of their shell
  int inverted_shells = 0;       ///< whole shells turned to face outward
  int void_shells = 0;           ///< inward-facing shells kept as they are: voids inside a shell

  /// True when the repaired mesh is closed: no open edge.
  bool closed() const { return open_edges == 0; }
  /// One line per finding, with what was done ("" for a clean mesh).
  std::string Describe() const;
};

/// Welds vertices closer than `weld_distance` (m), drops zero-area triangles, makes the winding
/// of each shell consistent across its manifold edges (the minority of triangles is turned),
/// and turns outward each shell that faces inward, except one lying inside another shell (a
/// void). Counts shells, open edges and boundary loops. Deterministic.
/// @param diagnosis  filled with the findings; may be null.
TriangleMesh RepairMesh(const TriangleMesh& mesh, double weld_distance, MeshDiagnosis* diagnosis);

/// Generalised winding number of the triangles at p: their signed solid angle over 4π (1 inside
/// a closed outward mesh, 0 outside, fractional near holes). Exact, O(triangles): for tests and
/// single points.
double CalcWindingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& p);

/// Signed solid angle (sr) of triangle (a, b, c) seen from p (Van Oosterom and Strackee):
/// positive when p sees the triangle's back (the side its normal points away from).
double CalcSolidAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const Eigen::Vector3d& p);

}  // namespace sagat
