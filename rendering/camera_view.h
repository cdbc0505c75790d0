#pragma once
/// @file
/// The camera of a rollout: render, segment and measure the action region, one call a frame.

#include <memory>

#include "sagat/rendering/camera.h"
#include "sagat/rendering/image.h"
#include "sagat/rendering/renderer.h"
#include "sagat/rendering/scene.h"
#include "sagat/rendering/segmentation.h"

namespace sagat::rendering {

/// A Renderer, a Segmenter and the buffers of the latest frame. Each camera tick of a rollout:
/// @code
///   CameraView view;                       // once per worker thread
///   MeshId mug = view.renderer().AddMesh(mug_mesh);   // once per rollout (ClearMeshes() first)
///   ...
///   const ActionRegionState& s = view.Observe(camera, snapshot);  // every frame
///   record.push_back(s);                   // view.frame(), view.mask() for PNGs and videos
/// @endcode
/// Thread-safety: as Renderer (bound to the constructing thread, not movable).
class CameraView {
 public:
  /// @param[in] options for the Renderer.
  /// @param[in] segmenter the action-region segmenter; null gives LabelSegmenter() (the
  ///   kActionRegion label). Nullable.
  /// @param[in] min_area_px smallest area reported as visible (pixels).
  /// @throws as Renderer's constructor.
  explicit CameraView(const RendererOptions& options = {},
                      std::unique_ptr<Segmenter> segmenter = nullptr, double min_area_px = 1);
  CameraView(const CameraView&) = delete;
  CameraView& operator=(const CameraView&) = delete;

  Renderer& renderer() { return renderer_; }
  Segmenter& segmenter() { return *segmenter_; }

  /// Renders the snapshot, segments it and returns the action-region state, with its image gap
  /// to the gripper (PartLabel::kGripper in the label image) and, with `depth_gap`, its 3-D gap
  /// (the depth is then rendered; ActionRegionState::gripper_gap_m). Reuses its buffers (no
  /// image allocation after the first frame of a size). With `all_images` false only the
  /// images the segmenter (and the depth gap) read are rendered (frame() has the others empty).
  /// @throws InputError as Renderer::Render().
  const ActionRegionState& Observe(const Camera& camera, const SceneSnapshot& snapshot,
                                   bool all_images = true, bool depth_gap = false);

  const RenderedFrame& frame() const { return frame_; }  ///< of the last Observe()
  const MaskImage& mask() const { return mask_; }        ///< of the last Observe()
  const ActionRegionState& state() const { return state_; }

 private:
  Renderer renderer_;
  std::unique_ptr<Segmenter> segmenter_;
  double min_area_px_;
  RenderedFrame frame_;
  MaskImage mask_;
  ActionRegionState state_;
  GapScratch gap_scratch_;
  DepthGapScratch depth_gap_scratch_;
};

}  // namespace sagat::rendering
