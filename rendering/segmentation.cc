#include "sagat/rendering/segmentation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "sagat/common/error.h"

namespace sagat::rendering {
namespace {

cv::Mat WrapMask(const MaskImage& mask) {
  return cv::Mat(mask.height, mask.width, CV_8UC1, const_cast<std::uint8_t*>(mask.data.data()));
}

}  // namespace

void LabelSegmenter::Segment(const RenderedFrame& frame, MaskImage* mask) {
  SAGAT_DEMAND(mask != nullptr);
  if (frame.labels.empty()) ThrowInputError("", "frame.labels", "is empty: nothing to segment");
  mask->Resize(frame.labels.width, frame.labels.height);
  const std::uint32_t* labels = frame.labels.data.data();
  std::uint8_t* out = mask->data.data();
  const size_t n = frame.labels.num_pixels();
  for (size_t i = 0; i < n; ++i) out[i] = labels[i] == label_ ? 255 : 0;
}

std::string LabelSegmenter::name() const { return "label(" + LabelName(label_) + ")"; }

bool HsvRange::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  auto in = [](int x, int lo, int hi) { return x >= lo && x <= hi; };
  if (!in(hue_low, 0, 179) || !in(hue_high, 0, 179)) {
    return fail("field 'hue': [" + std::to_string(hue_low) + ", " + std::to_string(hue_high) +
                "] must lie in [0, 179]");
  }
  if (!in(saturation_low, 0, 255) || !in(saturation_high, 0, 255) ||
      saturation_low > saturation_high) {
    return fail("field 'saturation': [" + std::to_string(saturation_low) + ", " +
                std::to_string(saturation_high) + "] must be an interval in [0, 255]");
  }
  if (!in(value_low, 0, 255) || !in(value_high, 0, 255) || value_low > value_high) {
    return fail("field 'value': [" + std::to_string(value_low) + ", " + std::to_string(value_high) +
                "] must be an interval in [0, 255]");
  }
  return true;
}

ColorSegmenter::ColorSegmenter(const HsvRange& range, bool open_mask)
    : range_(range), open_mask_(open_mask) {
  std::string error;
  if (!range_.IsValid(&error)) throw InputError("colour segmenter: " + error);
}

HsvRange ColorSegmenter::RangeForColor(const Eigen::Vector3f& rgb, double hue_tolerance_deg,
                                       double min_saturation, double min_value) {
  SAGAT_THROW_UNLESS(rgb.allFinite() && rgb.minCoeff() >= 0 && rgb.maxCoeff() <= 1,
                     rgb.transpose());
  SAGAT_THROW_UNLESS(hue_tolerance_deg > 0 && hue_tolerance_deg < 90, hue_tolerance_deg);
  SAGAT_THROW_UNLESS(min_saturation >= 0 && min_saturation <= 1, min_saturation);
  SAGAT_THROW_UNLESS(min_value >= 0 && min_value <= 1, min_value);
  // the hue of the albedo, through OpenCV's own conversion
  cv::Mat pixel(1, 1, CV_32FC3, cv::Scalar(rgb.x(), rgb.y(), rgb.z()));
  cv::Mat hsv;
  cv::cvtColor(pixel, hsv, cv::COLOR_RGB2HSV);
  const cv::Vec3f h = hsv.at<cv::Vec3f>(0, 0);  // hue in degrees, S and V in [0, 1]
  if (h[1] < 0.05f) {
    ThrowInputError(
        "", "color",
        "a grey albedo has no hue to segment by (saturation " + std::to_string(h[1]) + ")");
  }
  HsvRange range;
  const int hue = static_cast<int>(std::lround(h[0] / 2)) % 180;
  const int tolerance = std::max(1, static_cast<int>(std::lround(hue_tolerance_deg / 2)));
  range.hue_low = (hue - tolerance + 180) % 180;
  range.hue_high = (hue + tolerance) % 180;
  range.saturation_low = static_cast<int>(std::lround(255 * min_saturation * h[1]));
  range.value_low = static_cast<int>(std::lround(255 * min_value));
  return range;
}

