#include "sagat/plot/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/freetype.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"

namespace sagat::plot {
namespace {

constexpr const char* kFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr const char* kBoldFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
constexpr int kShift = 4;  // sub-pixel bits of OpenCV's drawing calls
constexpr double kSub = 1 << kShift;

cv::Scalar ToScalar(const PlotColor& c) { return cv::Scalar(c[0], c[1], c[2]); }
cv::Point Sub(double u, double v) {
  return cv::Point(static_cast<int>(std::lround(u * kSub)),
                   static_cast<int>(std::lround(v * kSub)));
}
cv::Point Sub(const Eigen::Vector2d& p) { return Sub(p.x(), p.y()); }

bool FileExists(const char* path) { return std::ifstream(path).good(); }

// Text in DejaVu Sans through FreeType when the font is installed, else OpenCV's Hershey font
// (ASCII only). `y` is the baseline.
class TextPainter {
 public:
  TextPainter() {
    if (!FileExists(kFontFile)) return;
    try {
      regular_ = cv::freetype::createFreeType2();
      regular_->loadFontData(kFontFile, 0);
      bold_ = cv::freetype::createFreeType2();
      bold_->loadFontData(FileExists(kBoldFontFile) ? kBoldFontFile : kFontFile, 0);
    } catch (const cv::Exception&) {
      regular_.release();
      bold_.release();
    }
  }

  // width and height (above the baseline) in pixels
  cv::Size Measure(const std::string& text, double px, bool bold = false) const {
    if (text.empty()) return {0, 0};
    int baseline = 0;
    if (regular_) {
      const cv::Size size = Font(bold)->getTextSize(text, Height(px), -1, &baseline);
      return {size.width, static_cast<int>(std::lround(0.75 * px))};
    }
    const cv::Size size = cv::getTextSize(Ascii(text), cv::FONT_HERSHEY_SIMPLEX, HersheyScale(px),
                                          bold ? 2 : 1, &baseline);
    return size;
  }

  void Draw(cv::Mat* image, const std::string& text, double x, double y, double px,
            const PlotColor& color, bool bold = false) const {
    if (text.empty()) return;
    const cv::Point origin(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
    if (regular_) {
      Font(bold)->putText(*image, text, origin, Height(px), ToScalar(color), -1, cv::LINE_AA, true);
    } else {
      cv::putText(*image, Ascii(text), origin, cv::FONT_HERSHEY_SIMPLEX, HersheyScale(px),
                  ToScalar(color), bold ? 2 : 1, cv::LINE_AA);
    }
  }

  // Text turned a quarter counter-clockwise (reading upwards); (x, y) is the top-left corner
  // of the turned text's box.
  void DrawUpright(cv::Mat* image, const std::string& text, double x, double y, double px,
                   const PlotColor& color) const {
    const cv::Size size = Measure(text, px);
    if (size.width == 0) return;
    const int descent = static_cast<int>(std::ceil(0.3 * px));
    cv::Mat ink(size.height + descent + 2, size.width + 2, CV_8UC3, cv::Scalar(0, 0, 0));
    Draw(&ink, text, 1, size.height + 1, px, PlotColor(255, 255, 255));
    cv::Mat turned;
    cv::rotate(ink, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int u0 = static_cast<int>(std::lround(x)), v0 = static_cast<int>(std::lround(y));
    for (int v = 0; v < turned.rows; ++v) {
      for (int u = 0; u < turned.cols; ++u) {
        const int iu = u0 + u, iv = v0 + v;
        if (iu < 0 || iv < 0 || iu >= image->cols || iv >= image->rows) continue;
        const double a = turned.at<cv::Vec3b>(v, u)[0] / 255.0;
        if (a == 0) continue;
        cv::Vec3b& pixel = image->at<cv::Vec3b>(iv, iu);
        for (int c = 0; c < 3; ++c) {
          pixel[c] = static_cast<std::uint8_t>(std::lround((1 - a) * pixel[c] + a * color[c]));
        }
      }
    }
  }

 private:
  const cv::Ptr<cv::freetype::FreeType2>& Font(bool bold) const { return bold ? bold_ : regular_; }
  static int Height(double px) { return std::max(6, static_cast<int>(std::lround(px))); }
  static double HersheyScale(double px) { return px / 30.0; }
  static std::string Ascii(const std::string& text) {
    std::string out;
    for (size_t i = 0; i < text.size(); ++i) {
      const unsigned char c = text[i];
      if (c < 0x80) {
        out += static_cast<char>(c);
      } else if ((c & 0xC0) != 0x80) {
        out += '?';  // the first byte of a multi-byte character
      }
    }
    return out;
  }

  cv::Ptr<cv::freetype::FreeType2> regular_, bold_;
};

// a "nice" step (1, 2, 2.5 or 5 × 10^k) giving about `wanted` intervals over `range`
double NiceStep(double range, int wanted) {
  if (!(range > 0)) return 1;
  const double raw = range / std::max(1, wanted);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  double nice = 10;
  if (fraction <= 1) {
    nice = 1;
  } else if (fraction <= 2) {
    nice = 2;
  } else if (fraction <= 2.5) {
    nice = 2.5;
  } else if (fraction <= 5) {
    nice = 5;
  }
  return nice * magnitude;
}

struct Range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    min = std::min(min, v);
    max = std::max(max, v);
  }
  bool valid() const { return min <= max; }
};

struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
};

std::string FormatNumber(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  std::string s = text;
  if (s.find_first_not_of("-0.") == std::string::npos)
    s = decimals > 0 ? s.substr(s[0] == '-') : "0";
  return s;
}

Ticks MakeTicks(double min, double max, int wanted) {
  Ticks ticks;
  const double step = NiceStep(max - min, wanted);
  const int decimals = std::max(
      0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)) +
             (std::fabs(step / std::pow(10.0, std::floor(std::log10(step))) - 2.5) < 1e-9 ? 1 : 0));
  const double first = std::ceil(min / step - 1e-9) * step;
  for (int i = 0;; ++i) {
    const double v = first + i * step;
    if (v > max + 1e-9 * step || i > 1000) break;
    ticks.values.push_back(v);
    ticks.labels.push_back(FormatNumber(v, decimals));
  }
  return ticks;
}

// fits an axis to the data: a margin, then whole tick steps (unless fixed)
void FitAxis(const PlotAxis& axis, Range data, double margin, bool from_zero, int wanted,
             double* min, double* max) {
  if (axis.fixed()) {
    *min = axis.min;
    *max = axis.max;
    return;
  }
  if (!data.valid()) data = Range{0, 1};
  if (from_zero) data.Add(0);
  if (data.max - data.min < 1e-12) {
    const double pad = data.max != 0 ? 0.1 * std::fabs(data.max) : 1;
    data.min -= pad;
    data.max += pad;
  }
  const double pad = margin * (data.max - data.min);
  double lo = data.min - pad, hi = data.max + pad;
  // the margin never crosses zero (non-negative data keep a zero baseline)
  if (data.min >= 0) lo = std::max(0.0, lo);
  if (data.max <= 0) hi = std::min(0.0, hi);
  // widened to whole tick steps unless that adds more than 12 % of the range
  const double step = NiceStep(hi - lo, wanted);
  const double lo_tick = std::floor(lo / step + 1e-9) * step;
  const double hi_tick = std::ceil(hi / step - 1e-9) * step;
  *min = lo - lo_tick <= 0.12 * (hi - lo) ? lo_tick : lo;
  *max = hi_tick - hi <= 0.12 * (hi - lo) ? hi_tick : hi;
}

// dash pattern along a polyline in pixels (on, off)
void DrawStyledPolyline(cv::Mat* image, const std::vector<Eigen::Vector2d>& points,
                        const PlotColor& color, int thickness, LineStyle style, bool closed) {
  if (style == LineStyle::kNone || points.size() < 2) return;
  std::vector<Eigen::Vector2d> path = points;
  if (closed) path.push_back(points.front());
  if (style == LineStyle::kSolid) {
    std::vector<cv::Point> sub;
    for (const auto& p : path) sub.push_back(Sub(p));
    cv::polylines(*image, sub, false, ToScalar(color), thickness, cv::LINE_AA, kShift);
    return;
  }
  const double on = style == LineStyle::kDashed ? 4.0 * thickness + 4 : 1.2 * thickness + 0.5;
  const double off = style == LineStyle::kDashed ? 2.5 * thickness + 3 : 1.8 * thickness + 2;
  double phase = 0;  // distance into the current on+off period
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path[i], b = path[i + 1];
    const double length = (b - a).norm();
    double s = 0;
    while (s < length) {
      const bool drawing = phase < on;
      const double left = drawing ? on - phase : on + off - phase;
      const double step = std::min(left, length - s);
      if (drawing) {
        cv::line(*image, Sub(a + (b - a) * (s / length)), Sub(a + (b - a) * ((s + step) / length)),
                 ToScalar(color), thickness, cv::LINE_AA, kShift);
      }
      s += step;
      phase += step;
      if (phase >= on + off - 1e-9) phase = 0;
    }
  }
}

void DrawMarker(cv::Mat* image, const Eigen::Vector2d& p, MarkerShape shape, double r,
                const PlotColor& color, bool filled, int thickness) {
  const cv::Scalar c = ToScalar(color);
  auto polygon = [&](const std::vector<Eigen::Vector2d>& offsets) {
    std::vector<cv::Point> pts;
    for (const auto& o : offsets) pts.push_back(Sub(p + o));
    if (filled) {
      cv::fillPoly(*image, std::vector<std::vector<cv::Point>>{pts}, c, cv::LINE_AA, kShift);
    } else {
      cv::polylines(*image, pts, true, c, thickness, cv::LINE_AA, kShift);
    }
  };
  switch (shape) {
    case MarkerShape::kNone:
      return;
    case MarkerShape::kCircle:
      cv::circle(*image, Sub(p), static_cast<int>(std::lround(r * kSub)), c,
                 filled ? cv::FILLED : thickness, cv::LINE_AA, kShift);
      return;
    case MarkerShape::kSquare: {
      const double h = 0.88 * r;
      polygon({{-h, -h}, {h, -h}, {h, h}, {-h, h}});
      return;
    }
    case MarkerShape::kTriangle:
      polygon({{0, -1.15 * r}, {1.0 * r, 0.6 * r}, {-1.0 * r, 0.6 * r}});
      return;
    case MarkerShape::kDiamond:
      polygon({{0, -1.2 * r}, {1.2 * r, 0}, {0, 1.2 * r}, {-1.2 * r, 0}});
      return;
    case MarkerShape::kCross:
      cv::line(*image, Sub(p + Eigen::Vector2d(-r, -r)), Sub(p + Eigen::Vector2d(r, r)), c,
               std::max(1, thickness), cv::LINE_AA, kShift);
      cv::line(*image, Sub(p + Eigen::Vector2d(-r, r)), Sub(p + Eigen::Vector2d(r, -r)), c,
               std::max(1, thickness), cv::LINE_AA, kShift);
      return;
  }
}

