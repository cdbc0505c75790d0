#pragma once
/// @file
/// Small image value types shared by the renderer, the segmenters and the media writers.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sagat::rendering {

/// A row-major image with interleaved channels. Row 0 is the top row of the picture and
/// column 0 its left column, so pixel (u, v) = (column, row) matches the camera's pixel
/// coordinates (see Camera). Value type: copyable and movable; not synchronised.
template <typename T, int kChannels>
struct Image {
  static constexpr int channels = kChannels;
  using value_type = T;

  int width = 0;
  int height = 0;
  /// width × height × channels values; pixel (u, v) channel c at ((v * width) + u) * channels + c.
  std::vector<T> data;

  Image() = default;
  Image(int w, int h, T fill = T{}) { Resize(w, h, fill); }

  /// Sets the size and fills every value with `fill`; reuses the allocation when it is large
  /// enough (no allocation when the size is unchanged).
  void Resize(int w, int h, T fill = T{}) {
    width = w;
    height = h;
    data.assign(static_cast<size_t>(w) * static_cast<size_t>(h) * kChannels, fill);
  }
  bool empty() const { return data.empty(); }
  size_t num_pixels() const { return static_cast<size_t>(width) * static_cast<size_t>(height); }
  T& at(int u, int v, int c = 0) {
    return data[(static_cast<size_t>(v) * width + u) * kChannels + c];
  }
  const T& at(int u, int v, int c = 0) const {
    return data[(static_cast<size_t>(v) * width + u) * kChannels + c];
  }
  bool operator==(const Image& other) const {
    return width == other.width && height == other.height && data == other.data;
  }
  bool operator!=(const Image& other) const { return !(*this == other); }
};

/// Colour, 8 bits per channel, in R, G, B order.
using RgbImage = Image<std::uint8_t, 3>;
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
