#pragma once
/// @file
/// Pictures and videos: PNG files of colour, label and depth images, frame overlays (the
/// action-region outline and the time), MP4 videos and contact sheets.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/rendering/image.h"

namespace sagat::rendering {

/// A colour picture of a label image: a fixed colour per part (background dark grey, table
/// brown, object light grey, action region green, target orange, gripper violet, liquid blue),
/// and a distinct hashed colour for any further label.
RgbImage ColorizeLabels(const LabelImage& labels);

/// A grey picture of a depth image: near (`min_depth`) white to far (`max_depth`) dark, pixels
/// without depth (infinite) black. With min_depth ≥ max_depth (the default) the range is the
/// finite depths of the image itself.
RgbImage ColorizeDepth(const DepthImage& depth, double min_depth = 0, double max_depth = 0);

/// The colour image with, drawn over it, the outline of the mask's region (1 px, `outline`
/// colour, every contour) and, if time_s is finite, the time "t = 1.23 s" in the top-left
/// corner. Nullable: mask (no outline).
/// @throws InputError if the mask size differs from the image size.
RgbImage DrawOverlay(const RgbImage& rgb, const MaskImage* mask, double time_s,
                     const Eigen::Matrix<std::uint8_t, 3, 1>& outline = {255, 40, 40});

/// Images of one height side by side, with a `gap_px` white gap.
/// @throws InputError if the heights differ or the list is empty.
RgbImage ConcatenateHorizontally(const std::vector<RgbImage>& images, int gap_px = 4);

/// The three panels of `sagat render`, side by side with a `gap_px` white gap: the colour
/// image, ColorizeLabels(labels) and ColorizeDepth(depth).
/// @throws InputError if the images differ in height or one is empty.
RgbImage MakeRenderPanels(const RenderedFrame& frame, int gap_px = 4);

/// A grid of equal-size frames, `columns` wide, row by row, with a `gap_px` white gap; missing
/// cells of the last row stay white.
/// @throws InputError if there is no frame, the sizes differ or columns < 1.
RgbImage MakeContactSheet(const std::vector<RgbImage>& frames, int columns, int gap_px = 2);

/// The image below a white caption strip: one line of black text per entry of `lines`
/// (OpenCV's Hershey font, ASCII), each `line_height_px` high, text cut at the image's width.
/// @throws InputError if the image is empty or line_height_px < 8.
RgbImage AddCaption(const RgbImage& image, const std::vector<std::string>& lines,
                    int line_height_px = 18);

/// One row of a legend: a colour swatch (8-bit R, G, B) and its label (ASCII).
struct LegendEntry {
  std::string label;
  Eigen::Matrix<std::uint8_t, 3, 1> rgb = Eigen::Matrix<std::uint8_t, 3, 1>::Zero();
};

/// The image with a legend on a white box in its top-right corner: one row per entry, a swatch
/// and its label, rows about a twentieth of the image's height (at least 10 px). No entries:
/// the image unchanged. @throws InputError if the image is empty.
RgbImage DrawLegend(const RgbImage& image, const std::vector<LegendEntry>& entries);

/// Writes a PNG (through a temporary file renamed into place).
/// @throws InputError naming the path if it cannot be encoded or written.
void WritePng(const std::string& path, const RgbImage& image);
/// Writes ColorizeLabels(labels) as a PNG. @throws InputError as WritePng().
void WriteLabelPng(const std::string& path, const LabelImage& labels);
/// Writes ColorizeDepth(depth, min_depth, max_depth) as a PNG. @throws InputError as WritePng().
void WriteDepthPng(const std::string& path, const DepthImage& depth, double min_depth = 0,
                   double max_depth = 0);

/// Reads a PNG (or any format OpenCV reads) as RGB. @throws InputError if it cannot be read.
RgbImage ReadImage(const std::string& path);

/// An MP4 video (OpenCV VideoWriter): H.264 ('avc1', which browsers and notebooks play), or
/// MPEG-4 Part 2 ('mp4v') where OpenCV's FFmpeg has no H.264 encoder. Frames go to a temporary
/// file next to
/// `path`, renamed into place by Close(): a failed or abandoned video never replaces an
/// existing file. Not thread-safe; movable, not copyable.
class VideoWriter {
 public:
  /// Opens the video.
  /// @param[in] path output file, ending in .mp4.
  /// @param[in] width, height frame size (pixels), > 0.
  /// @param[in] fps frames per second, > 0 (the camera rate, 30 by default in the rollout).
  /// @throws InputError naming the path if the folder is missing or OpenCV cannot open an
  ///   'avc1' nor an 'mp4v' writer (an OpenCV build without a video backend).
  VideoWriter(const std::string& path, int width, int height, double fps = 30);
  ~VideoWriter();  ///< discards the temporary file unless Close() succeeded
  VideoWriter(VideoWriter&&) noexcept;
  VideoWriter& operator=(VideoWriter&&) noexcept;

  /// Appends a frame. @throws InputError if its size differs from the video's.
  void AddFrame(const RgbImage& rgb);
  /// Appends DrawOverlay(rgb, mask, time_s): the action-region outline and the time.
  /// Nullable: mask.
  void AddFrame(const RgbImage& rgb, const MaskImage* mask, double time_s);
  /// Finishes the file and moves it into place. @throws InputError if the rename fails.
  void Close();

  int frame_count() const;
  const std::string& path() const;
  /// The codec in use: "avc1" (H.264) or "mp4v" (the fallback).
  const std::string& codec() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What OpenCV reads back from a video file.
struct VideoInfo {
  int frame_count = 0;
  int width = 0;
  int height = 0;
  double fps = 0;
  std::string codec;  ///< the stream's four-character code, e.g. "avc1" (H.264) or "mp4v"
};

/// Number of frames (counted by decoding every frame), size and rate of a video file.
/// @throws InputError naming the path if it cannot be opened.
VideoInfo ReadVideoInfo(const std::string& path);

}  // namespace sagat::rendering