void ColorSegmenter::Segment(const RenderedFrame& frame, MaskImage* mask) {
  SAGAT_DEMAND(mask != nullptr);
  if (frame.rgb.empty()) ThrowInputError("", "frame.rgb", "is empty: nothing to segment");
  const int w = frame.rgb.width, h = frame.rgb.height;
  mask->Resize(w, h);
  hsv_scratch_.resize(frame.rgb.data.size());
  const cv::Mat rgb(h, w, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.data.data()));
  cv::Mat hsv(h, w, CV_8UC3, hsv_scratch_.data());
  cv::Mat out(h, w, CV_8UC1, mask->data.data());
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
  const cv::Scalar low_sv(0, range_.saturation_low, range_.value_low);
  const cv::Scalar high_sv(0, range_.saturation_high, range_.value_high);
  if (range_.hue_low <= range_.hue_high) {
    cv::inRange(hsv, cv::Scalar(range_.hue_low, low_sv[1], low_sv[2]),
                cv::Scalar(range_.hue_high, high_sv[1], high_sv[2]), out);
  } else {
    // the hue range wraps through 0: [low, 179] ∪ [0, high]
    cv::Mat upper;
    cv::inRange(hsv, cv::Scalar(range_.hue_low, low_sv[1], low_sv[2]),
                cv::Scalar(179, high_sv[1], high_sv[2]), out);
    cv::inRange(hsv, cv::Scalar(0, low_sv[1], low_sv[2]),
                cv::Scalar(range_.hue_high, high_sv[1], high_sv[2]), upper);
    cv::bitwise_or(out, upper, out);
  }
  if (open_mask_) {
    cv::morphologyEx(out, out, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  }
  SAGAT_DEMAND(out.data == mask->data.data());
}

std::string ColorSegmenter::name() const {
  return "color(h " + std::to_string(range_.hue_low) + "-" + std::to_string(range_.hue_high) +
         ", s>=" + std::to_string(range_.saturation_low) +
         ", v>=" + std::to_string(range_.value_low) + ")";
}

ActionRegionState CalcActionRegionState(const MaskImage& mask, double min_area_px) {
  ActionRegionState state;
  if (mask.empty()) return state;
  const cv::Mat m = WrapMask(mask);
  const cv::Moments moments = cv::moments(m, /*binaryImage=*/true);
  state.area_px = moments.m00;
  state.area_fraction = moments.m00 / static_cast<double>(mask.num_pixels());
  if (moments.m00 <= 0 || moments.m00 < min_area_px) {
    state.area_px = moments.m00;
    return state;
  }
  state.visible = true;
  state.centroid_px = Eigen::Vector2d(moments.m10 / moments.m00, moments.m01 / moments.m00);
  const double a = moments.mu20 / moments.m00;
  const double b = moments.mu11 / moments.m00;
  const double c = moments.mu02 / moments.m00;
  state.orientation_rad = 0.5 * std::atan2(2 * b, a - c);
  if (state.orientation_rad <= -M_PI / 2) state.orientation_rad += M_PI;
  const double mean = 0.5 * (a + c);
  const double radius = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  state.major_axis_px = 4 * std::sqrt(std::max(0.0, mean + radius));
  state.minor_axis_px = 4 * std::sqrt(std::max(0.0, mean - radius));
  const cv::Rect box = cv::boundingRect(m);
  state.bounding_box = PixelBox{box.x, box.y, box.width, box.height};
  return state;
}

namespace {

// The window both gaps look in: the region's box grown by kGapWindowPx, clipped to the image.
struct GapWindow {
  int x0, y0, x1, y1;
};
GapWindow CalcGapWindow(const PixelBox& b, int width, int height) {
  return {std::max(0, b.x - kGapWindowPx), std::max(0, b.y - kGapWindowPx),
          std::min(width, b.x + b.width + kGapWindowPx),
          std::min(height, b.y + b.height + kGapWindowPx)};
}

bool InView(const LabelImage& labels, Label label) {
  return std::find(labels.data.begin(), labels.data.end(), label) != labels.data.end();
}

}  // namespace

double CalcGapToLabel(const MaskImage& mask, const ActionRegionState& state,
                      const LabelImage& labels, Label label, GapScratch* scratch) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (mask.width != labels.width || mask.height != labels.height) {
    ThrowInputError("", "labels",
                    "the mask is " + std::to_string(mask.width) + "x" +
                        std::to_string(mask.height) + " but the label image " +
                        std::to_string(labels.width) + "x" + std::to_string(labels.height));
  }
  if (!state.visible || mask.empty()) return nan;
  // a label pixel outside the window is farther
  const PixelBox& b = state.bounding_box;
  const auto [x0, y0, x1, y1] = CalcGapWindow(b, mask.width, mask.height);
  const int w = x1 - x0, h = y1 - y0;
  if (w <= 0 || h <= 0) return nan;
  GapScratch local;
  GapScratch& s = scratch ? *scratch : local;
  s.free.resize(static_cast<size_t>(w) * h);
  s.distance.resize(static_cast<size_t>(w) * h);
  bool near = false;
  for (int v = 0; v < h; ++v) {
    const std::uint32_t* line = labels.data.data() + static_cast<size_t>(v + y0) * labels.width;
    std::uint8_t* out = s.free.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      const bool hit = line[u + x0] == label;
      out[u] = hit ? 0 : 255;
      near = near || hit;
    }
  }
  if (!near) {
    // farther than the window, or not in view at all
    return InView(labels, label) ? kGapWindowPx : nan;
  }
  const cv::Mat free(h, w, CV_8UC1, s.free.data());
  cv::Mat distance(h, w, CV_32FC1, s.distance.data());
  cv::distanceTransform(free, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  SAGAT_DEMAND(distance.data == reinterpret_cast<std::uint8_t*>(s.distance.data()));
  float gap = static_cast<float>(kGapWindowPx);
  for (int v = b.y; v < b.y + b.height; ++v) {
    const std::uint8_t* line = mask.data.data() + static_cast<size_t>(v) * mask.width;
    const float* d = s.distance.data() + static_cast<size_t>(v - y0) * w;
    for (int u = b.x; u < b.x + b.width; ++u) {
      if (line[u]) gap = std::min(gap, d[u - x0]);
    }
  }
  return gap;
}

namespace {

using DepthPoint = DepthGapScratch::Point;

// The smallest squared distance between a[::stride_a] and b[::stride_b], and that pair.
float NearestPair(const std::vector<DepthPoint>& a, const std::vector<DepthPoint>& b,
                  size_t stride_a, size_t stride_b, size_t* ia, size_t* ib) {
  float best = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < a.size(); i += stride_a) {
    for (size_t j = 0; j < b.size(); j += stride_b) {
      const float d = (a[i].p_W - b[j].p_W).squaredNorm();
      if (d < best) {
        best = d;
        *ia = i;
        *ib = j;
      }
    }
  }
  return best;
}

// The points of `from` within `radius` px (in u and in v) of `centre`.
void PointsNear(const std::vector<DepthPoint>& from, const DepthPoint& centre, int radius,
                std::vector<DepthPoint>* out) {
  out->clear();
  for (const DepthPoint& q : from) {
    if (std::abs(q.u - centre.u) <= radius && std::abs(q.v - centre.v) <= radius) out->push_back(q);
  }
}

}  // namespace

double CalcDepthGapToLabel(const Camera& camera, const MaskImage& mask,
                           const ActionRegionState& state, const LabelImage& labels,
                           const DepthImage& depth, Label label, DepthGapScratch* scratch) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (mask.width != labels.width || mask.height != labels.height || mask.width != depth.width ||
      mask.height != depth.height) {
    ThrowInputError("", "depth",
                    "the mask is " + std::to_string(mask.width) + "x" +
                        std::to_string(mask.height) + ", the label image " +
                        std::to_string(labels.width) + "x" + std::to_string(labels.height) +
                        " and the depth image " + std::to_string(depth.width) + "x" +
                        std::to_string(depth.height));
  }
  if (!state.visible || mask.empty()) return nan;
  const auto [x0, y0, x1, y1] = CalcGapWindow(state.bounding_box, mask.width, mask.height);
  DepthGapScratch local;
  DepthGapScratch& s = scratch ? *scratch : local;
  s.region.clear();
  s.label.clear();
  for (int v = y0; v < y1; ++v) {
    for (int u = x0; u < x1; ++u) {
      const size_t i = static_cast<size_t>(v) * mask.width + u;
      const bool in_region = mask.data[i] != 0, in_label = labels.data[i] == label;
      const float z = depth.data[i];
      if ((!in_region && !in_label) || !std::isfinite(z)) continue;
      const DepthPoint q{camera.Unproject(Eigen::Vector2d(u, v), z).cast<float>(), u, v};
      if (in_region) s.region.push_back(q);
      if (in_label) s.label.push_back(q);
    }
  }
  if (s.region.empty()) return nan;
  if (s.label.empty()) return InView(labels, label) ? kDepthGapFarM : nan;
  // a raster subsample of about 400 points each, then full resolution near its nearest pair
  const int stride_region = std::max(1, static_cast<int>(std::sqrt(s.region.size() / 400.0)));
  const int stride_label = std::max(1, static_cast<int>(std::sqrt(s.label.size() / 400.0)));
  size_t ir = 0, il = 0;
  float best = NearestPair(s.region, s.label, static_cast<size_t>(stride_region) * stride_region,
                           static_cast<size_t>(stride_label) * stride_label, &ir, &il);
  const int radius = 4 * std::max(stride_region, stride_label) + 2;
  PointsNear(s.region, s.region[ir], radius, &s.region_near);
  PointsNear(s.label, s.label[il], radius, &s.label_near);
  size_t jr = 0, jl = 0;
  best = std::min(best, NearestPair(s.region_near, s.label_near, 1, 1, &jr, &jl));
  return std::sqrt(best);
}

double CalcMaskIou(const MaskImage& a, const MaskImage& b) {
  if (a.width != b.width || a.height != b.height) {
    ThrowInputError("", "mask",
                    "sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                        " and " + std::to_string(b.width) + "x" + std::to_string(b.height));
  }
  size_t both = 0, either = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    const bool x = a.data[i] != 0, y = b.data[i] != 0;
    both += x && y;
    either += x || y;
  }
  return either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
}

}  // namespace sagat::rendering
