#pragma once
/// @file
/// Images as values: a row-major pixel grid with interleaved channels, and 8-bit RGB colour.
/// Shared by the camera's renders (rendering/image.h adds labels, depth and masks) and the
/// plots (plot/plot.h).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sagat {

/// A row-major image with interleaved channels. Row 0 is the top row of the picture and
/// column 0 its left column, so pixel (u, v) = (column, row) matches the camera's pixel
/// coordinates (see rendering::Camera). Value type: copyable and movable; not synchronised.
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

}  // namespace sagat