// a translucent fill of a polygon (pixels)
void FillTranslucent(cv::Mat* image, const std::vector<Eigen::Vector2d>& points,
                     const PlotColor& color, double opacity) {
  if (points.size() < 3) return;
  cv::Mat layer = image->clone();
  std::vector<cv::Point> pts;
  for (const auto& p : points) pts.push_back(Sub(p));
  cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{pts}, ToScalar(color), cv::LINE_AA,
               kShift);
  cv::addWeighted(layer, opacity, *image, 1 - opacity, 0, *image);
}

enum class LegendSymbol { kBox, kLine, kOutline };
struct LegendEntry {
  std::string label;
  LegendSymbol symbol = LegendSymbol::kLine;
  PlotColor color{0, 0, 0};
  LineStyle line = LineStyle::kSolid;
  MarkerShape marker = MarkerShape::kNone;
  bool filled_markers = true;
};

PlotColor Resolve(const SeriesColor& color, int index) {
  return color.automatic ? PaletteColor(index) : color.rgb;
}

void CheckSizes(size_t expected, size_t got, const std::string& field) {
  if (expected != got) {
    ThrowInputError(
        "", field,
        std::to_string(got) + " values where " + std::to_string(expected) + " are needed");
  }
}

void Validate(const Plot& plot, int width, int height) {
  if (width < 160 || height < 120) {
    ThrowInputError(
        "", "size",
        std::to_string(width) + " x " + std::to_string(height) + " px is below 160 x 120");
  }
  if (plot.bars.size() > 1) ThrowInputError("", "bars", "at most one bar chart per plot");
  for (size_t i = 0; i < plot.lines.size(); ++i) {
    const LineSeries& s = plot.lines[i];
    const std::string name = "lines[" + std::to_string(i) + "]";
    CheckSizes(s.x.size(), s.y.size(), name + ".y");
    if (!s.y_low.empty() || !s.y_high.empty()) {
      CheckSizes(s.x.size(), s.y_low.size(), name + ".y_low");
      CheckSizes(s.x.size(), s.y_high.size(), name + ".y_high");
    }
  }
  for (size_t i = 0; i < plot.areas.size(); ++i) {
    const StackedArea& a = plot.areas[i];
    const std::string name = "areas[" + std::to_string(i) + "]";
    if (!a.labels.empty()) CheckSizes(a.layers.size(), a.labels.size(), name + ".labels");
    if (!a.colors.empty()) CheckSizes(a.layers.size(), a.colors.size(), name + ".colors");
    for (size_t k = 0; k < a.layers.size(); ++k) {
      const std::string layer = name + ".layers[" + std::to_string(k) + "]";
      CheckSizes(a.x.size(), a.layers[k].size(), layer);
      for (const double v : a.layers[k]) {
        if (!std::isfinite(v) || v < 0)
          ThrowInputError("", layer, "value " + std::to_string(v) + " is not finite and >= 0");
      }
    }
  }
  for (const BarChart& chart : plot.bars) {
    for (size_t i = 0; i < chart.series.size(); ++i) {
      const BarSeries& s = chart.series[i];
      const std::string name = "bars[0].series[" + std::to_string(i) + "]";
      CheckSizes(chart.categories.size(), s.values.size(), name + ".values");
      if (!s.low.empty() || !s.high.empty()) {
        CheckSizes(chart.categories.size(), s.low.size(), name + ".low");
        CheckSizes(chart.categories.size(), s.high.size(), name + ".high");
      }
      for (const double v : s.values) {
        if (!std::isfinite(v)) ThrowInputError("", name + ".values", "a value is not finite");
      }
    }
  }
}

// Draws one plot: the shared measures, the layout and one method per layer, in the order
// DrawPlot calls them. Members are set by the layout stages and read by the drawing ones.
class PlotPainter {
 public:
  PlotPainter(const Plot& drawn, int width_px, int height_px)
      : plot(drawn),
        style(drawn.style),
        width(width_px),
        height(height_px),
        s(std::min(width_px / 800.0, height_px / 500.0) * style.scale),
        font(style.font_px * s),
        label_font(1.1 * font),
        title_font(1.3 * font),
        pad(8 * s),
        tick_length(static_cast<int>(std::lround(5 * s))),
        row_height(1.45 * font),
        symbol_width(28 * s) {}

