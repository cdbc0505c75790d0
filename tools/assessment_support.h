#pragma once
// Loading and options shared by `sagat learn`, `sagat score` and `sagat transfer`: the object and
// task by name or file, the candidates (a file or the sampler), and scoring many candidates on a
// pool of threads, each with its own camera view.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sagat/assessment/scoring.h"
#include "sagat/batch/progress.h"
#include "sagat/common/error.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/catalogue.h"
#include "sagat/tools/catalogue_paths.h"
#include "sagat/tools/detector_options.h"
#include "sagat/tools/option_checks.h"

namespace sagat::tools {

// objects and tasks by catalogue name or file (scenarios/catalogue.h)
using scenarios::LoadCatalogueObject;
using scenarios::LoadCatalogueTask;

// Candidates from a file (of the format and conventions `detector` says) or `sample` sampled
// ones; refuses a file made for another object.
inline std::vector<scenarios::GraspCandidate> LoadOrSampleCandidates(
    const scenarios::ObjectModel& object, const scenarios::TaskSpec& task, const std::string& file,
    const DetectorArgs& detector, int sample, uint64_t seed) {
  if (!file.empty()) {
    const scenarios::CandidateSet set =
        scenarios::ReadCandidates(file, detector.Format(), detector.Import());
    if (!set.object.empty() && set.object != object.spec.name) {
      ThrowInputError(
          file, "object",
          "the candidates are for '" + set.object + "', not '" + object.spec.name + "'");
    }
    if (set.candidates.empty()) ThrowInputError(file, "candidates", "no candidate in the file");
    return set.candidates;
  }
  if (sample <= 0)
    ThrowInputError("", "--sample", "give --candidates FILE or --sample N with N > 0");
  scenarios::CandidateOptions options;
  options.num_candidates = sample;
  return scenarios::SampleAntipodalCandidates(object, task, options, seed);
}

// --seed (of the sampler and of the settled scene every candidate starts from) and --threads,
// as learn, score and transfer take them.
inline void AddSeedAndThreadsOptions(CLI::App* cmd, uint64_t* seed, int* threads) {
  cmd->add_option(
         "--seed", *seed,
         "seed of the sampler and of the scene every candidate starts from (the settled liquid)")
      ->capture_default_str();
  cmd->add_option("--threads", *threads, "threads (0: the CPUs this process may use)")
      ->check(kNonNegative)
      ->capture_default_str();
}

// ScoreCandidates with the batch progress display on stderr (a bar with rate and ETA on a
// terminal, periodic lines otherwise).
inline std::vector<assessment::CandidateEvaluation> ScoreAll(
    const scenarios::ObjectModel& object, const scenarios::TaskSpec& task,
    const dmp::DmpPolicy& policy, const assessment::TaskAffordance* entry,
    const std::vector<scenarios::GraspCandidate>& candidates, uint64_t seed, int threads,
    bool quiet) {
  batch::Progress progress(candidates.size(), 0, quiet ? nullptr : stderr, 10.0, "  simulated");
  auto evaluations = assessment::ScoreCandidates(object, task, policy, entry, candidates, seed,
                                                 threads, [&](size_t) { progress.Add(false); });
  progress.Finish();
  return evaluations;
}

}  // namespace sagat::tools
