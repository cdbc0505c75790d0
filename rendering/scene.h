#pragma once
/// @file
/// A scene snapshot: what the camera looks at in one frame. Plain values, no physics types.

#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/rendering/labels.h"

namespace sagat::rendering {

/// A handle to a mesh uploaded with Renderer::AddMesh(); valid until Renderer::ClearMeshes().
struct MeshId {
  int value = -1;
  bool operator==(const MeshId& other) const { return value == other.value; }
  bool operator!=(const MeshId& other) const { return value != other.value; }
};

/// One placed copy of an uploaded mesh.
struct MeshInstance {
  MeshId mesh;                                ///< from Renderer::AddMesh()
  Pose X_WM = Pose::Identity();               ///< pose of the mesh frame M in the world (m)
  Label label = ToLabel(PartLabel::kObject);  ///< written to every pixel it covers
  Eigen::Vector3f color{0.8f, 0.8f, 0.8f};    ///< linear RGB albedo in [0, 1]
  /// When false the instance is drawn into the label image only: it hides what lies behind it
  /// in the label image but not in the colour or depth images (e.g. the cap mesh that marks a
  /// mug's opening, through which the camera should still see the liquid).
  bool in_color = true;
};

/// Particles of one kind (e.g. the liquid): spheres of one radius, label and colour. The count
/// may change from frame to frame.
struct ParticleSet {
  std::vector<Eigen::Vector3d> positions_W;  ///< sphere centres in the world (m)
  double radius = 0.005;                     ///< sphere radius (m), > 0
  Label label = ToLabel(PartLabel::kLiquid);
  Eigen::Vector3f color{0.2f, 0.45f, 0.9f};  ///< linear RGB albedo in [0, 1]
};

/// Everything drawn in one frame. Value type; cheap to rebuild every frame (the meshes
/// themselves live in the Renderer).
struct SceneSnapshot {
  std::vector<MeshInstance> meshes;
  std::vector<ParticleSet> particles;
};

}  // namespace sagat::rendering