  // The data's extent on both axes.
  void FindDataRanges() {
    for (const StackedArea& a : plot.areas) {
      for (size_t i = 0; i < a.x.size(); ++i) {
        double total = 0;
        for (const auto& layer : a.layers) total += layer[i];
        xr.Add(a.x[i]);
        yr.Add(total);
      }
      from_zero_y = true;
    }
    for (const BarChart& chart : plot.bars) {
      bars_present = !chart.categories.empty();
      xr.Add(-0.5);
      xr.Add(chart.categories.size() - 0.5);
      for (const BarSeries& b : chart.series) {
        for (size_t i = 0; i < b.values.size(); ++i) {
          yr.Add(b.values[i]);
          if (!b.high.empty()) yr.Add(b.high[i]);
          if (!b.low.empty()) yr.Add(b.low[i]);
        }
      }
      from_zero_y = true;
    }
    for (const LineSeries& l : plot.lines) {
      for (size_t i = 0; i < l.x.size(); ++i) {
        if (!std::isfinite(l.x[i]) || !std::isfinite(l.y[i])) continue;
        xr.Add(l.x[i]);
        yr.Add(l.y[i]);
        if (!l.y_low.empty()) yr.Add(l.y_low[i]);
        if (!l.y_high.empty()) yr.Add(l.y_high[i]);
      }
    }
    for (const PlotCircle& c : plot.circles) {
      xr.Add(c.center.x() - c.radius);
      xr.Add(c.center.x() + c.radius);
      yr.Add(c.center.y() - c.radius);
      yr.Add(c.center.y() + c.radius);
    }
    for (const PlotPolygon& p : plot.polygons) {
      for (const auto& q : p.points) {
        xr.Add(q.x());
        yr.Add(q.y());
      }
    }
    for (const ReferenceLine& r : plot.reference_lines) {
      (r.orientation == ReferenceLine::kVertical ? xr : yr).Add(r.value);
    }
  }

  // The margins (title on top, tick labels and the axis label at the bottom and on the left),
  // the legend's entries and size, then the axes' ranges and ticks.
  void Layout() {
    // category labels under the bars: flat, or turned upright when they would overlap
    if (bars_present) categories = plot.bars.front().categories;
    widest_category = 0;
    for (const auto& c : categories)
      widest_category = std::max(widest_category, text.Measure(c, font).width);

    // margins: title on top, tick labels and the axis label at the bottom and on the left
    const cv::Size tick_text = text.Measure("0", font);
    layout.top =
        static_cast<int>(std::lround(pad + (plot.title.empty() ? 0.5 * font : title_font * 1.5)));
    const int provisional_width = static_cast<int>(width * 0.8);
    upright_categories =
        bars_present &&
        widest_category > 0.9 * provisional_width / std::max<size_t>(1, categories.size());
    const double x_tick_band = upright_categories
                                   ? std::min<double>(widest_category, 0.35 * height) + 0.3 * font
                                   : tick_text.height + 0.3 * font;
    layout.bottom =
        height - static_cast<int>(std::lround(pad + tick_length + 0.5 * font + x_tick_band +
                                              (plot.x_axis.label.empty() ? 0 : label_font * 1.6)));

    CollectLegend();
    show_legend = plot.legend != LegendPosition::kNone && !legend.empty();
    int legend_text_width = 0;
    for (const auto& e : legend)
      legend_text_width = std::max(legend_text_width, text.Measure(e.label, font).width);
    legend_width = static_cast<int>(std::lround(symbol_width + 3 * pad + legend_text_width));
    legend_height = static_cast<int>(std::lround(row_height * legend.size() + pad));

    // the y axis first (its tick labels set the left margin), then the x axis
    const int wanted_y = std::max(
        3, std::min(10, (layout.bottom - layout.top) / static_cast<int>(std::max(1.0, 55 * s))));
    FitAxis(plot.y_axis, yr, 0.04, from_zero_y, wanted_y, &y_min, &y_max);
    if (bars_present && !plot.y_axis.fixed() && yr.valid() && yr.min >= 0) y_min = 0;
    const bool bar_x = bars_present && !plot.x_axis.fixed();
    if (bar_x) {
      x_min = -0.5;
      x_max = categories.size() - 0.5;
    }
    auto left_margin = [&](const Ticks& ticks) {
      int widest = 0;
      for (const auto& l : ticks.labels) widest = std::max(widest, text.Measure(l, font).width);
      return static_cast<int>(std::lround(pad + (plot.y_axis.label.empty() ? 0 : label_font * 1.6) +
                                          widest + 0.5 * font + tick_length));
    };
    y_ticks = MakeTicks(y_min, y_max, wanted_y);
    layout.left = left_margin(y_ticks);
    layout.right =
        width - static_cast<int>(std::lround(
                    pad * 2 + (show_legend && plot.legend == LegendPosition::kOutsideRight
                                   ? legend_width + pad
                                   : 0)));
    const int wanted_x = std::max(
        3, std::min(10, (layout.right - layout.left) / static_cast<int>(std::max(1.0, 90 * s))));
    // markers at the ends need a margin; lines over time fill the width
    bool has_markers = false;
    for (const LineSeries& l : plot.lines)
      has_markers = has_markers || l.marker != MarkerShape::kNone;
    if (!bar_x) FitAxis(plot.x_axis, xr, has_markers ? 0.03 : 0.0, false, wanted_x, &x_min, &x_max);
    // with equal aspect, widen the range that is short in pixels per unit
    if (plot.equal_aspect) {
      const double pw = layout.right - layout.left, ph = layout.bottom - layout.top;
      const double units_per_px = std::max((x_max - x_min) / pw, (y_max - y_min) / ph);
      const double xc = 0.5 * (x_min + x_max), yc = 0.5 * (y_min + y_max);
      x_min = xc - 0.5 * units_per_px * pw;
      x_max = xc + 0.5 * units_per_px * pw;
      y_min = yc - 0.5 * units_per_px * ph;
      y_max = yc + 0.5 * units_per_px * ph;
      y_ticks = MakeTicks(y_min, y_max, wanted_y);
    }
    if (!bar_x) x_ticks = MakeTicks(x_min, x_max, wanted_x);
    layout.x_min = x_min;
    layout.x_max = x_max;
    layout.y_min = y_min;
    layout.y_max = y_max;
  }

