// `sagat transfer`: the paper's Algorithm 1. Candidates pruned to G*, ordered by their likeness
// to the library's best experiences, forward simulated in that order until one passes δ.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "sagat/assessment/library.h"
#include "sagat/assessment/transfer_decision.h"
#include "sagat/batch/progress.h"
#include "sagat/common/atomic_file.h"
#include "sagat/common/pose.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/fill.h"
#include "sagat/tools/assessment_support.h"
#include "sagat/tools/command.h"
#include "sagat/tools/detector_options.h"
#include "sagat/tools/option_checks.h"
#include "sagat/tools/output_paths.h"

namespace sagat::tools {
namespace {

struct TransferArgs {
  std::string library, task = "pour", object, candidates, out;
  DetectorArgs detector;  // how --candidates is read
  int sample = 0, threads = 0;
  uint64_t seed = 1;
  bool exhaustive = false, one_shot_only = false, quiet = false;
};

void Run(const TransferArgs& a) {
  const assessment::Library library = assessment::LoadLibrary(a.library);
  const auto object = LoadCatalogueObject(a.object);
  const scenarios::TaskSpec task = scenarios::WithFill(*object, LoadCatalogueTask(a.task));
  const assessment::TaskAffordance& entry = library.task(task.name);
  const auto candidates =
      LoadOrSampleCandidates(*object, task, a.candidates, a.detector, a.sample, a.seed);
  CreateOutputFolders({a.out});
  if (a.exhaustive && a.one_shot_only)
    ThrowInputError("", "--one-shot-only", "cannot be combined with --exhaustive");
  const assessment::TransferSearch search = a.exhaustive ? assessment::TransferSearch::kExhaustive
                                            : a.one_shot_only
                                                ? assessment::TransferSearch::kOneShotOnly
                                                : assessment::TransferSearch::kOneShot;
  const size_t in_region =
      scenarios::PruneToRegion(candidates, object->spec.GraspRegion(task.name)).size();
  std::printf("sagat transfer: %s on %s, %zu candidates, %zu in G*; %s; delta %.4g\n",
              task.name.c_str(), object->spec.name.c_str(), candidates.size(), in_region,
              a.exhaustive ? "exhaustive search" : "one-shot order", entry.threshold.delta);
  std::fflush(stdout);
  // progress of the parallel rollouts (none with --one-shot-only)
  batch::Progress progress(in_region, 0, a.quiet || a.one_shot_only ? nullptr : stderr, 10.0,
                           "  simulated");
  const assessment::TransferDecision d = assessment::DecideTransfer(
      *object, task, entry, candidates, a.seed, search, a.threads,
      [&](size_t) { progress.Add(false); }, a.candidates);
  progress.Finish();
  const assessment::TransferResult& result = d.result;
  if (!a.exhaustive) {
    for (const auto& c : result.evaluated) {
      std::printf("  tried %-14s C = %-10.4g %-9s ground truth: %s\n", c.grasp.id.c_str(),
                  c.confidence.confidence, c.accepted ? "accepted" : "rejected",
                  d.Succeeded(c) ? "success" : "failure");
    }
  }
  const char* rule = a.exhaustive ? "eq. 4, arg max of C with C > delta"
                                  : "Algorithm 1, first above delta in one-shot order";
  if (result.found) {
    const auto& choice = result.choice();
    const Vector7d pose = PoseToXyzQxyzw(choice.grasp.X_OG);
    std::printf("  chosen %s (%s): C = %.4g > delta after %d rollout%s; ground truth: %s\n",
                choice.grasp.id.c_str(), rule, choice.confidence.confidence, result.num_rollouts,
                result.num_rollouts == 1 ? "" : "s", d.Succeeded(choice) ? "success" : "failure");
    std::printf("  pose (x y z qx qy qz qw) %.4f %.4f %.4f %.4f %.4f %.4f %.4f\n", pose[0], pose[1],
                pose[2], pose[3], pose[4], pose[5], pose[6]);
  } else {
    std::printf("  none (%s): no candidate passed delta after %d rollouts\n", rule,
                result.num_rollouts);
  }
  if (!a.one_shot_only) {
    // the variant: the arg max of C over every candidate tried, δ or not
    if (d.argmax.found) {
      const auto& best = d.argmax.choice();
      std::printf(
          "  arg max of C over the %zu candidates: %s, C = %.4g (%s delta); ground truth: %s\n",
          d.ordered.size(), best.grasp.id.c_str(), best.confidence.confidence,
          best.accepted ? "above" : "not above", d.Succeeded(best) ? "success" : "failure");
    } else {
      std::printf("  arg max of C: none (no candidate has an outcome)\n");
    }
  }
  if (d.baseline)
    std::printf("  stand-alone baseline (best detector score in G*): %s\n", d.baseline->id.c_str());
  if (!a.out.empty()) {
    WriteFileAtomically(a.out, assessment::TransferDecisionToJson(d));
    std::printf("  decision %s\n", a.out.c_str());
  }
}

}  // namespace

void AddTransferCommand(CLI::App* app) {
  auto args = std::make_shared<TransferArgs>();
  CLI::App* cmd =
      app->add_subcommand("transfer", "Algorithm 1: the grasp to execute on a new object, or none");
  cmd->add_option("--library", args->library, "task-affordance library (sagat learn)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--task", args->task, "task name or task file")->capture_default_str();
  cmd->add_option("--object", args->object, "object: catalogue name or file")->required();
  cmd->add_option("--candidates", args->candidates, "candidates file (see --format)")
      ->check(CLI::ExistingFile);
  AddDetectorOptions(cmd, &args->detector, "--candidates");
  cmd->add_option("--sample", args->sample, "sample N antipodal candidates instead")
      ->check(kPositive);
  cmd->add_flag("--exhaustive", args->exhaustive,
                "choose by eq. 4 (the arg max of C with C > delta) instead of Algorithm 1");
  cmd->add_flag("--one-shot-only", args->one_shot_only,
                "simulate only Algorithm 1's candidates, one at a time (no arg-max variant)");
  AddSeedAndThreadsOptions(cmd, &args->seed, &args->threads);
  cmd->add_flag("--quiet", args->quiet, "no progress");
  cmd->add_option("--out", args->out, "write the decision as JSON");
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools
