#pragma once
/// @file
/// Standing a mesh on a table as it would rest there, whatever the frame it was modelled in
/// (origin at its centre, y up, ...). The candidates are the faces of its convex hull whose
/// contact polygon holds the centre of mass (the stable rests on a plane); a container rests
/// the way it holds the most, so the candidate whose upward-open concavity (liquid poured from
/// above would stay in) is largest is chosen; a solid rests with its centre of mass lowest.

#include <string>

#include <Eigen/Core>

#include "sagat/common/mesh.h"
#include "sagat/common/pose.h"

namespace sagat::physics {

/// A stable rest of a mesh on the plane z = 0.
struct RestPose {
  /// The object frame from the mesh frame: z up, the contact polygon's centroid at the origin.
  Pose X_OM = Pose::Identity();
  Eigen::Vector3d down_M = -Eigen::Vector3d::UnitZ();  ///< the resting face's normal, mesh frame
  double support_area = 0;                             ///< m², of the contact polygon
  double open_volume = 0;                              ///< m³, of the upward-open concavity
  double stability_margin = 0;  ///< m, from the centre of mass's foot to the polygon's edge
  int stable_faces = 0;         ///< stable rests considered
};

/// The rest of `mesh` (mesh frame, metres) with centre of mass `com_M`, as described above.
/// @throws InputError naming `what` if the mesh is flat or no hull face can hold it.
RestPose FindRestPose(const TriangleMesh& mesh, const Eigen::Vector3d& com_M,
                      const std::string& what);

}  // namespace sagat::physics
