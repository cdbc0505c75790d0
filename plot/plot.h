#pragma once
/// @file
/// Plots for papers, drawn in C++ (OpenCV, anti-aliased lines, DejaVu Sans text through
/// FreeType): line plots with markers and error bars or bands, stacked areas, grouped bar
/// charts with error bars, 2-D maps of points, circles and outlines, reference lines with a
/// label, text notes; axes with "nice" ticks, axis labels, a title, a grid and a legend.
///
/// A plot is a value (Plot) filled by the caller and drawn at a given size:
/// @code
///   plot::Plot plot;
///   plot.title = "ROC, pour";
///   plot.x_axis = {"false-positive rate", 0, 1};
///   plot.y_axis = {"true-positive rate", 0, 1};
///   plot::LineSeries roc;
///   roc.label = "state histogram (AUC 0.97)";
///   roc.x = fpr;  roc.y = tpr;  roc.marker = plot::MarkerShape::kCircle;
///   plot.lines.push_back(roc);
///   plot.reference_lines.push_back({plot::ReferenceLine::kVertical, 0.1, "δ = 2.81"});
///   plot::WritePlotPng("roc.png", plot, 800, 600);
/// @endcode
/// Drawing order: grid, stacked areas, bars, polygons, circles, lines (with error bars or
/// bands), reference lines, notes, axes, title, legend. Text is UTF-8 (δ, μ, °, ² and so on are
/// drawn when the DejaVu font is installed; without it OpenCV's Hershey font draws ASCII only).
/// The same plot and size give bit-identical pixels and PNG bytes on one installation.
/// Thread-safe: DrawPlot() shares no state between calls.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/image.h"

namespace sagat::plot {

/// An 8-bit RGB colour.
using PlotColor = Eigen::Matrix<std::uint8_t, 3, 1>;

/// The `index`-th colour (cycling) of a colour-blind-safe qualitative palette (Okabe–Ito:
/// blue, orange, bluish green, vermillion, reddish purple, sky blue, yellow, black).
PlotColor PaletteColor(int index);

/// The colour of x ∈ [0, 1] (clamped) on the perceptually uniform viridis scale: dark blue at 0,
/// green at 0.5, yellow at 1 (OpenCV's COLORMAP_VIRIDIS).
PlotColor ViridisColor(double x);

enum class MarkerShape { kNone, kCircle, kSquare, kTriangle, kDiamond, kCross };
enum class LineStyle { kSolid, kDashed, kDotted, kNone };

/// A colour that is either given or, when `automatic`, taken from the palette by the series'
/// position among the plot's series of its kind.
struct SeriesColor {
  bool automatic = true;
  PlotColor rgb{0, 0, 0};
  SeriesColor() = default;
  SeriesColor(const PlotColor& color) : automatic(false), rgb(color) {}  // NOLINT: implicit
};

/// How a line series shows its uncertainty (`y_low`, `y_high`).
enum class ErrorDisplay { kBars, kBand };

/// A polyline through (x[i], y[i]) with optional markers; with `line = kNone` a scatter plot.
/// Points with a non-finite coordinate break the line.
struct LineSeries {
  std::string label;  ///< legend text; "" keeps the series out of the legend
  std::vector<double> x, y;
  SeriesColor color;
  LineStyle line = LineStyle::kSolid;
  double line_width = 2;  ///< px at the reference size (see PlotStyle::scale)
  MarkerShape marker = MarkerShape::kNone;
  double marker_size = 4;  ///< radius in px at the reference size
  bool filled_markers = true;
  /// Staircase: y[i] holds from x[i] to x[i + 1] (for rates over bins).
  bool steps = false;
  /// Lower and upper bounds of y per point (both empty: none), e.g. a confidence interval.
  std::vector<double> y_low, y_high;
  ErrorDisplay error_display = ErrorDisplay::kBars;
};

/// Layers stacked from the bottom: the band of layer k lies between the sum of layers 0..k-1
/// and the sum of layers 0..k at every x (e.g. fractions over time that add up to 1).
struct StackedArea {
  std::vector<double> x;
  std::vector<std::string> labels;          ///< one per layer
  std::vector<std::vector<double>> layers;  ///< each the size of x, values ≥ 0
  std::vector<SeriesColor> colors;          ///< empty, or one per layer
};

/// One series of a grouped bar chart: a value per category, optional error bars.
struct BarSeries {
  std::string label;
  std::vector<double> values;     ///< one per category
  std::vector<double> low, high;  ///< absolute bounds per category (both empty: none)
  SeriesColor color;
};

/// Grouped bars: category i is centred at x = i; the series share 80 % of the unit width.
/// The x axis shows the category names (turned upright when they would overlap).
struct BarChart {
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  /// Print each bar's value above it with this printf format ("" none), e.g. "%.0f %%".
  std::string value_format;
};

/// A circle in data units (round on screen only with PlotAxes::equal_aspect).
struct PlotCircle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0;
  PlotColor color{0, 0, 0};
  bool filled = false;
  double line_width = 1.5;
  std::string label;  ///< legend text ("" none)
};

