#include "sagat/rendering/camera_view.h"

#include <utility>

namespace sagat::rendering {

CameraView::CameraView(const RendererOptions& options, std::unique_ptr<Segmenter> segmenter,
                       double min_area_px)
    : renderer_(options),
      segmenter_(segmenter ? std::move(segmenter) : std::make_unique<LabelSegmenter>()),
      min_area_px_(min_area_px) {}

const ActionRegionState& CameraView::Observe(const Camera& camera, const SceneSnapshot& snapshot,
                                             bool all_images, bool depth_gap) {
  RenderTargets targets = all_images ? RenderTargets{} : segmenter_->targets();
  targets.depth = targets.depth || depth_gap;
  renderer_.Render(camera, snapshot, &frame_, targets);
  segmenter_->Segment(frame_, &mask_);
  state_ = CalcActionRegionState(mask_, min_area_px_);
  state_.gripper_gap_px =
      CalcGapToLabel(mask_, state_, frame_.labels, ToLabel(PartLabel::kGripper), &gap_scratch_);
  if (depth_gap) {
    state_.gripper_gap_m = CalcDepthGapToLabel(camera, mask_, state_, frame_.labels, frame_.depth,
                                               ToLabel(PartLabel::kGripper), &depth_gap_scratch_);
  }
  return state_;
}

}  // namespace sagat::rendering