  // The legend's entries: labelled layers, bar series, polygons, circles and lines.
  void CollectLegend() {
    for (const StackedArea& a : plot.areas) {
      for (size_t k = 0; k < a.layers.size(); ++k) {
        if (k < a.labels.size() && !a.labels[k].empty()) {
          legend.push_back({a.labels[k], LegendSymbol::kBox,
                            a.colors.empty() ? PaletteColor(k) : Resolve(a.colors[k], k)});
        }
      }
    }
    for (const BarChart& chart : plot.bars) {
      for (size_t k = 0; k < chart.series.size(); ++k) {
        if (!chart.series[k].label.empty()) {
          legend.push_back(
              {chart.series[k].label, LegendSymbol::kBox, Resolve(chart.series[k].color, k)});
        }
      }
    }
    for (const PlotPolygon& p : plot.polygons) {
      if (!p.label.empty()) {
        legend.push_back(
            {p.label, p.filled ? LegendSymbol::kBox : LegendSymbol::kLine, p.color, p.line});
      }
    }
    for (const PlotCircle& c : plot.circles) {
      if (!c.label.empty()) {
        legend.push_back(
            {c.label, c.filled ? LegendSymbol::kBox : LegendSymbol::kOutline, c.color});
      }
    }
    for (size_t k = 0; k < plot.lines.size(); ++k) {
      const LineSeries& l = plot.lines[k];
      if (!l.label.empty()) {
        legend.push_back({l.label, LegendSymbol::kLine, Resolve(l.color, k), l.line, l.marker,
                          l.filled_markers});
      }
    }
  }

  void DrawGrid(cv::Mat& image) const {
    if (style.grid) {
      for (const double v : y_ticks.values) {
        const double row = px(x_min, v).y();
        cv::line(image, Sub(layout.left, row), Sub(layout.right, row), ToScalar(style.grid_color),
                 1, cv::LINE_AA, kShift);
      }
      for (const double v : x_ticks.values) {
        const double col = px(v, y_min).x();
        cv::line(image, Sub(col, layout.top), Sub(col, layout.bottom), ToScalar(style.grid_color),
                 1, cv::LINE_AA, kShift);
      }
    }
  }

  // The data, drawn on a copy and clipped to the plotting area.
  void DrawData(cv::Mat& image) const {
    const cv::Rect area(layout.left, layout.top, layout.right - layout.left + 1,
                        layout.bottom - layout.top + 1);
    cv::Mat data = image.clone();
    for (const StackedArea& a : plot.areas) {
      std::vector<double> below(a.x.size(), 0.0);
      for (size_t k = 0; k < a.layers.size(); ++k) {
        std::vector<cv::Point> polygon;
        std::vector<double> above(a.x.size());
        for (size_t i = 0; i < a.x.size(); ++i) {
          above[i] = below[i] + a.layers[k][i];
          polygon.push_back(Sub(px(a.x[i], above[i])));
        }
        for (size_t i = a.x.size(); i-- > 0;) polygon.push_back(Sub(px(a.x[i], below[i])));
        const PlotColor color = a.colors.empty() ? PaletteColor(k) : Resolve(a.colors[k], k);
        if (polygon.size() >= 3) {
          cv::fillPoly(data, std::vector<std::vector<cv::Point>>{polygon}, ToScalar(color),
                       cv::LINE_8, kShift);
        }
        below = above;
      }
    }
    for (const BarChart& chart : plot.bars) {
      const size_t n = std::max<size_t>(1, chart.series.size());
      const double group = 0.8, bar = group / n;
      for (size_t k = 0; k < chart.series.size(); ++k) {
        const BarSeries& b = chart.series[k];
        const PlotColor color = Resolve(b.color, k);
        for (size_t i = 0; i < b.values.size(); ++i) {
          const double x0 = i - 0.5 * group + k * bar, x1 = x0 + bar;
          const double base = std::max(y_min, std::min(y_max, 0.0));
          const Eigen::Vector2d p0 = px(x0, base), p1 = px(x1, b.values[i]);
          cv::rectangle(data, Sub(std::min(p0.x(), p1.x()) + 0.5, std::min(p0.y(), p1.y())),
                        Sub(std::max(p0.x(), p1.x()) - 0.5, std::max(p0.y(), p1.y())),
                        ToScalar(color), cv::FILLED, cv::LINE_AA, kShift);
          if (!b.low.empty()) {
            const double xc = 0.5 * (x0 + x1);
            const Eigen::Vector2d lo = px(xc, b.low[i]), hi = px(xc, b.high[i]);
            const double cap = std::min(6 * s, 0.3 * std::fabs(p1.x() - p0.x()));
            const cv::Scalar ink(30, 30, 30);
            cv::line(data, Sub(lo), Sub(hi), ink, thickness(1.5), cv::LINE_AA, kShift);
            cv::line(data, Sub(lo.x() - cap, lo.y()), Sub(lo.x() + cap, lo.y()), ink,
                     thickness(1.5), cv::LINE_AA, kShift);
            cv::line(data, Sub(hi.x() - cap, hi.y()), Sub(hi.x() + cap, hi.y()), ink,
                     thickness(1.5), cv::LINE_AA, kShift);
          }
        }
      }
    }
    for (const PlotPolygon& p : plot.polygons) {
      std::vector<Eigen::Vector2d> pts;
      for (const auto& q : p.points) pts.push_back(px(q.x(), q.y()));
      if (p.filled) {
        FillTranslucent(&data, pts, p.color, 0.35);
      }
      DrawStyledPolyline(&data, pts, p.color, thickness(p.line_width), p.line, p.closed);
    }
    for (const PlotCircle& c : plot.circles) {
      std::vector<Eigen::Vector2d> pts;
      for (int i = 0; i < 96; ++i) {
        const double a = 2 * M_PI * i / 96;
        pts.push_back(
            px(c.center.x() + c.radius * std::cos(a), c.center.y() + c.radius * std::sin(a)));
      }
      if (c.filled) FillTranslucent(&data, pts, c.color, 0.35);
      DrawStyledPolyline(&data, pts, c.color, thickness(c.line_width), LineStyle::kSolid, true);
    }
    DrawLines(data);
    for (const ReferenceLine& r : plot.reference_lines) {
      const bool vertical = r.orientation == ReferenceLine::kVertical;
      const Eigen::Vector2d a = vertical ? px(r.value, y_min) : px(x_min, r.value);
      const Eigen::Vector2d b = vertical ? px(r.value, y_max) : px(x_max, r.value);
      DrawStyledPolyline(&data, {a, b}, r.color, thickness(r.line_width), r.line, false);
    }
    data(area).copyTo(image(area));
  }

