#pragma once
/// @file
/// The action region: segmenters that turn a rendered frame into a mask, and the region's
/// state (area, centroid, orientation, bounding box) computed from the mask.

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/rendering/camera.h"
#include "sagat/rendering/image.h"
#include "sagat/rendering/labels.h"

namespace sagat::rendering {

/// Turns a rendered frame into the action-region mask. The default reads the label image;
/// others may use only the colour image, as a learnt model (the paper's Mask R-CNN) would.
/// Owned through std::unique_ptr<Segmenter>.
///
/// Thread-safety: Segment() may keep scratch buffers, so one instance per thread.
class Segmenter {
 public:
  virtual ~Segmenter() = default;
  Segmenter() = default;
  Segmenter(const Segmenter&) = delete;
  Segmenter& operator=(const Segmenter&) = delete;

  /// Fills `mask` (frame size, 255 inside the region, 0 outside). An empty mask is a valid
  /// result (the region is out of view or occluded).
  /// @param[in] frame the rendered frame; implementations say which images they read.
  /// @param[out] mask resized to the frame; not null.
  /// @throws InputError if an image the segmenter reads is missing (empty).
  virtual void Segment(const RenderedFrame& frame, MaskImage* mask) = 0;

  /// A short name for records and logs, e.g. "label(3)".
  virtual std::string name() const = 0;

  /// The images Segment() reads besides the labels (the renderer may leave out the others).
  virtual RenderTargets targets() const { return {}; }
};

/// The default segmenter: the pixels of the label image equal to one label. Exact.
class LabelSegmenter final : public Segmenter {
 public:
  explicit LabelSegmenter(Label label = ToLabel(PartLabel::kActionRegion)) : label_(label) {}
  /// Reads frame.labels only.
  void Segment(const RenderedFrame& frame, MaskImage* mask) override;
  std::string name() const override;
  RenderTargets targets() const override { return {false, false}; }
  Label label() const { return label_; }

 private:
  Label label_;
};

/// A colour range in HSV, on OpenCV's 8-bit scale: hue in [0, 180) (degrees / 2), saturation
/// and value in [0, 255]. When hue_low > hue_high the hue range wraps through 0 (reds).
struct HsvRange {
  int hue_low = 0;
  int hue_high = 179;
  int saturation_low = 0;
  int saturation_high = 255;
  int value_low = 0;
  int value_high = 255;

  /// True when every bound is on its scale and low ≤ high for S and V. Nullable: error.
  bool IsValid(std::string* error) const;
};

/// A segmenter that sees the colour image only: the pixels whose HSV colour lies in a range,
/// optionally cleaned by a 3 × 3 morphological opening. Stands in for a learnt model.
class ColorSegmenter final : public Segmenter {
 public:
  /// @throws InputError if the range is invalid.
  explicit ColorSegmenter(const HsvRange& range, bool open_mask = false);

  /// A range around the hue of a linear RGB albedo (components in [0, 1]) as the renderer
  /// shades it: hue ± hue_tolerance_deg, saturation ≥ min_saturation, value ≥ min_value
  /// (fractions of 1). Lambert shading scales value only, so the hue and saturation of a
  /// rendered surface stay those of its albedo.
  /// @throws InputError if the colour is grey (no hue) or a tolerance is out of range.
  static HsvRange RangeForColor(const Eigen::Vector3f& rgb, double hue_tolerance_deg = 12,
                                double min_saturation = 0.5, double min_value = 0.1);

  /// Reads frame.rgb only.
  void Segment(const RenderedFrame& frame, MaskImage* mask) override;
  std::string name() const override;
  RenderTargets targets() const override { return {true, false}; }
  const HsvRange& range() const { return range_; }

