// Plots drawn with OpenCV: size, content where the data says, determinism, bad input.
#include "sagat/plot/plot.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "sagat/rendering/media.h"
#include "tests/test_util.h"

namespace sagat::plot {
namespace {

const PlotColor kWhite(255, 255, 255);

PlotColor PixelAt(const RgbImage& image, const Eigen::Vector2d& p) {
  const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
  return {image.at(u, v, 0), image.at(u, v, 1), image.at(u, v, 2)};
}

// With SAGAT_PLOT_TEST_OUT=DIR set, the pictures are kept there for a look.
void Keep(const std::string& name, const RgbImage& image) {
  if (const char* dir = std::getenv("SAGAT_PLOT_TEST_OUT"))
    rendering::WritePng(std::string(dir) + "/" + name, image);
}

double InkFraction(const RgbImage& image) {
  size_t ink = 0;
  for (size_t i = 0; i < image.num_pixels(); ++i) {
    if (image.data[3 * i] != 255 || image.data[3 * i + 1] != 255 || image.data[3 * i + 2] != 255)
      ++ink;
  }
  return double(ink) / image.num_pixels();
}

Plot TwoLines() {
  Plot plot;
  plot.title = "Outflow rate";
  plot.x_axis.label = "time (s)";
  plot.y_axis.label = "rate (mL/s)";
  LineSeries a, b;
  a.label = "measured";
  b.label = "δ = 2.8, μ = 0.3";
  for (int i = 0; i <= 40; ++i) {
    a.x.push_back(0.1 * i);
    a.y.push_back(std::sin(0.1 * i));
    b.x.push_back(0.1 * i);
    b.y.push_back(0.5 * std::cos(0.1 * i));
  }
  b.line = LineStyle::kDashed;
  b.marker = MarkerShape::kSquare;
  plot.lines = {a, b};
  plot.reference_lines.push_back({ReferenceLine::kVertical, 1.5, "start"});
  return plot;
}

TEST(Plot, HasTheRequestedSizeAndIsNotBlank) {
  PlotLayout layout;
  const RgbImage image = DrawPlot(TwoLines(), 640, 400, &layout);
  Keep("lines.png", image);
  EXPECT_EQ(image.width, 640);
  EXPECT_EQ(image.height, 400);
  const double ink = InkFraction(image);
  EXPECT_GT(ink, 0.02);
  EXPECT_LT(ink, 0.5);
  // the plotting area lies inside the picture, leaving room for labels
  EXPECT_GT(layout.left, 30);
  EXPECT_LT(layout.right, 640);
  EXPECT_GT(layout.top, 10);
  EXPECT_LT(layout.bottom, 370);
  // the automatic axis covers the data
  EXPECT_LE(layout.x_min, 0);
  EXPECT_GE(layout.x_max, 4);
  EXPECT_LE(layout.y_min, -0.76);
  EXPECT_GE(layout.y_max, 1);
}

TEST(Plot, SeriesAreDrawnWhereTheirDataAre) {
  PlotLayout layout;
  const RgbImage image = DrawPlot(TwoLines(), 800, 500, &layout);
  // the first series passes through (2.0, sin 2.0) in the first palette colour
  EXPECT_EQ(PixelAt(image, layout.ToPixel(2.0, std::sin(2.0))), PaletteColor(0));
  // the second one's square marker at (1.0, 0.5 cos 1.0)
  EXPECT_EQ(PixelAt(image, layout.ToPixel(1.0, 0.5 * std::cos(1.0))), PaletteColor(1));
  // and nothing at a place no series goes
  EXPECT_EQ(PixelAt(image, layout.ToPixel(3.9, 0.9)), kWhite);
}

TEST(Plot, StackedLayersFillTheirBands) {
  Plot plot;
  plot.x_axis = {"t", 0, 1};
  plot.y_axis = {"fraction", 0, 1};
  StackedArea area;
  area.x = {0, 0.5, 1};
  area.layers = {{0.2, 0.4, 0.6}, {0.8, 0.6, 0.4}};
  area.labels = {"poured", "left"};
  plot.areas.push_back(area);
  plot.legend = LegendPosition::kOutsideRight;
  PlotLayout layout;
  const RgbImage image = DrawPlot(plot, 800, 500, &layout);
  Keep("stacked.png", image);
  EXPECT_EQ(PixelAt(image, layout.ToPixel(0.5, 0.2)), PaletteColor(0));
  EXPECT_EQ(PixelAt(image, layout.ToPixel(0.5, 0.7)), PaletteColor(1));
  EXPECT_EQ(PixelAt(image, layout.ToPixel(0.9, 0.45)), PaletteColor(0));
  // the legend sits to the right of the plotting area
  EXPECT_LT(layout.right, 700);
}

TEST(Plot, BarsWithErrorBarsAndManyCategories) {
  Plot plot;
  plot.y_axis.label = "spilled (%)";
  BarChart chart;
  BarSeries spill;
  spill.label = "spilled";
  for (int i = 0; i < 24; ++i) {
    chart.categories.push_back("candidate-" + std::to_string(i));
    spill.values.push_back(i % 5 * 10.0);
    spill.low.push_back(std::max(0.0, i % 5 * 10.0 - 4));
    spill.high.push_back(i % 5 * 10.0 + 4);
  }
  chart.series.push_back(spill);
  chart.value_format = "%.0f";
  plot.bars.push_back(chart);
  PlotLayout layout;
  const RgbImage image = DrawPlot(plot, 900, 500, &layout);
  Keep("bars.png", image);
  EXPECT_DOUBLE_EQ(layout.y_min, 0);
  EXPECT_GE(layout.y_max, 44);
  // a bar of 40 is filled half way up and empty above its error bar
  EXPECT_EQ(PixelAt(image, layout.ToPixel(4.2, 20)), PaletteColor(0));
  EXPECT_EQ(PixelAt(image, layout.ToPixel(4.2, 44.5 + 0.5 * (layout.y_max - 44.5))), kWhite);
  // the names are turned upright: the bottom margin is deeper than one line of text
  EXPECT_LT(layout.bottom, 500 - 80);
}

TEST(Plot, EqualAspectMapsKeepCirclesRound) {
  Plot plot;
  plot.equal_aspect = true;
  plot.x_axis.label = "x (cm)";
  plot.y_axis.label = "y (cm)";
  plot.circles.push_back({{0, 26}, 8, {230, 159, 0}, false, 2, "target rim"});
  PlotPolygon table;
  table.points = {{-50, -45}, {70, -45}, {70, 45}, {-50, 45}};
  table.label = "table edge";
  plot.polygons.push_back(table);
  LineSeries landed;
  landed.x = {10, 12, -5};
  landed.y = {30, 31, 20};
  landed.line = LineStyle::kNone;
  landed.marker = MarkerShape::kCircle;
  landed.label = "landed";
  plot.lines.push_back(landed);
  PlotLayout layout;
  const RgbImage image = DrawPlot(plot, 700, 600, &layout);
  Keep("map.png", image);
  const double x_scale = (layout.right - layout.left) / (layout.x_max - layout.x_min);
  const double y_scale = (layout.bottom - layout.top) / (layout.y_max - layout.y_min);
  EXPECT_NEAR(x_scale, y_scale, 1e-9);
  EXPECT_EQ(PixelAt(image, layout.ToPixel(12, 31)), PaletteColor(0));
}

TEST(Plot, SamePlotGivesTheSamePngBytes) {
  const std::string a = ::testing::TempDir() + "plot_a.png";
  const std::string b = ::testing::TempDir() + "plot_b.png";
  WritePlotPng(a, TwoLines(), 800, 500);
  WritePlotPng(b, TwoLines(), 800, 500);
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  const std::string bytes_a((std::istreambuf_iterator<char>(fa)), std::istreambuf_iterator<char>());
  const std::string bytes_b((std::istreambuf_iterator<char>(fb)), std::istreambuf_iterator<char>());
  EXPECT_GT(bytes_a.size(), 5000u);
  EXPECT_EQ(bytes_a, bytes_b);
  const RgbImage read = rendering::ReadImage(a);
  EXPECT_EQ(read.width, 800);
  EXPECT_EQ(read.height, 500);
  EXPECT_EQ(read, DrawPlot(TwoLines(), 800, 500));
}

TEST(Plot, BadInputNamesTheField) {
  Plot plot = TwoLines();
  plot.lines[1].y.pop_back();
  EXPECT_NE(test::ErrorOf([&] { DrawPlot(plot, 800, 500); }).find("lines[1].y"), std::string::npos);
  EXPECT_NE(test::ErrorOf([&] { DrawPlot(TwoLines(), 100, 50); }).find("size"), std::string::npos);
  Plot area;
  area.areas.push_back({{0, 1}, {"a"}, {{0.5, -1}}, {}});
  EXPECT_NE(test::ErrorOf([&] { DrawPlot(area, 800, 500); }).find("areas[0].layers[0]"),
            std::string::npos);
}

}  // namespace
}  // namespace sagat::plot