  // The line series: uncertainty under the line, the line broken at non-finite points, error
  // bars, markers.
  void DrawLines(cv::Mat& data) const {
    for (size_t k = 0; k < plot.lines.size(); ++k) {
      const LineSeries& l = plot.lines[k];
      const PlotColor color = Resolve(l.color, k);
      const bool has_errors = !l.y_low.empty();
      // uncertainty first, under the line
      if (has_errors && l.error_display == ErrorDisplay::kBand) {
        std::vector<Eigen::Vector2d> band;
        for (size_t i = 0; i < l.x.size(); ++i) band.push_back(px(l.x[i], l.y_high[i]));
        for (size_t i = l.x.size(); i-- > 0;) band.push_back(px(l.x[i], l.y_low[i]));
        FillTranslucent(&data, band, color, 0.22);
      }
      // the line, broken at non-finite points
      std::vector<Eigen::Vector2d> run;
      auto flush = [&] {
        DrawStyledPolyline(&data, run, color, thickness(l.line_width), l.line, false);
        run.clear();
      };
      for (size_t i = 0; i < l.x.size(); ++i) {
        if (!std::isfinite(l.x[i]) || !std::isfinite(l.y[i])) {
          flush();
          continue;
        }
        if (l.steps && !run.empty())
          run.push_back(Eigen::Vector2d(px(l.x[i], l.y[i - 1]).x(), run.back().y()));
        run.push_back(px(l.x[i], l.y[i]));
      }
      flush();
      if (has_errors && l.error_display == ErrorDisplay::kBars) {
        const double cap = 4 * s;
        for (size_t i = 0; i < l.x.size(); ++i) {
          if (!std::isfinite(l.y_low[i]) || !std::isfinite(l.y_high[i])) continue;
          const Eigen::Vector2d lo = px(l.x[i], l.y_low[i]), hi = px(l.x[i], l.y_high[i]);
          cv::line(data, Sub(lo), Sub(hi), ToScalar(color), thickness(1.2), cv::LINE_AA, kShift);
          cv::line(data, Sub(lo.x() - cap, lo.y()), Sub(lo.x() + cap, lo.y()), ToScalar(color),
                   thickness(1.2), cv::LINE_AA, kShift);
          cv::line(data, Sub(hi.x() - cap, hi.y()), Sub(hi.x() + cap, hi.y()), ToScalar(color),
                   thickness(1.2), cv::LINE_AA, kShift);
        }
      }
      for (size_t i = 0; i < l.x.size(); ++i) {
        if (!std::isfinite(l.x[i]) || !std::isfinite(l.y[i])) continue;
        DrawMarker(&data, px(l.x[i], l.y[i]), l.marker, l.marker_size * s, color, l.filled_markers,
                   thickness(1.2));
      }
    }
  }