/// A polyline or polygon in data units (e.g. the table's edge, a rim, a footprint).
struct PlotPolygon {
  std::vector<Eigen::Vector2d> points;
  bool closed = true;
  bool filled = false;
  PlotColor color{0, 0, 0};
  double line_width = 1.5;
  LineStyle line = LineStyle::kSolid;
  std::string label;  ///< legend text ("" none)
};

/// A vertical (x = value) or horizontal (y = value) line across the plot with a label beside it.
struct ReferenceLine {
  enum Orientation { kVertical, kHorizontal };
  Orientation orientation = kVertical;
  double value = 0;
  std::string label;  ///< drawn next to the line, near the top (vertical) or the right end
  PlotColor color{90, 90, 90};
  LineStyle line = LineStyle::kDashed;
  double line_width = 1.5;
};

/// A piece of text at a data position (its left end at `position`, vertically centred).
struct PlotNote {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::string text;
  PlotColor color{30, 30, 30};
};

/// One axis. With min < max the range is fixed; otherwise it is fitted to the data with a
/// margin and widened to whole tick steps.
struct PlotAxis {
  std::string label;
  double min = 0;
  double max = 0;
  bool fixed() const { return min < max; }
};

enum class LegendPosition {
  kNone,
  kUpperRight,
  kUpperLeft,
  kLowerRight,
  kLowerLeft,
  kOutsideRight
};

/// Sizes at the reference image size of 800 × 500 px; everything scales with
/// min(width / 800, height / 500) × scale.
struct PlotStyle {
  double scale = 1;
  double font_px = 15;  ///< tick labels and legend; axis labels 1.1×, title 1.3×
  bool grid = true;
  PlotColor background{255, 255, 255};
  PlotColor grid_color{225, 225, 225};
  PlotColor axis_color{40, 40, 40};
};

/// A whole figure. Value type.
struct Plot {
  std::string title;
  PlotAxis x_axis, y_axis;
  /// One data unit is as long on both axes (maps); the ranges grow to keep it.
  bool equal_aspect = false;
  LegendPosition legend = LegendPosition::kUpperRight;
  PlotStyle style;
  std::vector<StackedArea> areas;
  std::vector<BarChart> bars;  ///< at most one
  std::vector<PlotPolygon> polygons;
  std::vector<PlotCircle> circles;
  std::vector<LineSeries> lines;
  std::vector<ReferenceLine> reference_lines;
  std::vector<PlotNote> notes;
};

/// Where the data landed on the picture: the plotting area in pixels and the axis ranges.
struct PlotLayout {
  int left = 0, top = 0, right = 0, bottom = 0;  ///< plotting area, pixels (right, bottom inside)
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  /// Pixel position (column, row; row 0 at the top) of a data point.
  Eigen::Vector2d ToPixel(double x, double y) const;
};

/// Draws the plot. Nullable: layout (filled when given).
/// @throws InputError naming the field (e.g. "lines[1].y") if the sizes of a series disagree,
///   the size is below 160 × 120 px, there is more than one bar chart, or a value is not finite
///   where it must be (bars, areas).
RgbImage DrawPlot(const Plot& plot, int width, int height, PlotLayout* layout = nullptr);

/// DrawPlot() written as a PNG (atomically). @throws InputError as DrawPlot(), or naming the
///   path if it cannot be encoded or written.
void WritePlotPng(const std::string& path, const Plot& plot, int width = 800, int height = 500);

}  // namespace sagat::plot
