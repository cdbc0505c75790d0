#include "experiments/plots.h"

#include <cstdio>

#include "rendering/plot.h"

namespace sagat::experiments {

void WriteRocPlot(const std::string& path, const std::string& task, const std::vector<double>& fpr,
                  const std::vector<double>& tpr, double auc, double delta, double delta_fpr,
                  double delta_tpr) {
  rendering::Plot plot;
  plot.title = "ROC of confidence against success, " + task;
  plot.x_axis = {"false-positive rate", 0, 1};
  plot.y_axis = {"true-positive rate", 0, 1};
  plot.legend = rendering::LegendPosition::kLowerRight;
  char label[96];
  if (auc < 0) {
    std::snprintf(label, sizeof(label), "selection rollouts (AUC undefined: one class)");
  } else {
    std::snprintf(label, sizeof(label), "selection rollouts (AUC %.3f)", auc);
  }
  rendering::LineSeries roc;
  roc.label = label;
  roc.x = fpr;
  roc.y = tpr;
  roc.marker = rendering::MarkerShape::kCircle;
  plot.lines.push_back(roc);
  rendering::LineSeries chance;
  chance.x = {0, 1};
  chance.y = {0, 1};
  chance.line = rendering::LineStyle::kDotted;
  chance.color = rendering::PlotColor(150, 150, 150);
  chance.line_width = 1;
  plot.lines.push_back(chance);
  rendering::LineSeries point;
  std::snprintf(label, sizeof(label), "δ = %.4g (accept C > δ)", delta);
  point.label = label;
  point.x = {delta_fpr};
  point.y = {delta_tpr};
  point.line = rendering::LineStyle::kNone;
  point.marker = rendering::MarkerShape::kDiamond;
  point.marker_size = 8;
  point.color = rendering::PaletteColor(3);
  plot.lines.push_back(point);
  rendering::WritePlotPng(path, plot, 640, 520);
}

void WriteSuccessPlot(const std::string& path, const std::vector<std::string>& tasks,
                      const std::vector<double> rates[2], const std::vector<double> low[2],
                      const std::vector<double> high[2]) {
  rendering::Plot plot;
  plot.title = "Task success over perturbed trials (Wilson 95 %)";
  plot.y_axis = {"success (%)", 0, 105};
  plot.legend = rendering::LegendPosition::kOutsideRight;
  rendering::BarChart bars;
  bars.categories = tasks;
  bars.value_format = "%.0f %%";
  const char* names[2] = {"stand-alone", "+sagat"};
  for (int a = 0; a < 2; ++a) {
    rendering::BarSeries series;
    series.label = names[a];
    series.values = rates[a];
    series.low = low[a];
    series.high = high[a];
    bars.series.push_back(series);
  }
  plot.bars.push_back(bars);
  rendering::WritePlotPng(path, plot, 800, 500);
}

}  // namespace sagat::experiments