  // Labels of the reference lines on a white box, moved down a row while they would overlap
  // one placed before; the bars' values; then the notes (not clipped).
  void DrawAnnotations(cv::Mat& image) const {
    std::vector<cv::Rect> placed;
    for (const ReferenceLine& r : plot.reference_lines) {
      if (r.label.empty()) continue;
      const cv::Size size = text.Measure(r.label, font);
      const int box_pad = static_cast<int>(std::ceil(2 * s));
      double x = 0, y = 0;  // baseline start
      if (r.orientation == ReferenceLine::kVertical) {
        const double col = px(r.value, y_min).x();
        const bool room_right = col + 4 * s + size.width < layout.right;
        x = room_right ? col + 4 * s : col - 4 * s - size.width;
        y = layout.top + size.height + 6 * s;
      } else {
        const double row = px(x_min, r.value).y();
        x = layout.right - 6 * s - size.width;
        y = row - 5 * s;
      }
      cv::Rect box;
      for (int attempt = 0; attempt < 20; ++attempt) {
        box = cv::Rect(static_cast<int>(x) - box_pad, static_cast<int>(y - size.height) - box_pad,
                       size.width + 2 * box_pad,
                       static_cast<int>(size.height + 0.3 * font) + 2 * box_pad);
        bool overlaps = false;
        for (const cv::Rect& other : placed) overlaps = overlaps || (box & other).area() > 0;
        if (!overlaps) break;
        y += box.height + box_pad;
      }
      placed.push_back(box);
      cv::rectangle(image, box, cv::Scalar(255, 255, 255), cv::FILLED);
      text.Draw(&image, r.label, x, y, font, r.color);
    }
    for (const BarChart& chart : plot.bars) {
      if (chart.value_format.empty()) continue;
      const size_t n = std::max<size_t>(1, chart.series.size());
      for (size_t k = 0; k < chart.series.size(); ++k) {
        const BarSeries& b = chart.series[k];
        for (size_t i = 0; i < b.values.size(); ++i) {
          char value[64];
          std::snprintf(value, sizeof(value), chart.value_format.c_str(), b.values[i]);
          const double top = b.high.empty() ? b.values[i] : std::max(b.values[i], b.high[i]);
          const Eigen::Vector2d p = px(i - 0.4 + (k + 0.5) * 0.8 / n, top);
          const cv::Size size = text.Measure(value, 0.8 * font);
          text.Draw(&image, value, p.x() - 0.5 * size.width,
                    std::max(p.y() - 3 * s, layout.top + size.height + 1.0), 0.8 * font,
                    style.axis_color);
        }
      }
    }
    for (const PlotNote& note : plot.notes) {
      const Eigen::Vector2d p = px(note.position.x(), note.position.y());
      text.Draw(&image, note.text, p.x(), p.y() + 0.5 * text.Measure(note.text, font).height, font,
                note.color);
    }
  }

  // A frame, outward ticks and their labels, the category labels, the axis labels and the title.
  void DrawAxes(cv::Mat& image) const {
    const cv::Scalar axis = ToScalar(style.axis_color);
    cv::rectangle(image, cv::Point(layout.left, layout.top), cv::Point(layout.right, layout.bottom),
                  axis, thickness(1.2), cv::LINE_8);
    for (size_t i = 0; i < y_ticks.values.size(); ++i) {
      const double row = px(x_min, y_ticks.values[i]).y();
      cv::line(image, Sub(layout.left - tick_length, row), Sub(layout.left, row), axis,
               thickness(1.2), cv::LINE_AA, kShift);
      const cv::Size size = text.Measure(y_ticks.labels[i], font);
      text.Draw(&image, y_ticks.labels[i], layout.left - tick_length - 0.4 * font - size.width,
                row + 0.5 * size.height, font, style.axis_color);
    }
    const double x_text_top = layout.bottom + tick_length + 0.5 * font;
    for (size_t i = 0; i < x_ticks.values.size(); ++i) {
      const double col = px(x_ticks.values[i], y_min).x();
      cv::line(image, Sub(col, layout.bottom), Sub(col, layout.bottom + tick_length), axis,
               thickness(1.2), cv::LINE_AA, kShift);
      const cv::Size size = text.Measure(x_ticks.labels[i], font);
      text.Draw(&image, x_ticks.labels[i], col - 0.5 * size.width, x_text_top + size.height, font,
                style.axis_color);
    }
    for (size_t i = 0; i < categories.size(); ++i) {
      const double col = px(static_cast<double>(i), y_min).x();
      const cv::Size size = text.Measure(categories[i], font);
      if (upright_categories) {
        text.DrawUpright(&image, categories[i], col - 0.6 * size.height, x_text_top - 0.2 * font,
                         font, style.axis_color);
      } else {
        text.Draw(&image, categories[i], col - 0.5 * size.width, x_text_top + size.height, font,
                  style.axis_color);
      }
    }
    // axis labels and the title
    if (!plot.x_axis.label.empty()) {
      const cv::Size size = text.Measure(plot.x_axis.label, label_font);
      text.Draw(&image, plot.x_axis.label, 0.5 * (layout.left + layout.right) - 0.5 * size.width,
                height - pad - 0.25 * label_font, label_font, style.axis_color);
    }
    if (!plot.y_axis.label.empty()) {
      const cv::Size size = text.Measure(plot.y_axis.label, label_font);
      text.DrawUpright(&image, plot.y_axis.label, pad,
                       0.5 * (layout.top + layout.bottom) - 0.5 * size.width, label_font,
                       style.axis_color);
    }
    if (!plot.title.empty()) {
      // centred over the plotting area, or over the picture if it is wider; smaller if needed
      double title_px = title_font;
      cv::Size size = text.Measure(plot.title, title_px, true);
      if (size.width > width - 2 * pad) {
        title_px *= (width - 2 * pad) / size.width;
        size = text.Measure(plot.title, title_px, true);
      }
      double x = 0.5 * (layout.left + layout.right) - 0.5 * size.width;
      x = std::max(pad, std::min(x, width - pad - size.width));
      text.Draw(&image, plot.title, x, pad + 0.75 * title_font + 0.1 * title_font, title_px,
                style.axis_color, true);
    }
  }

