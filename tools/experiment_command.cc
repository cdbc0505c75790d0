// `sagat experiment`: the paper's evaluation in simulation (Table I, rejection rates, d_h,
// one-shot efficiency, ROC), written as a report with CSV tables and the raw records.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sagat/common/error.h"
#include "sagat/experiments/config.h"
#include "sagat/experiments/report.h"
#include "sagat/experiments/runner.h"
#include "sagat/rendering/renderer.h"
#include "sagat/tools/catalogue_paths.h"
#include "sagat/tools/command.h"
#include "sagat/tools/option_checks.h"

namespace sagat::tools {
namespace {

struct ExperimentArgs {
  std::string config, out;
  int threads = 0;
  bool quick = false, quiet = false, resume = false;
  std::vector<uint64_t> seeds;  ///< replaces the configuration's (empty: keep them)
};

void Run(const ExperimentArgs& a) {
  experiments::ExperimentConfig config =
      experiments::LoadExperimentConfig(a.config, ScenariosDir());
  if (!a.seeds.empty()) {
    config.seeds = a.seeds;
    std::string error;
    if (!config.IsValid(&error)) ThrowInputError("", "--seeds", error);
  }
  if (a.quick) config = experiments::MakeQuick(config);
  rendering::ApplyRenderProcessSettings();
  std::printf(
      "sagat experiment: %s (%s%s), %zu objects x %zu tasks, up to %d candidates in G*, %d trials "
      "per pick, %s\n",
      config.name.c_str(), a.config.c_str(), config.quick ? ", --quick" : "", config.objects.size(),
      config.tasks.size(), config.candidates_in_region, config.trials,
      experiments::DescribeSeeds(config).c_str());
  std::fflush(stdout);
  experiments::RunOptions options;
  options.threads = a.threads;
  options.progress = a.quiet ? nullptr : stderr;
  options.pictures_dir = a.out + "/pictures";
  options.journal = a.out + "/trials.journal";
  options.resume = a.resume;
  std::filesystem::create_directories(a.out);
  const experiments::ExperimentResult result = experiments::RunExperiment(config, options);
  const auto files = experiments::WriteExperimentReport(result, a.out);
  std::printf("Table I: success over perturbed trials (Wilson 95 %%)\n%s",
              experiments::FormatTableOne(result).c_str());
  for (const std::string& line : experiments::FormatSkippedCells(result))
    std::printf("  not evaluated: %s\n", line.c_str());
  std::printf("%s", experiments::FormatAucSummary(result).c_str());
  std::printf("  %s\n", experiments::FormatHeadline(result).c_str());
  int fallbacks = 0;
  for (const auto& cell : result.cells) fallbacks += cell.sagat.fallback;
  std::printf(
      "  +sagat fell back to the highest confidence (nothing passed delta) in %d of %zu objects x "
      "tasks\n",
      fallbacks, result.cells.size());
  std::printf("  report %s (%zu files beside it)\n", files.front().c_str(), files.size() - 1);
  if (a.resume) {
    std::printf("  resumed: %d trials read from %s\n", result.timing.resumed_trials,
                options.journal.c_str());
  }
  std::printf("  time %.0f s for %d rollouts on %d threads (timing.json)\n", result.timing.total,
              result.timing.rollouts, result.timing.threads);
}

}  // namespace

void AddExperimentCommand(CLI::App* app) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = app->add_subcommand("experiment",
                                      "The paper's evaluation in simulation: Table I, rejection, "
                                      "d_h, one-shot cost, ROC, as a report");
  cmd->add_option("--config", args->config,
                  "experiment configuration (e.g. scenarios/experiments/paper.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "folder for report.md, CSV, PNG and JSONL")->required();
  cmd->add_flag("--quick", args->quick,
                "two objects, one task, 6 candidates, 3 trials per pick, half the particles");
  cmd->add_option("--threads", args->threads, "threads (0: the CPUs this process may use)")
      ->check(kNonNegative)
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress display");
  cmd->add_option("--seeds", args->seeds,
                  "scene seeds to run instead of the configuration's, e.g. 6,7,8,9,10 (a second "
                  "seed list)")
      ->delimiter(',');
  cmd->add_flag("--resume", args->resume,
                "continue a killed run in the same --out: its finished trials (OUT/trials.journal) "
                "are read, not run again");
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools
