// `sagat transfer`: the paper's Algorithm 1. Candidates pruned to G*, ordered by their likeness
// to the library's best experiences, forward simulated in that order until one passes δ.
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "assessment/library.h"
#include "assessment/one_shot.h"
#include "assessment/transfer.h"
#include "common/atomic_file.h"
#include "scenarios/candidates.h"
#include "scenarios/fill.h"
#include "tools/assessment_support.h"
#include "tools/command.h"
#include "tools/detector_options.h"
#include "tools/output_paths.h"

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
  const scenarios::OrientedBox& region = object->spec.GraspRegion(task.name);
  const auto pruned = scenarios::PruneToRegion(candidates, region);
  if (pruned.empty()) {
    ThrowInputError(a.candidates, "candidates",
                    "none of the " + std::to_string(candidates.size()) +
                        " candidates lies in G* of " + object->spec.name + " for " + task.name);
  }
  const auto baseline = scenarios::FindBaseline(candidates, region);
  std::printf("sagat transfer: %s on %s, %zu candidates, %zu in G*; %s; delta %.4g\n",
              task.name.c_str(), object->spec.name.c_str(), candidates.size(), pruned.size(),
              a.exhaustive ? "exhaustive search" : "one-shot order", entry.threshold.delta);
  if (a.exhaustive && a.one_shot_only)
    ThrowInputError("", "--one-shot-only", "cannot be combined with --exhaustive");
  std::fflush(stdout);
  std::vector<scenarios::GraspCandidate> ordered;
  for (const auto& o : assessment::OrderCandidates(pruned, region, entry.ranked_grasps))
    ordered.push_back(o.grasp);

  // the forward simulations: every candidate in G* (in parallel), unless only Algorithm 1's
  // own rollouts are wanted (--one-shot-only: one at a time, stopping at the first above δ)
  std::map<std::string, assessment::CandidateEvaluation> evaluations;
  assessment::TransferResult result, argmax;
  const double delta = entry.threshold.delta;
  if (a.one_shot_only) {
    rendering::CameraView view;
    scenarios::SceneCache scenes(1);  // every candidate starts from the one settled scene
    const assessment::CandidateScorer scorer(*object, task, *entry.policy, &entry, &view, &scenes);
    result = assessment::RunOneShotTransfer(
        ordered,
        [&](const scenarios::GraspCandidate& grasp) {
          const auto e = scorer.Evaluate(grasp, a.seed);
          evaluations[grasp.id] = e;
          return e.outcome;
        },
        entry, delta);
  } else {
    const auto all =
        ScoreAll(*object, task, *entry.policy, &entry, ordered, a.seed, a.threads, a.quiet);
    std::vector<assessment::CandidateAssessment> assessments;
    for (size_t i = 0; i < all.size(); ++i) {
      assessments.push_back({static_cast<int>(i), all[i].grasp, all[i].confidence, false});
      evaluations[all[i].grasp.id] = all[i];
    }
    result = a.exhaustive ? assessment::SelectBest(assessments, delta)
                          : assessment::SelectFirstAboveDelta(assessments, delta);
    argmax = assessment::SelectArgMax(assessments, delta);
  }
  const auto success_of = [&](const assessment::CandidateAssessment& c) {
    return evaluations.at(c.grasp.id).run.success.success;
  };
  if (!a.exhaustive) {
    for (const auto& c : result.evaluated) {
      std::printf("  tried %-14s C = %-10.4g %-9s ground truth: %s\n", c.grasp.id.c_str(),
                  c.confidence.confidence, c.accepted ? "accepted" : "rejected",
                  success_of(c) ? "success" : "failure");
    }
  }
  nlohmann::json decision;
  decision["task"] = task.name;
  decision["object"] = object->spec.name;
  decision["mode"] = a.exhaustive ? "exhaustive" : "one_shot";
  decision["delta"] = delta;
  decision["candidates"] = candidates.size();
  decision["in_region"] = pruned.size();
  decision["rollouts"] = a.one_shot_only ? result.num_rollouts : static_cast<int>(ordered.size());
  decision["algorithm1_rollouts"] = result.num_rollouts;
  decision["baseline"] =
      baseline ? nlohmann::json(candidates[*baseline].id) : nlohmann::json(nullptr);
  const auto grasp_json = [&](const assessment::CandidateAssessment& c) {
    const Vector7d pose = PoseToXyzQxyzw(c.grasp.X_OG);
    return nlohmann::json{
        {"id", c.grasp.id},           {"pose", std::vector<double>(pose.data(), pose.data() + 7)},
        {"width", c.grasp.width},     {"confidence", c.confidence.confidence},
        {"passes_delta", c.accepted}, {"ground_truth_success", success_of(c)}};
  };
  const char* rule = a.exhaustive ? "eq. 4, arg max of C with C > delta"
                                  : "Algorithm 1, first above delta in one-shot order";
  if (result.found) {
    const auto& choice = result.choice();
    decision["grasp"] = grasp_json(choice);
    const Vector7d pose = PoseToXyzQxyzw(choice.grasp.X_OG);
    std::printf("  chosen %s (%s): C = %.4g > delta after %d rollout%s; ground truth: %s\n",
                choice.grasp.id.c_str(), rule, choice.confidence.confidence, result.num_rollouts,
                result.num_rollouts == 1 ? "" : "s", success_of(choice) ? "success" : "failure");
    std::printf("  pose (x y z qx qy qz qw) %.4f %.4f %.4f %.4f %.4f %.4f %.4f\n", pose[0], pose[1],
                pose[2], pose[3], pose[4], pose[5], pose[6]);
  } else {
    decision["grasp"] = nullptr;
    std::printf("  none (%s): no candidate passed delta after %d rollouts\n", rule,
                result.num_rollouts);
  }
  if (!a.one_shot_only) {
    // the variant: the arg max of C over every candidate tried, δ or not
    if (argmax.found) {
      const auto& best = argmax.choice();
      decision["argmax"] = grasp_json(best);
      std::printf(
          "  arg max of C over the %zu candidates: %s, C = %.4g (%s delta); ground truth: %s\n",
          ordered.size(), best.grasp.id.c_str(), best.confidence.confidence,
          best.accepted ? "above" : "not above", success_of(best) ? "success" : "failure");
    } else {
      decision["argmax"] = nullptr;
      std::printf("  arg max of C: none (no candidate has an outcome)\n");
    }
  }
  if (baseline)
    std::printf("  stand-alone baseline (best detector score in G*): %s\n",
                candidates[*baseline].id.c_str());
  if (!a.out.empty()) {
    WriteFileAtomically(a.out, decision.dump(1) + "\n");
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
  cmd->add_option("--sample", args->sample, "sample N antipodal candidates instead");
  cmd->add_flag("--exhaustive", args->exhaustive,
                "choose by eq. 4 (the arg max of C with C > delta) instead of Algorithm 1");
  cmd->add_flag("--one-shot-only", args->one_shot_only,
                "simulate only Algorithm 1's candidates, one at a time (no arg-max variant)");
  cmd->add_option(
         "--seed", args->seed,
         "seed of the sampler and of the scene every candidate starts from (the settled liquid)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "threads (0: the CPUs this process may use)")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress");
  cmd->add_option("--out", args->out, "write the decision as JSON");
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools
