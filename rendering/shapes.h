#pragma once
/// @file
/// Procedural meshes for scenes and tests: boxes, cylinders (closed, or as a flat disc cap) and
/// spheres. All are closed and counter-clockwise seen from outside, centred on their frame.

#include "sagat/common/mesh.h"

namespace sagat::rendering {

/// An axis-aligned box of full extents `size` (m) centred on the origin (12 triangles).
/// @throws InputError if an extent is not positive.
TriangleMesh MakeBoxMesh(const Eigen::Vector3d& size);

/// A closed cylinder of `radius` and `height` (m) about z, centred on the origin, with
/// `segments` sides (≥ 3). A small height gives a disc, e.g. the cap that marks an opening.
/// @throws InputError if radius or height is not positive or segments < 3.
TriangleMesh MakeCylinderMesh(double radius, double height, int segments = 48);

/// A geodesic sphere of `radius` (m): an icosahedron subdivided `subdivisions` times
/// (20 · 4^subdivisions triangles; 1 gives 80).
/// @throws InputError if radius is not positive or subdivisions is outside [0, 6].
TriangleMesh MakeSphereMesh(double radius, int subdivisions = 1);

/// A coarser copy of a mesh for rendering, by vertex clustering: vertices are snapped to a grid
/// of `cell_size` (m), each cell's vertices merge at their mean, and triangles that collapse
/// or repeat are dropped. Every vertex moves by less than the cell's diagonal, so a cell well
/// under a pixel's footprint (1 px ≈ 3.2 mm at 0.85 m with the default camera) leaves the
/// image all but unchanged while cutting the triangles that cover no pixel centre. The result
/// may be non-manifold: use it for drawing only, never for physics.
/// @throws InputError if cell_size is not positive.
TriangleMesh SimplifyByVertexClustering(const TriangleMesh& mesh, double cell_size);

}  // namespace sagat::rendering
