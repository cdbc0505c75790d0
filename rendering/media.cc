#include "sagat/rendering/media.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"
#include "sagat/rendering/labels.h"

namespace sagat::rendering {
namespace {

cv::Mat Wrap(const RgbImage& image) {
  return cv::Mat(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
}

// a fixed colour for each part, then a hash for scene-specific labels
Eigen::Matrix<std::uint8_t, 3, 1> LabelColor(Label label) {
  static const std::uint8_t kParts[7][3] = {{40, 40, 40},  {150, 105, 60}, {200, 200, 200},
                                            {40, 220, 60}, {245, 150, 30}, {150, 80, 200},
                                            {40, 110, 240}};
  if (label < 7) return {kParts[label][0], kParts[label][1], kParts[label][2]};
  std::uint32_t x = label * 2654435761u;
  x ^= x >> 15;
  return {static_cast<std::uint8_t>(64 + (x & 0x7f)),
          static_cast<std::uint8_t>(64 + ((x >> 8) & 0x7f)),
          static_cast<std::uint8_t>(64 + ((x >> 16) & 0x7f))};
}

std::string FolderOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

RgbImage ColorizeLabels(const LabelImage& labels) {
  RgbImage out(labels.width, labels.height);
  for (size_t i = 0; i < labels.num_pixels(); ++i) {
    const auto c = LabelColor(labels.data[i]);
    out.data[3 * i] = c[0];
    out.data[3 * i + 1] = c[1];
    out.data[3 * i + 2] = c[2];
  }
  return out;
}

RgbImage ColorizeDepth(const DepthImage& depth, double min_depth, double max_depth) {
  if (!(min_depth < max_depth)) {
    min_depth = std::numeric_limits<double>::infinity();
    max_depth = -std::numeric_limits<double>::infinity();
    for (float d : depth.data) {
      if (std::isfinite(d)) {
        min_depth = std::min<double>(min_depth, d);
        max_depth = std::max<double>(max_depth, d);
      }
    }
    if (!(min_depth < max_depth)) max_depth = min_depth + 1;
  }
  RgbImage out(depth.width, depth.height);
  for (size_t i = 0; i < depth.num_pixels(); ++i) {
    const float d = depth.data[i];
    std::uint8_t g = 0;
    if (std::isfinite(d)) {
      const double s = std::clamp((d - min_depth) / (max_depth - min_depth), 0.0, 1.0);
      g = static_cast<std::uint8_t>(std::lround(255 - 200 * s));
    }
    out.data[3 * i] = out.data[3 * i + 1] = out.data[3 * i + 2] = g;
  }
  return out;
}

RgbImage DrawOverlay(const RgbImage& rgb, const MaskImage* mask, double time_s,
                     const Eigen::Matrix<std::uint8_t, 3, 1>& outline) {
  RgbImage out = rgb;
  cv::Mat canvas = Wrap(out);
  if (mask != nullptr && !mask->empty()) {
    if (mask->width != rgb.width || mask->height != rgb.height) {
      ThrowInputError("", "mask",
                      "size " + std::to_string(mask->width) + "x" + std::to_string(mask->height) +
                          " differs from the image's " + std::to_string(rgb.width) + "x" +
                          std::to_string(rgb.height));
    }
    cv::Mat m(mask->height, mask->width, CV_8UC1, const_cast<std::uint8_t*>(mask->data.data()));
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(m, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
    cv::drawContours(canvas, contours, -1, cv::Scalar(outline[0], outline[1], outline[2]), 1);
  }
  if (std::isfinite(time_s)) {
    std::ostringstream text;
    text << "t = " << std::fixed << std::setprecision(2) << time_s << " s";
    const double scale = std::max(0.35, rgb.height / 600.0);
    const cv::Point origin(4, 4 + static_cast<int>(std::lround(22 * scale)));
    cv::putText(canvas, text.str(), origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3,
                cv::LINE_AA);
    cv::putText(canvas, text.str(), origin, cv::FONT_HERSHEY_SIMPLEX, scale,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return out;
}

RgbImage ConcatenateHorizontally(const std::vector<RgbImage>& images, int gap_px) {
  if (images.empty()) ThrowInputError("", "images", "there is no image to concatenate");
  SAGAT_THROW_UNLESS(gap_px >= 0, gap_px);
  int width = 0;
  for (const auto& image : images) {
    if (image.height != images.front().height) {
      ThrowInputError("", "images",
                      "heights differ: " + std::to_string(image.height) + " and " +
                          std::to_string(images.front().height));
    }
    width += image.width;
  }
  width += gap_px * static_cast<int>(images.size() - 1);
  RgbImage out(width, images.front().height, 255);
  cv::Mat canvas = Wrap(out);
  int x = 0;
  for (const auto& image : images) {
    Wrap(image).copyTo(canvas(cv::Rect(x, 0, image.width, image.height)));
    x += image.width + gap_px;
  }
  return out;
}

RgbImage MakeRenderPanels(const RenderedFrame& frame, int gap_px) {
  if (frame.rgb.empty() || frame.labels.empty() || frame.depth.empty()) {
    ThrowInputError("", "frame", "has an empty image: render it first");
  }
  return ConcatenateHorizontally(
      {frame.rgb, ColorizeLabels(frame.labels), ColorizeDepth(frame.depth)}, gap_px);
}

RgbImage MakeContactSheet(const std::vector<RgbImage>& frames, int columns, int gap_px) {
  if (frames.empty()) ThrowInputError("", "frames", "there is no frame for the contact sheet");
  SAGAT_THROW_UNLESS(columns >= 1, columns);
  SAGAT_THROW_UNLESS(gap_px >= 0, gap_px);
  const int w = frames.front().width, h = frames.front().height;
  for (const auto& frame : frames) {
    if (frame.width != w || frame.height != h) {
      ThrowInputError("", "frames",
                      "sizes differ: " + std::to_string(frame.width) + "x" +
                          std::to_string(frame.height) + " and " + std::to_string(w) + "x" +
                          std::to_string(h));
    }
  }
  const int n = static_cast<int>(frames.size());
  const int cols = std::min(columns, n);
  const int rows = (n + cols - 1) / cols;
  RgbImage out(cols * w + (cols - 1) * gap_px, rows * h + (rows - 1) * gap_px, 255);
  cv::Mat canvas = Wrap(out);
  for (int i = 0; i < n; ++i) {
    const int x = (i % cols) * (w + gap_px), y = (i / cols) * (h + gap_px);
    Wrap(frames[i]).copyTo(canvas(cv::Rect(x, y, w, h)));
  }
  return out;
}

RgbImage AddCaption(const RgbImage& image, const std::vector<std::string>& lines,
                    int line_height_px) {
  if (image.empty()) ThrowInputError("", "image", "is empty");
  if (line_height_px < 8) {
    ThrowInputError("", "line_height_px",
                    "must be at least 8, got " + std::to_string(line_height_px));
  }
  const int strip = static_cast<int>(lines.size()) * line_height_px;
  RgbImage out(image.width, image.height + strip, 255);
  cv::Mat canvas = Wrap(out);
  Wrap(image).copyTo(canvas(cv::Rect(0, strip, image.width, image.height)));
  const double scale = 0.5 * line_height_px / 18.0;
  for (size_t i = 0; i < lines.size(); ++i) {
    const cv::Point origin(4, static_cast<int>(i + 1) * line_height_px - line_height_px / 4);
    cv::putText(canvas, lines[i], origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  return out;
}

RgbImage DrawLegend(const RgbImage& image, const std::vector<LegendEntry>& entries) {
  if (image.empty()) ThrowInputError("", "image", "is empty");
  RgbImage out = image;
  if (entries.empty()) return out;
  const int row = std::max(10, image.height / 20);
  const double scale = row / 26.0;
  int text_width = 0;
  for (const LegendEntry& e : entries) {
    int baseline = 0;
    text_width = std::max(
        text_width, cv::getTextSize(e.label, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width);
  }
  const int pad = std::max(2, row / 4);
  const int box_width = std::min(image.width, pad + row + pad + text_width + pad);
  const int box_height = std::min(image.height, pad + row * static_cast<int>(entries.size()) + pad);
  cv::Mat canvas = Wrap(out);
  const cv::Rect box(image.width - box_width, 0, box_width, box_height);
  canvas(box).setTo(cv::Scalar(255, 255, 255));
  cv::rectangle(canvas, box, cv::Scalar(120, 120, 120), 1);
  for (size_t i = 0; i < entries.size(); ++i) {
    const int top = pad + static_cast<int>(i) * row;
    if (top + row > box_height) break;
    const Eigen::Matrix<std::uint8_t, 3, 1>& c = entries[i].rgb;
    // the canvas wraps RGB memory: channels in R, G, B order
    const cv::Rect swatch(box.x + pad, top + 1, row - 2, row - 2);
    canvas(swatch).setTo(cv::Scalar(c[0], c[1], c[2]));
    cv::putText(canvas, entries[i].label, cv::Point(box.x + pad + row + pad, top + row - row / 4),
                cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  return out;
}

void WritePng(const std::string& path, const RgbImage& image) {
  if (image.empty()) ThrowInputError(path, "image", "is empty");
  cv::Mat bgr;
  cv::cvtColor(Wrap(image), bgr, cv::COLOR_RGB2BGR);
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", bgr, bytes)) ThrowInputError(path, "image", "PNG encoding failed");
  WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

void WriteLabelPng(const std::string& path, const LabelImage& labels) {
  WritePng(path, ColorizeLabels(labels));
}

void WriteDepthPng(const std::string& path, const DepthImage& depth, double min_depth,
                   double max_depth) {
  WritePng(path, ColorizeDepth(depth, min_depth, max_depth));
}

RgbImage ReadImage(const std::string& path) {
  // checked first: OpenCV would also print a warning to stderr for a missing file
  std::ifstream probe(path, std::ios::binary);
  if (!probe) ThrowInputError(path, "", "cannot be opened");
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) ThrowInputError(path, "", "cannot be read as an image");
  RgbImage out(bgr.cols, bgr.rows);
  cv::Mat rgb = Wrap(out);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return out;
}

// --- video ---------------------------------------------------------------------------------

struct VideoWriter::Impl {
  std::string path;
  std::string temporary_path;
  int width = 0;
  int height = 0;
  int frame_count = 0;
  bool closed = false;
  cv::VideoWriter writer;
  cv::Mat bgr;
  std::string codec;
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>()) {
  if (!EndsWith(path, ".mp4")) ThrowInputError(path, "video", "the file name must end in .mp4");
  if (width <= 0 || height <= 0) {
    ThrowInputError(
        path, "video",
        "frame size " + std::to_string(width) + "x" + std::to_string(height) + " must be positive");
  }
  if (!(fps > 0 && std::isfinite(fps))) {
    ThrowInputError(path, "video", "fps " + std::to_string(fps) + " must be positive");
  }
  if (access(FolderOf(path).c_str(), W_OK) != 0) {
    ThrowInputError(path, "video", "the folder " + FolderOf(path) + " is missing or not writable");
  }
  impl_->path = path;
  // the temporary file keeps the .mp4 ending: OpenCV picks the container by extension
  impl_->temporary_path =
      path.substr(0, path.size() - 4) + ".partial." + std::to_string(getpid()) + ".mp4";
  impl_->width = width;
  impl_->height = height;
  // H.264 plays in browsers and notebooks; MPEG-4 Part 2 where no H.264 encoder is present
  for (const char* codec : {"avc1", "mp4v"}) {
    impl_->writer.open(impl_->temporary_path,
                       cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]), fps,
                       cv::Size(width, height), /*isColor=*/true);
    if (impl_->writer.isOpened()) {
      impl_->codec = codec;
      return;
    }
  }
  std::remove(impl_->temporary_path.c_str());
  ThrowInputError(path, "video",
                  "OpenCV cannot open an 'avc1' or 'mp4v' MP4 writer (is OpenCV built with "
                  "FFmpeg?)");
}

VideoWriter::~VideoWriter() {
  if (impl_ == nullptr || impl_->closed) return;
  impl_->writer.release();
  std::remove(impl_->temporary_path.c_str());
}

VideoWriter::VideoWriter(VideoWriter&&) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&&) noexcept = default;

void VideoWriter::AddFrame(const RgbImage& rgb) {
  SAGAT_DEMAND(impl_ != nullptr && !impl_->closed);
  if (rgb.width != impl_->width || rgb.height != impl_->height) {
    ThrowInputError(impl_->path, "frame",
                    "size " + std::to_string(rgb.width) + "x" + std::to_string(rgb.height) +
                        " differs from the video's " + std::to_string(impl_->width) + "x" +
                        std::to_string(impl_->height));
  }
  cv::cvtColor(Wrap(rgb), impl_->bgr, cv::COLOR_RGB2BGR);
  impl_->writer.write(impl_->bgr);
  ++impl_->frame_count;
}

void VideoWriter::AddFrame(const RgbImage& rgb, const MaskImage* mask, double time_s) {
  AddFrame(DrawOverlay(rgb, mask, time_s));
}

void VideoWriter::Close() {
  SAGAT_DEMAND(impl_ != nullptr);
  if (impl_->closed) return;
  impl_->writer.release();
  if (std::rename(impl_->temporary_path.c_str(), impl_->path.c_str()) != 0) {
    std::remove(impl_->temporary_path.c_str());
    ThrowInputError(impl_->path, "video", "cannot move the finished video into place");
  }
  impl_->closed = true;
}

int VideoWriter::frame_count() const { return impl_->frame_count; }
const std::string& VideoWriter::codec() const { return impl_->codec; }
const std::string& VideoWriter::path() const { return impl_->path; }

VideoInfo ReadVideoInfo(const std::string& path) {
  cv::VideoCapture capture(path);
  if (!capture.isOpened()) ThrowInputError(path, "video", "OpenCV cannot open it");
  VideoInfo info;
  info.width = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
  info.height = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  info.fps = capture.get(cv::CAP_PROP_FPS);
  const auto fourcc = static_cast<uint32_t>(capture.get(cv::CAP_PROP_FOURCC));
  for (int i = 0; i < 4; ++i) info.codec += static_cast<char>((fourcc >> (8 * i)) & 0xff);
  cv::Mat frame;
  while (capture.read(frame)) ++info.frame_count;
  return info;
}

}  // namespace sagat::rendering
