#pragma once
// Loading shared by `sagat learn`, `sagat score` and `sagat transfer`: the object and task by
// name or file, the candidates (a file or the sampler), and scoring many candidates on a pool
// of threads, each with its own camera view.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "assessment/scoring.h"
#include "batch/pool.h"
#include "common/error.h"
#include "rendering/camera_view.h"
#include "scenarios/candidates.h"
#include "scenarios/catalogue.h"
#include "tools/catalogue_paths.h"

namespace sagat::tools {

inline std::shared_ptr<const scenarios::ObjectModel> LoadCatalogueObject(const std::string& name) {
  return scenarios::LoadObject(scenarios::ResolveObjectFile(name, ScenariosDir() + "/objects"));
}

inline scenarios::TaskSpec LoadCatalogueTask(const std::string& name) {
  return scenarios::ResolveTask(name, ScenariosDir() + "/tasks");
}

// Candidates from a file (sagat JSON) or `sample` sampled ones; refuses a file made for
// another object.
inline std::vector<scenarios::GraspCandidate> LoadOrSampleCandidates(
    const scenarios::ObjectModel& object, const scenarios::TaskSpec& task, const std::string& file,
    int sample, uint64_t seed) {
  if (!file.empty()) {
    const scenarios::CandidateSet set =
        scenarios::ReadCandidates(file, scenarios::CandidateFormat::kSagat, {});
    if (!set.object.empty() && set.object != object.spec.name) {
      ThrowInputError(file, "object", "the candidates are for '" + set.object + "', not '" +
                                          object.spec.name + "'");
    }
    if (set.candidates.empty()) ThrowInputError(file, "candidates", "no candidate in the file");
    return set.candidates;
  }
  if (sample <= 0) ThrowInputError("", "--sample", "give --candidates FILE or --sample N with N > 0");
  scenarios::CandidateOptions options;
  options.num_candidates = sample;
  return scenarios::SampleAntipodalCandidates(object, task, options, seed);
}

// Scores candidates on `threads` threads; results in the candidates' order, whatever the
// schedule. Progress goes to stderr.
inline std::vector<assessment::CandidateEvaluation> ScoreAll(
    const scenarios::ObjectModel& object, const scenarios::TaskSpec& task,
    const dmp::DmpPolicy& policy, const assessment::TaskAffordance* entry,
    const std::vector<scenarios::GraspCandidate>& candidates, uint64_t seed, int threads,
    bool quiet) {
  std::vector<batch::WorkItem> items;
  for (size_t i = 0; i < candidates.size(); ++i) items.push_back({i, candidates[i].id});
  std::vector<assessment::CandidateEvaluation> evaluations(candidates.size());
  struct ScoreWorker : batch::Worker {
    ScoreWorker(const scenarios::ObjectModel& o, const scenarios::TaskSpec& t,
                const dmp::DmpPolicy& p, const assessment::TaskAffordance* e,
                const std::vector<scenarios::GraspCandidate>& c, uint64_t s,
                std::vector<assessment::CandidateEvaluation>* out)
        : scorer(o, t, p, e, &view), candidates(c), seed(s), evaluations(out) {}
    batch::ItemResult Evaluate(const batch::WorkItem& item) override {
      const auto& grasp = candidates[item.index];
      auto& evaluation = (*evaluations)[item.index];
      try {
        evaluation = scorer.Evaluate(grasp, assessment::CandidateSeed(seed, grasp.id));
      } catch (const std::exception& e) {
        evaluation.grasp = grasp;
        evaluation.error = e.what();  // recorded, and the batch goes on
      }
      return {item.id, "{}", !evaluation.error.empty()};
    }
    rendering::CameraView view;
    assessment::CandidateScorer scorer;
    const std::vector<scenarios::GraspCandidate>& candidates;
    uint64_t seed;
    std::vector<assessment::CandidateEvaluation>* evaluations;
  };
  size_t done = 0;
  batch::RunThreadPool(
      items,
      [&] { return std::make_unique<ScoreWorker>(object, task, policy, entry, candidates, seed, &evaluations); },
      threads, [&](batch::ItemResult) {
        ++done;
        if (!quiet) std::fprintf(stderr, "\r  simulated %zu/%zu candidates", done, candidates.size());
      });
  if (!quiet) std::fprintf(stderr, "\n");
  return evaluations;
}

}  // namespace sagat::tools
