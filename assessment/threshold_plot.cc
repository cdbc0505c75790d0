#include "sagat/assessment/threshold_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sagat/common/error.h"
#include "sagat/plot/plot.h"

namespace sagat::assessment {

void WriteThresholdPlot(const std::string& path, const std::string& task,
                        const std::vector<double>& confidences, const std::vector<bool>& success,
                        const ConfidenceThreshold& threshold) {
  SAGAT_THROW_UNLESS(confidences.size() == success.size(), success.size());
  plot::Plot plot;
  char title[200];
  std::snprintf(title, sizeof(title),
                "%s: confidence of %d successes and %d failures, AUC %.3f [%.3f, %.3f]",
                task.c_str(), threshold.num_success, threshold.num_failure, threshold.auc,
                threshold.auc_low, threshold.auc_high);
  plot.title = title;
  plot.x_axis = {"log10 C", 0, 0};
  plot.y_axis = {"success (1) / failure (0), jittered; p(success | C)", -0.2, 1.6};
  plot.legend = plot::LegendPosition::kUpperLeft;
  // the replays, one series per class, jittered by index
  plot::LineSeries ok, failed;
  ok.label = "success";
  failed.label = "failure";
  double x_min = 0, x_max = 0;
  bool first = true;
  for (size_t i = 0; i < confidences.size(); ++i) {
    const double x = std::log10(std::max(confidences[i], kMinConfidence));
    const double jitter = 0.06 * (static_cast<double>((i * 7919) % 13) / 6.0 - 1.0);
    plot::LineSeries& s = success[i] ? ok : failed;
    s.x.push_back(x);
    s.y.push_back((success[i] ? 1.0 : 0.0) + jitter);
    x_min = first ? x : std::min(x_min, x);
    x_max = first ? x : std::max(x_max, x);
    first = false;
  }
  const double log_delta = std::log10(std::max(threshold.delta, kMinConfidence));
  x_min = std::min(x_min, log_delta) - 0.2;
  x_max = std::max(x_max, log_delta) + 0.2;
  for (plot::LineSeries* s : {&ok, &failed}) {
    s->line = plot::LineStyle::kNone;
    s->marker = plot::MarkerShape::kCircle;
  }
  ok.color = plot::PaletteColor(2);
  failed.color = plot::PaletteColor(3);
  failed.marker = plot::MarkerShape::kCross;
  // the fitted probability of success over the range
  plot::LineSeries p;
  p.label = "p(success | C)";
  p.color = plot::PaletteColor(0);
  for (int k = 0; k <= 100; ++k) {
    const double x = x_min + (x_max - x_min) * k / 100.0;
    p.x.push_back(x);
    p.y.push_back(threshold.CalcProbability(std::pow(10.0, x)));
  }
  plot.lines = {p, ok, failed};
  char label[80];
  std::snprintf(label, sizeof(label), "δ = %.4g", threshold.delta);
  plot.reference_lines.push_back({plot::ReferenceLine::kVertical, log_delta, label});
  plot.x_axis.min = x_min;
  plot.x_axis.max = x_max;
  plot::WritePlotPng(path, plot, 800, 500);
}

}  // namespace sagat::assessment