  void DrawLegend(cv::Mat& image) const {
    if (show_legend) {
      double x0 = 0, y0 = 0;
      switch (plot.legend) {
        case LegendPosition::kUpperLeft:
          x0 = layout.left + pad;
          y0 = layout.top + pad;
          break;
        case LegendPosition::kLowerRight:
          x0 = layout.right - pad - legend_width;
          y0 = layout.bottom - pad - legend_height;
          break;
        case LegendPosition::kLowerLeft:
          x0 = layout.left + pad;
          y0 = layout.bottom - pad - legend_height;
          break;
        case LegendPosition::kOutsideRight:
          x0 = layout.right + 1.5 * pad;
          y0 = layout.top;
          break;
        default:
          x0 = layout.right - pad - legend_width;
          y0 = layout.top + pad;
          break;
      }
      cv::rectangle(image, Sub(x0, y0), Sub(x0 + legend_width, y0 + legend_height),
                    cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA, kShift);
      cv::rectangle(image, Sub(x0, y0), Sub(x0 + legend_width, y0 + legend_height),
                    cv::Scalar(170, 170, 170), 1, cv::LINE_AA, kShift);
      for (size_t i = 0; i < legend.size(); ++i) {
        const LegendEntry& e = legend[i];
        const double row = y0 + 0.5 * pad + (i + 0.5) * row_height;
        const double sx = x0 + pad;
        switch (e.symbol) {
          case LegendSymbol::kBox:
            cv::rectangle(image, Sub(sx, row - 0.35 * font),
                          Sub(sx + symbol_width, row + 0.35 * font), ToScalar(e.color), cv::FILLED,
                          cv::LINE_AA, kShift);
            break;
          case LegendSymbol::kOutline:
            cv::circle(image, Sub(sx + 0.5 * symbol_width, row),
                       static_cast<int>(std::lround(0.4 * font * kSub)), ToScalar(e.color),
                       thickness(1.5), cv::LINE_AA, kShift);
            break;
          case LegendSymbol::kLine:
            DrawStyledPolyline(&image, {{sx, row}, {sx + symbol_width, row}}, e.color, thickness(2),
                               e.line, false);
            DrawMarker(&image, {sx + 0.5 * symbol_width, row}, e.marker, 4 * s, e.color,
                       e.filled_markers, thickness(1.2));
            break;
        }
        const cv::Size size = text.Measure(e.label, font);
        text.Draw(&image, e.label, sx + symbol_width + pad, row + 0.5 * size.height, font,
                  style.axis_color);
      }
    }
  }

  const Plot& plot;
  const PlotStyle& style;
  const int width, height;
  const TextPainter text;
  const double s;  // the scale of every length: the picture's size × the style's
  const double font, label_font, title_font, pad;
  const int tick_length;
  const double row_height, symbol_width;  // legend
  // FindDataRanges
  Range xr, yr;
  bool bars_present = false, from_zero_y = false;
  // Layout
  std::vector<std::string> categories;
  int widest_category = 0;
  bool upright_categories = false;
  std::vector<LegendEntry> legend;
  bool show_legend = false;
  int legend_width = 0, legend_height = 0;
  PlotLayout layout;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  Ticks x_ticks, y_ticks;

 private:
  int thickness(double w) const { return std::max(1, static_cast<int>(std::lround(w * s))); }
  Eigen::Vector2d px(double x, double y) const { return layout.ToPixel(x, y); }
};

}  // namespace

PlotColor PaletteColor(int index) {
  static const std::uint8_t kOkabeIto[8][3] = {{0, 114, 178},  {230, 159, 0},   {0, 158, 115},
                                               {213, 94, 0},   {204, 121, 167}, {86, 180, 233},
                                               {240, 228, 66}, {0, 0, 0}};
  const int i = ((index % 8) + 8) % 8;
  return {kOkabeIto[i][0], kOkabeIto[i][1], kOkabeIto[i][2]};
}

PlotColor ViridisColor(double x) {
  const double clamped = std::isnan(x) ? 0.0 : std::clamp(x, 0.0, 1.0);
  const cv::Mat value(1, 1, CV_8UC1, cv::Scalar(std::round(255 * clamped)));
  cv::Mat bgr;
  cv::applyColorMap(value, bgr, cv::COLORMAP_VIRIDIS);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {c[2], c[1], c[0]};
}

Eigen::Vector2d PlotLayout::ToPixel(double x, double y) const {
  const double u = left + (x - x_min) / (x_max - x_min) * (right - left);
  const double v = bottom - (y - y_min) / (y_max - y_min) * (bottom - top);
  return {u, v};
}

namespace {

// The plot's pixels in R, G, B order.
cv::Mat Paint(const Plot& plot, int width, int height, PlotLayout* layout_out) {
  Validate(plot, width, height);
  PlotPainter painter(plot, width, height);
  painter.FindDataRanges();
  painter.Layout();
  if (layout_out) *layout_out = painter.layout;
  cv::Mat image(height, width, CV_8UC3, ToScalar(plot.style.background));
  painter.DrawGrid(image);
  painter.DrawData(image);
  painter.DrawAnnotations(image);
  painter.DrawAxes(image);
  painter.DrawLegend(image);
  return image;
}

}  // namespace

RgbImage DrawPlot(const Plot& plot, int width, int height, PlotLayout* layout_out) {
  const cv::Mat image = Paint(plot, width, height, layout_out);
  RgbImage out(width, height);
  std::copy(image.data, image.data + out.data.size(), out.data.begin());
  return out;
}

void WritePlotPng(const std::string& path, const Plot& plot, int width, int height) {
  cv::Mat bgr;
  cv::cvtColor(Paint(plot, width, height, nullptr), bgr, cv::COLOR_RGB2BGR);
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", bgr, bytes)) ThrowInputError(path, "plot", "PNG encoding failed");
  WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace sagat::plot
