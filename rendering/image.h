#pragma once
/// @file
/// The renderer's image value types (on common/image.h's Image), shared by the renderer, the
/// segmenters and the media writers.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sagat/common/image.h"

namespace sagat::rendering {

/// One scene label per pixel (see labels.h).
using LabelImage = Image<std::uint32_t, 1>;
/// Depth along the optical axis z_C (metres); +infinity where nothing was drawn.
using DepthImage = Image<float, 1>;
/// A binary mask: non-zero (255) inside the region, 0 outside.
using MaskImage = Image<std::uint8_t, 1>;

/// What one Render() call produces. Value type.
struct RenderedFrame {
  RgbImage rgb;
  LabelImage labels;
  DepthImage depth;
};

/// Which images a render fills besides the labels, which it always fills. Leaving out what
/// nobody reads saves the fragment work and the readback of those images; the labels are the
/// same either way.
struct RenderTargets {
  bool color = true;  ///< RenderedFrame::rgb
  bool depth = true;  ///< RenderedFrame::depth
};

}  // namespace sagat::rendering
