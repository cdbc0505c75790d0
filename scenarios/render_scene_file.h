#pragma once
/// @file
/// Render scene files (YAML): one snapshot for `sagat render`.
/// @code
///   camera: {...}                # optional, the format of camera_file.h; --camera overrides
///   meshes:
///     - name: table              # optional, for messages
///       shape: box               # box (size: [x, y, z]), cylinder (radius, height) or
///       size: [1.2, 0.8, 0.04]   #   sphere (radius), all metres; or instead:
///       # file: mug.obj          # OBJ or STL, relative to this file's folder
///       # scale: 0.01            # file units to metres (default 1)
///       position: [0.1, 0, -0.02]        # X_WM, ROS order
///       orientation: [0, 0, 0, 1]        # [qx, qy, qz, qw], default identity
///       label: table             # a part name (background, table, object, action_region,
///                                #   target, gripper, liquid) or an integer
///       color: [0.55, 0.4, 0.25] # linear RGB in [0, 1]; default grey
///       in_color: true           # false: drawn into the label image only
///   particles:
///     - radius: 0.005            # metres
///       label: liquid            # default liquid
///       color: [0.2, 0.45, 0.9]
///       positions: [[0.15, -0.15, 0.1], ...]
///       grid: {min: [x, y, z], max: [x, y, z], count: [nx, ny, nz]}  # and/or a block
/// @endcode

#include <optional>
#include <string>
#include <vector>

#include "sagat/common/mesh.h"
#include "sagat/rendering/camera.h"
#include "sagat/rendering/renderer.h"
#include "sagat/rendering/scene.h"

namespace sagat::scenarios {

/// A render scene as read from a file. Value type.
struct RenderScene {
  std::optional<rendering::Camera> camera;  ///< the file's camera, if it has one
  /// The distinct meshes (a file used twice with one scale is loaded once).
  std::vector<TriangleMesh> meshes;
  /// The snapshot; here snapshot.meshes[k].mesh.value indexes `meshes`, not a Renderer (see
  /// UploadRenderScene()).
  rendering::SceneSnapshot snapshot;
  /// The name of each mesh instance ("meshes[k]" when the file gives none).
  std::vector<std::string> instance_names;
};

/// Reads a render scene file; mesh files are loaded.
/// @throws InputError naming the file, the field and the value: bad YAML, an unknown key or
///   shape, a missing or unreadable mesh file, a bad pose, label or colour.
RenderScene ReadRenderSceneFile(const std::string& path);

/// Uploads the scene's meshes to `renderer` and returns the snapshot with the renderer's
/// MeshIds. Not null: renderer.
rendering::SceneSnapshot UploadRenderScene(const RenderScene& scene, rendering::Renderer* renderer);

}  // namespace sagat::scenarios