 private:
  HsvRange range_;
  bool open_mask_;
  std::vector<unsigned char> hsv_scratch_;
};

/// An axis-aligned box of pixels: columns [x, x + width), rows [y, y + height).
struct PixelBox {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

/// The state of the action region in one frame (the paper's S_O). Value type.
///
/// With the mask's moments m_pq and central moments μ_pq (pixel units, (u, v) = (column,
/// row), pixel centres at integers):
///   area = m00, centroid = (m10 / m00, m01 / m00),
///   orientation θ = ½ atan2(2 μ11, μ20 − μ02) ∈ (−π/2, π/2], the angle of the major axis from
///   the +u axis towards +v (clockwise on screen, since v points down),
///   axis lengths = 4 √λ± for the eigenvalues λ± of the covariance [μ20 μ11; μ11 μ02] / m00
///   (full lengths of the ellipse with the same second moments).
/// An empty or occluded region is a state: visible = false with zero area, centroid NaN.
struct ActionRegionState {
  bool visible = false;      ///< area_px ≥ the min_area_px given
  double area_px = 0;        ///< number of mask pixels
  double area_fraction = 0;  ///< area_px / (width · height)
  Eigen::Vector2d centroid_px{std::numeric_limits<double>::quiet_NaN(),
                              std::numeric_limits<double>::quiet_NaN()};  ///< (u, v) pixels
  double orientation_rad = 0;  ///< major-axis angle (radians), 0 when not visible
  double major_axis_px = 0;    ///< full major-axis length of the equivalent ellipse (px)
  double minor_axis_px = 0;    ///< full minor-axis length (px)
  PixelBox bounding_box;       ///< of the mask pixels; empty when not visible
  /// The image gap between the region and the gripper: the smallest distance (px) between the
  /// centres of a region pixel and a gripper pixel (1 for touching pixels), at most
  /// kGapWindowPx (farther reads as kGapWindowPx). NaN when the region or the gripper is not
  /// in view, or when it was not measured (CalcActionRegionState() leaves it; CameraView sets
  /// it).
  double gripper_gap_px = std::numeric_limits<double>::quiet_NaN();
  /// The same gap as a depth camera sees it (m): the smallest 3-D distance between a region
  /// pixel and a gripper pixel, each back-projected at its depth (CalcDepthGapToLabel()). NaN
  /// as gripper_gap_px, and when no depth was rendered (CameraView measures it on request).
  double gripper_gap_m = std::numeric_limits<double>::quiet_NaN();
};

/// How far CalcGapToLabel() looks beyond the region's bounding box (px).
inline constexpr int kGapWindowPx = 64;

/// Scratch images of CalcGapToLabel(), reused from call to call.
struct GapScratch {
  std::vector<std::uint8_t> free;
  std::vector<float> distance;
};

/// Computes the state of the region in `mask` (OpenCV moments and bounding rectangle).
/// Allocation-free; about 0.1 ms at 320 × 240.
/// @param[in] mask non-zero inside the region.
/// @param[in] min_area_px the smallest area (pixels) reported as visible (default 1).
ActionRegionState CalcActionRegionState(const MaskImage& mask, double min_area_px = 1);

/// The gap between the region of `mask` (whose state is `state`) and the pixels of `label` in
/// `labels`: as ActionRegionState::gripper_gap_px. An exact Euclidean distance transform
/// (OpenCV) over the region's bounding box grown by kGapWindowPx; 0.15 ms for the mug's
/// opening at 320 × 240 (render_benchmark, BM_GapToGripper).
/// @throws InputError if the mask and the label image differ in size.
double CalcGapToLabel(const MaskImage& mask, const ActionRegionState& state,
                      const LabelImage& labels, Label label, GapScratch* scratch = nullptr);

/// What CalcDepthGapToLabel() returns for a gripper in view but outside the window (m).
inline constexpr double kDepthGapFarM = 0.1;

/// Points of CalcDepthGapToLabel(), reused from call to call.
struct DepthGapScratch {
  struct Point {
    Eigen::Vector3f p_W;
    int u, v;
  };
  std::vector<Point> region, label, region_near, label_near;
};

/// The gap between the region of `mask` and the pixels of `label`, in 3-D: every pixel of
/// either with a finite depth is back-projected through `camera` (Camera::Unproject), and the
/// gap is the smallest distance between a region point and a label point (m), searched first
/// over a raster subsample of each (about 400 points), then at full resolution within
/// 4 strides + 2 px of that nearest pair: never below the exact smallest distance, never above
/// the subsample's (the exact one on the segmentation test's scenes). Where the image gap
/// (CalcGapToLabel) is a lower bound of the 3-D gap (a hand in front of the region touches it in
/// the image), this sees how far in front it is. Same window as CalcGapToLabel; a label in view but
/// outside it gives kDepthGapFarM; NaN when the region is not visible or has no depth, or the label
/// is not in view.
/// @throws InputError if the mask, the label and the depth image differ in size.
double CalcDepthGapToLabel(const Camera& camera, const MaskImage& mask,
                           const ActionRegionState& state, const LabelImage& labels,
                           const DepthImage& depth, Label label,
                           DepthGapScratch* scratch = nullptr);

/// Intersection over union of two masks of one size (1 when both are empty).
/// @throws InputError if the sizes differ.
double CalcMaskIou(const MaskImage& a, const MaskImage& b);

}  // namespace sagat::rendering
