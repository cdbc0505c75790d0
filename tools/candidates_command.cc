// `sagat candidates`: sample antipodal grasp candidates on an object, or convert a grasp
// detector's output, prune them to the task's G* and name the stand-alone baseline.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "sagat/common/error.h"
#include "sagat/common/pose.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/catalogue.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/task.h"
#include "sagat/tools/catalogue_paths.h"
#include "sagat/tools/command.h"
#include "sagat/tools/detector_options.h"
#include "sagat/tools/option_checks.h"
#include "sagat/tools/output_paths.h"

namespace sagat::tools {
namespace {

struct CandidatesArgs {
  std::string object, task = "pour", out, from;
  DetectorArgs detector;
  int sample = 0;
  uint64_t seed = 1;
  int approaches = 6;
  bool only_in_region = false;
};

void PrintRejections(const std::array<int, scenarios::kNumCandidateChecks>& rejected) {
  std::string line;
  for (int i = 1; i < scenarios::kNumCandidateChecks; ++i) {
    if (rejected[i] == 0) continue;
    line += (line.empty() ? "" : " | ") +
            std::string(scenarios::CandidateCheckName(static_cast<scenarios::CandidateCheck>(i))) +
            " " + std::to_string(rejected[i]);
  }
  std::printf("  rejected      %s\n", line.empty() ? "none" : line.c_str());
}

void Run(const CandidatesArgs& a) {
  const std::string root = ScenariosDir();
  const auto object =
      scenarios::LoadObject(scenarios::ResolveObjectFile(a.object, root + "/objects"));
  const scenarios::TaskSpec task = scenarios::ResolveTask(a.task, root + "/tasks");
  CreateOutputFolders({a.out});
  const scenarios::OrientedBox& region = object->spec.GraspRegion(task.name);
  scenarios::CandidateSet set;
  set.object = object->spec.name;
  set.task = task.name;
  std::array<int, scenarios::kNumCandidateChecks> rejected{};
  if (a.from.empty()) {
    if (a.sample <= 0) ThrowInputError("", "--sample", "give --sample N > 0 or --from FILE");
    scenarios::CandidateOptions options;
    options.num_candidates = a.sample;
    options.approaches_per_pair = a.approaches;
    scenarios::SamplingReport report;
    set.candidates = scenarios::SampleAntipodalCandidates(*object, task, options, a.seed, &report);
    set.source = "sampler seed " + std::to_string(a.seed);
    std::printf("sagat candidates: %s, task %s, antipodal sampler, seed %llu\n", set.object.c_str(),
                task.name.c_str(), static_cast<unsigned long long>(a.seed));
    std::printf(
        "  sampled       %d candidates from %d surface points (%d contact pairs, %d poses tested), "
        "mu = %.2f\n",
        report.accepted, report.surface_points, report.pairs, report.tested, report.friction_used);
    rejected = report.rejected;
  } else {
    const scenarios::DetectorImport import = a.detector.Import();
    const scenarios::CandidateFormat format = a.detector.Format();
    const scenarios::CandidateSet read = scenarios::ReadCandidates(a.from, format, import);
    set.candidates = read.candidates;
    set.source = read.source.empty() ? std::string("sagat ") + a.from : read.source;
    std::printf("sagat candidates: %s, task %s, read %s (%s", set.object.c_str(), task.name.c_str(),
                a.from.c_str(), scenarios::CandidateFormatName(format));
    if (format != scenarios::CandidateFormat::kSagat) {
      std::printf(", tool offset %.4f m", scenarios::ToolOffsetFor(format, import));
    }
    std::printf(")\n");
    // how the physics would see them
    int feasible = 0;
    for (const auto& c : set.candidates) {
      const scenarios::GraspEvaluation e = scenarios::EvaluateGrasp(*object, task, c.X_OG, c.width);
      if (e.check == scenarios::CandidateCheck::kOk)
        ++feasible;
      else
        ++rejected[static_cast<int>(e.check)];
    }
    std::printf("  read          %zu candidates, %d pass the antipodal and collision checks\n",
                set.candidates.size(), feasible);
  }
  PrintRejections(rejected);
  const std::vector<scenarios::GraspCandidate> in_region =
      scenarios::PruneToRegion(set.candidates, region);
  std::printf("  in G*         %zu of %zu (G* %s)\n", in_region.size(), set.candidates.size(),
              scenarios::FormatBox(region).c_str());
  if (!set.candidates.empty()) {
    size_t best = 0;
    for (size_t i = 1; i < set.candidates.size(); ++i) {
      if (set.candidates[i].score > set.candidates[best].score) best = i;
    }
    std::printf("  best score    %.3f (%s)\n", set.candidates[best].score,
                set.candidates[best].id.c_str());
  }
  const auto baseline = scenarios::FindBaseline(set.candidates, region);
  if (baseline) {
    std::printf("  baseline      %s (score %.3f, the best in G*)\n",
                set.candidates[*baseline].id.c_str(), set.candidates[*baseline].score);
  } else {
    std::printf("  baseline      none (no candidate in G*)\n");
  }
  if (a.only_in_region) set.candidates = in_region;
  scenarios::WriteCandidates(a.out, set, &region);
  std::printf("  candidates    %zu -> %s\n", set.candidates.size(), a.out.c_str());
}

}  // namespace

void AddCandidatesCommand(CLI::App* app) {
  auto args = std::make_shared<CandidatesArgs>();
  CLI::App* cmd = app->add_subcommand("candidates",
                                      "Sample antipodal grasp candidates (or convert a "
                                      "detector's), prune to G*, name the baseline");
  cmd->add_option("--object", args->object,
                  "object: a catalogue name (e.g. blue_mug) or an object file")
      ->required();
  cmd->add_option("--task", args->task,
                  "task: pour, shake, handover, or a task file (places the object, names G*)")
      ->capture_default_str();
  auto* sample =
      cmd->add_option("--sample", args->sample, "sample N candidates with the antipodal sampler");
  cmd->add_option("--seed", args->seed, "sampler seed")->capture_default_str();
  cmd->add_option("--approaches", args->approaches, "approach directions per contact pair")
      ->check(kPositive)
      ->capture_default_str();
  auto* from = cmd->add_option("--from", args->from, "read candidates from a file instead")
                   ->check(CLI::ExistingFile);
  AddDetectorOptions(cmd, &args->detector, "--from");
  cmd->add_flag("--only-in-region", args->only_in_region, "write only the candidates inside G*");
  cmd->add_option("--out", args->out, "candidate file to write (sagat JSON)")->required();
  sample->excludes(from);
  from->excludes(sample);
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools
