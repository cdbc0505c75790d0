#include "sagat/experiments/plots.h"

#include <cstdio>

#include "sagat/plot/plot.h"

namespace sagat::experiments {

void WriteRocPlot(const std::string& path, const std::string& task, const std::vector<double>& fpr,
                  const std::vector<double>& tpr, double auc, double delta, double delta_fpr,
                  double delta_tpr) {
  plot::Plot plot;
  plot.title = "ROC of confidence against success, " + task;
  plot.x_axis = {"false-positive rate", 0, 1};
  plot.y_axis = {"true-positive rate", 0, 1};
  plot.legend = plot::LegendPosition::kLowerRight;
  char label[96];
  if (auc < 0) {
    std::snprintf(label, sizeof(label), "selection rollouts (AUC undefined: one class)");
  } else {
    std::snprintf(label, sizeof(label), "selection rollouts (AUC %.3f)", auc);
  }
  plot::LineSeries roc;
  roc.label = label;
  roc.x = fpr;
  roc.y = tpr;
  roc.marker = plot::MarkerShape::kCircle;
  plot.lines.push_back(roc);
  plot::LineSeries chance;
  chance.x = {0, 1};
  chance.y = {0, 1};
  chance.line = plot::LineStyle::kDotted;
  chance.color = plot::PlotColor(150, 150, 150);
  chance.line_width = 1;
  plot.lines.push_back(chance);
  plot::LineSeries point;
  std::snprintf(label, sizeof(label), "δ = %.4g (accept C > δ)", delta);
  point.label = label;
  point.x = {delta_fpr};
  point.y = {delta_tpr};
  point.line = plot::LineStyle::kNone;
  point.marker = plot::MarkerShape::kDiamond;
  point.marker_size = 8;
  point.color = plot::PaletteColor(3);
  plot.lines.push_back(point);
  plot::WritePlotPng(path, plot, 640, 520);
}

void WriteSuccessPlot(const std::string& path, const std::vector<std::string>& tasks,
                      const std::vector<double> rates[2], const std::vector<double> low[2],
                      const std::vector<double> high[2]) {
  plot::Plot plot;
  plot.title = "Task success over perturbed trials (Wilson 95 %)";
  plot.y_axis = {"success (%)", 0, 105};
  plot.legend = plot::LegendPosition::kOutsideRight;
  plot::BarChart bars;
  bars.categories = tasks;
  bars.value_format = "%.0f %%";
  const char* names[2] = {"stand-alone", "+sagat"};
  for (int a = 0; a < 2; ++a) {
    plot::BarSeries series;
    series.label = names[a];
    series.values = rates[a];
    series.low = low[a];
    series.high = high[a];
    bars.series.push_back(series);
  }
  plot.bars.push_back(bars);
  plot::WritePlotPng(path, plot, 800, 500);
}

}  // namespace sagat::experiments
