#pragma once
/// @file
/// The experiment's figures (PNG, through plot/plot.h).

#include <string>
#include <vector>

namespace sagat::experiments {

/// The ROC curve of one task with δ's operating point marked. `auc` < 0: undefined (one class).
/// @throws InputError if the file cannot be written.
void WriteRocPlot(const std::string& path, const std::string& task, const std::vector<double>& fpr,
                  const std::vector<double>& tpr, double auc, double delta, double delta_fpr,
                  double delta_tpr);

/// Table I as grouped bars: per task, stand-alone and +sagat success (%) with their intervals.
void WriteSuccessPlot(const std::string& path, const std::vector<std::string>& tasks,
                      const std::vector<double> rates[2], const std::vector<double> low[2],
                      const std::vector<double> high[2]);

}  // namespace sagat::experiments
