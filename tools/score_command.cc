// `sagat score`: every candidate forward simulated, seen by the camera and ranked by confidence.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "sagat/assessment/library.h"
#include "sagat/common/atomic_file.h"
#include "sagat/rendering/media.h"
#include "sagat/scenarios/fill.h"
#include "sagat/tools/assessment_support.h"
#include "sagat/tools/command.h"
#include "sagat/tools/detector_options.h"
#include "sagat/tools/option_checks.h"
#include "sagat/tools/output_paths.h"

namespace sagat::tools {
namespace {

namespace fs = std::filesystem;

struct ScoreArgs {
  std::string library, task = "pour", object, candidates, out, media;
  DetectorArgs detector;  // how --candidates is read
  int sample = 0, threads = 0, top = 10, particles = -1;
  uint64_t seed = 1;
  bool quiet = false;
};

void Run(const ScoreArgs& a) {
  const assessment::Library library = assessment::LoadLibrary(a.library);
  const auto object = LoadCatalogueObject(a.object);
  const scenarios::TaskSpec task =
      scenarios::WithFill(*object, LoadCatalogueTask(a.task), {a.particles, 0});
  const assessment::TaskAffordance& entry = library.task(task.name);
  const auto candidates =
      LoadOrSampleCandidates(*object, task, a.candidates, a.detector, a.sample, a.seed);
  CreateOutputFolders({a.out});
  CreateOutputFolderTrees({a.media});
  std::printf("sagat score: %zu candidates of %s for %s against %s (delta %.4g)\n",
              candidates.size(), object->spec.name.c_str(), task.name.c_str(), a.library.c_str(),
              entry.threshold.delta);
  std::fflush(stdout);
  const auto evaluations =
      ScoreAll(*object, task, *entry.policy, &entry, candidates, a.seed, a.threads, a.quiet);
  // one line per candidate, in the candidates' order (reproducible)
  std::string text;
  for (const auto& e : evaluations) text += assessment::EvaluationToJson(e, true) + "\n";
  WriteFileAtomically(a.out, text);
  // ranked table: confidence first, then the order given
  const std::vector<size_t> order = assessment::RankByConfidence(evaluations);
  int accepted = 0, in_region = 0, succeeded = 0;
  for (const auto& e : evaluations) {
    accepted += e.accepted;
    in_region += e.in_region;
    succeeded += e.run.success.success;
  }
  std::printf("  %4s %-14s %6s %12s %8s %8s %-15s %s\n", "rank", "candidate", "in G*", "confidence",
              "accepted", "success", "status", "in target / spilled");
  for (size_t r = 0; r < order.size() && static_cast<int>(r) < a.top; ++r) {
    const auto& e = evaluations[order[r]];
    const auto& rec = e.run.record;
    double in_target = 0, spilled = 0;
    if (!rec.frames.empty() && rec.num_particles > 0) {
      const auto& f = rec.final_frame().fates;
      in_target = double(f[1]) / rec.num_particles;
      spilled = double(f[2] + f[3]) / rec.num_particles;
    }
    std::printf("  %4zu %-14s %6s %12.4g %8s %8s %-15s %3.0f %% / %3.0f %%\n", r + 1,
                e.grasp.id.c_str(), e.in_region ? "yes" : "no", e.confidence.confidence,
                e.accepted ? "yes" : "no", e.run.success.success ? "yes" : "no",
                scenarios::StatusName(rec.status), 100 * in_target, 100 * spilled);
  }
  std::printf("  %d of %zu accepted (C > delta), %d in G*, %d succeed by the ground truth\n",
              accepted, evaluations.size(), in_region, succeeded);
  if (succeeded > 0 && succeeded < static_cast<int>(evaluations.size())) {
    // how well C separates this set's successes from its failures
    std::vector<double> scores;
    std::vector<bool> labels;
    for (const auto& e : evaluations) {
      scores.push_back(e.confidence.confidence);
      labels.push_back(e.run.success.success);
    }
    double low = 0, high = 0;
    assessment::CalcAucInterval(scores, labels, 2000, 0.95, 1, &low, &high);
    std::printf("  ROC AUC of C against the ground truth: %.3f [%.3f, %.3f]\n",
                assessment::CalcRocAuc(scores, labels), low, high);
  }
  if (!a.media.empty() && !evaluations.empty()) {
    // the best and the worst again, with pictures (the rollouts are deterministic)
    EnsureDirectory(a.media);
    rendering::CameraView view;
    scenarios::SceneCache scenes(1);
    assessment::CandidateScorer scorer(*object, task, *entry.policy, &entry, &view, &scenes);
    for (const auto& [name, index] : {std::pair<const char*, size_t>{"best", order.front()},
                                      std::pair<const char*, size_t>{"worst", order.back()}}) {
      scenarios::CameraOutputs outputs;
      outputs.video_path = a.media + "/" + name + ".mp4";
      outputs.contact_sheet_path = a.media + "/" + name + ".png";
      const auto& grasp = candidates[index];
      const assessment::CandidateEvaluation e = scorer.Evaluate(grasp, a.seed, outputs);
      // the sheet says which candidate it shows, its C against δ and what happened
      if (!fs::exists(outputs.contact_sheet_path)) {
        std::printf("  media %-5s %s: no pictures (%s: nothing was simulated)\n", name,
                    grasp.id.c_str(), scenarios::StatusName(e.status()));
      } else {
        std::vector<std::string> caption = {std::string(name) + ": " + grasp.id + ", " + task.name +
                                            " on " + object->spec.name + ", seed " +
                                            std::to_string(a.seed)};
        for (const std::string& line : assessment::DescribeEvaluation(e, entry.threshold.delta))
          caption.push_back(line);
        rendering::WritePng(
            outputs.contact_sheet_path,
            rendering::AddCaption(rendering::ReadImage(outputs.contact_sheet_path), caption));
        std::printf("  media %-5s %s: %s, %s\n", name, grasp.id.c_str(),
                    outputs.contact_sheet_path.c_str(), outputs.video_path.c_str());
      }
    }
  }
  std::printf("  results %s\n", a.out.c_str());
}

}  // namespace

void AddScoreCommand(CLI::App* app) {
  auto args = std::make_shared<ScoreArgs>();
  CLI::App* cmd = app->add_subcommand(
      "score", "Rank an object's grasp candidates by their rolled-out confidence");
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
  cmd->add_option("--particles", args->particles,
                  "liquid particles (overrides the task's, as a batch job's \"particles\")")
      ->check(kNonNegative)
      ->check(CLI::NonNegativeNumber);
  AddSeedAndThreadsOptions(cmd, &args->seed, &args->threads);
  cmd->add_option("--top", args->top, "rows of the ranked table")
      ->check(kPositive)
      ->capture_default_str();
  cmd->add_option("--media", args->media,
                  "write a contact sheet and a video of the best and the worst candidate here");
  cmd->add_flag("--quiet", args->quiet, "no progress");
  cmd->add_option("--out", args->out, "results, one JSON line per candidate")->required();
  cmd->callback([args] { Run(*args); });
}

}  // namespace sagat::tools
