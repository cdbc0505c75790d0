#include "sagat/assessment/scoring.h"

#include <algorithm>
#include <chrono>
#include <fstream>

#include <nlohmann/json.hpp>

#include "sagat/batch/pool.h"
#include "sagat/common/error.h"
#include "sagat/common/internal/json_reader.h"
#include "sagat/scenarios/candidates.h"

namespace sagat::assessment {

CandidateScorer::CandidateScorer(const scenarios::ObjectModel& object,
                                 const scenarios::TaskSpec& task, const dmp::DmpPolicy& policy,
                                 const TaskAffordance* entry, rendering::CameraView* view,
                                 scenarios::SceneCache* scenes, uint64_t scene_key)
    : object_(object),
      task_(task),
      policy_(policy),
      entry_(entry),
      view_(view),
      scenes_(scenes),
      scene_key_(scene_key) {
  SAGAT_DEMAND(view != nullptr);
  if (entry_) params_ = entry_->outcome_params;
}

CandidateEvaluation CandidateScorer::Evaluate(const scenarios::GraspCandidate& grasp, uint64_t seed,
                                              const scenarios::CameraOutputs& outputs,
                                              const EvaluationLimits& limits) const {
  CandidateEvaluation e;
  e.grasp = grasp;
  e.seed = seed;
  const auto region = object_.spec.grasp_region.find(task_.name);
  e.in_region =
      region != object_.spec.grasp_region.end() && scenarios::InGraspRegion(region->second, grasp);
  scenarios::RolloutOptions options;
  options.camera_view = view_;
  options.camera = entry_ ? entry_->camera : task_.camera;
  options.camera_outputs = outputs;
  options.camera_region = params_.region;
  options.camera_depth_gap =
      params_.clearance && params_.clearance_measure == ClearanceMeasure::kDepth;
  options.fault = limits.fault;
  const auto deadline_from_now = [&] {
    if (!(limits.timeout_s > 0)) return std::chrono::steady_clock::time_point::max();
    return std::chrono::steady_clock::now() +
           std::chrono::duration_cast<std::chrono::steady_clock::duration>(
               std::chrono::duration<double>(limits.timeout_s));
  };
  try {
    std::shared_ptr<const scenarios::SettledScene> scene;
    // a shared settle gets the timeout of the candidate that settles it
    if (scenes_) scene = scenes_->Get(scene_key_, object_, task_, seed, deadline_from_now());
    // the candidate's own time: from here, whoever settled the shared scene
    options.deadline = deadline_from_now();
    e.run = scene ? scenarios::RunTask(*scene, object_, task_, policy_, grasp, options)
                  : scenarios::RunTask(object_, task_, policy_, grasp, seed, options);
  } catch (const InputError& error) {
    // nothing could run: the status says why (a broken invariant or a failing renderer is not
    // the candidate's and propagates)
    e.run.record.status = scenarios::RolloutStatus::kInvalidInput;
    e.run.record.message = error.what();
    return e;
  }
  if (e.run.record.has_camera && !e.run.record.frames.empty()) {
    e.outcome = CalcOutcome(e.run.record, params_);
  }
  if (entry_) {
    e.confidence = ScoreOutcome(*entry_, e.outcome);
    e.accepted = e.confidence.confidence > entry_->threshold.delta;
    if (params_.kind == OutcomeKind::kTaskFeatures &&
        entry_->confidence_options.divergence == DivergenceKind::kDiscrete &&
        e.confidence.best >= 0 && !e.outcome.empty()) {
      const std::vector<double> d =
          CalcDivergenceByFeature(params_, entry_->successes[e.confidence.best].outcome, e.outcome);
      for (size_t f = 0; f < d.size(); ++f)
        e.divergence_by_feature.emplace_back(TaskFeatureName(params_, static_cast<int>(f)), d[f]);
    }
  }
  return e;
}

std::vector<CandidateEvaluation> ScoreCandidates(
    const scenarios::ObjectModel& object, const scenarios::TaskSpec& task,
    const dmp::DmpPolicy& policy, const TaskAffordance* entry,
    const std::vector<scenarios::GraspCandidate>& candidates, uint64_t seed, int num_threads,
    const std::function<void(size_t)>& on_done) {
  std::vector<batch::WorkItem> items;
  for (size_t i = 0; i < candidates.size(); ++i) items.push_back({i, candidates[i].id});
  std::vector<CandidateEvaluation> evaluations(candidates.size());
  // one camera view and scorer per thread; each writes only its items' slots
  struct ScoreWorker : batch::Worker {
    ScoreWorker(const scenarios::ObjectModel& o, const scenarios::TaskSpec& t,
                const dmp::DmpPolicy& p, const TaskAffordance* e,
                const std::vector<scenarios::GraspCandidate>& c, uint64_t s,
                scenarios::SceneCache* scenes, std::vector<CandidateEvaluation>* out)
        : scorer(o, t, p, e, &view, scenes), candidates(c), seed(s), evaluations(out) {}
    batch::ItemResult Evaluate(const batch::WorkItem& item) override {
      const scenarios::GraspCandidate& grasp = candidates[item.index];
      CandidateEvaluation& evaluation = (*evaluations)[item.index];
      evaluation = scorer.Evaluate(grasp, seed);
      return {item.id, "{}", scenarios::IsFailure(evaluation.status())};
    }
    rendering::CameraView view;
    CandidateScorer scorer;
    const std::vector<scenarios::GraspCandidate>& candidates;
    uint64_t seed;
    std::vector<CandidateEvaluation>* evaluations;
  };
  size_t done = 0;
  scenarios::SceneCache scenes(1);
  batch::RunThreadPool(
      items,
      [&] {
        return std::make_unique<ScoreWorker>(object, task, policy, entry, candidates, seed, &scenes,
                                             &evaluations);
      },
      num_threads,
      [&](batch::ItemResult) {
        ++done;
        if (on_done) on_done(done);
      },
      batch::WorkerErrors::kPropagate);
  return evaluations;
}

std::vector<ScoredCandidate> ReadScoreResults(const std::string& path) {
  std::ifstream in(path);
  if (!in) ThrowInputError(path, "", "cannot open the results file");
  const ::sagat::internal::JsonReader reader(path);
  std::vector<ScoredCandidate> out;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (text.empty()) continue;
    const std::string line = "line " + std::to_string(number);
    const nlohmann::json j = ::sagat::internal::ParseJson(text, path, line);
    if (j.is_object() && j.contains("format")) continue;  // a batch file's header
    ScoredCandidate c;
    c.grasp.id = j.contains("candidate") ? reader.String(j, line, "candidate")
                                         : reader.String(j, line, "id");
    const Eigen::VectorXd pose = reader.Vector(j, line, "pose", 7);
    c.grasp.X_OG = PoseFromXyzQxyzw(Vector7d(pose), line + ".pose");
    c.grasp.width = reader.Number(j, line, "width");
    c.grasp.score = reader.Number(j, line, "score");
    c.confidence = reader.Number(j, line, "confidence");
    c.accepted = reader.Bool(j, line, "accepted");
    c.success = reader.Bool(reader.Object(j, line, "success"), line + ".success", "ok");
    const std::string status = reader.String(j, line, "status");
    if (!scenarios::ParseStatus(status, &c.status))
      reader.Fail(line + ".status", "unknown status '" + status + "'");
    out.push_back(c);
  }
  return out;
}

std::vector<std::string> DescribeEvaluation(const CandidateEvaluation& e, double delta) {
  char line[160];
  std::snprintf(line, sizeof(line), "C = %.4g %s delta = %.4g (%s)", e.confidence.confidence,
                e.accepted ? ">" : "<=", delta, e.accepted ? "accepted" : "rejected");
  std::vector<std::string> lines = {line};
  const scenarios::SuccessReport& success = e.run.success;
  std::string verdict = success.success ? "ground truth: success" : "ground truth: failure";
  if (e.status() != scenarios::RolloutStatus::kOk) {
    verdict += std::string(" (") + scenarios::StatusName(e.status()) +
               (e.run.record.message.empty() ? "" : ": " + e.run.record.message) + ")";
  } else if (!success.success && !success.reasons.empty()) {
    verdict += " (" + success.reasons.front() + ")";
  }
  lines.push_back(verdict);
  return lines;
}

std::vector<size_t> RankByConfidence(const std::vector<CandidateEvaluation>& evaluations) {
  std::vector<size_t> order(evaluations.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) {
    return evaluations[x].confidence.confidence > evaluations[y].confidence.confidence;
  });
  return order;
}

std::string EvaluationToJson(const CandidateEvaluation& e, bool include_timing) {
  using nlohmann::json;
  json j;
  j["id"] = e.grasp.id;
  const Vector7d pose = PoseToXyzQxyzw(e.grasp.X_OG);
  j["pose"] = std::vector<double>(pose.data(), pose.data() + 7);
  j["width"] = e.grasp.width;
  j["score"] = e.grasp.score;
  j["in_region"] = e.in_region;
  j["confidence"] = e.confidence.confidence;
  json kl = json::array();
  for (const double d : e.confidence.kl) kl.push_back(std::isfinite(d) ? json(d) : json(nullptr));
  j["kl"] = kl;
  if (!e.divergence_by_feature.empty()) {
    // the nearest α's D split by feature
    json by_feature;
    for (const auto& [name, d] : e.divergence_by_feature) by_feature[name] = d;
    j["divergence_by_feature"] = by_feature;
  }
  j["accepted"] = e.accepted;
  const scenarios::RolloutRecord& r = e.run.record;
  j["status"] = scenarios::StatusName(r.status);
  j["message"] = r.message;
  j["success"] = {{"ok", e.run.success.success}, {"reasons", e.run.success.reasons}};
  json liquid;
  if (!r.frames.empty()) {
    const auto& fates = r.final_frame().fates;
    for (int k = 0; k < physics::kNumParticleFates; ++k) {
      liquid[physics::FateName(static_cast<physics::ParticleFate>(k))] =
          r.num_particles ? double(fates[k]) / r.num_particles : 0.0;
    }
  }
  liquid["particles"] = r.num_particles;
  j["liquid"] = liquid;
  j["seed"] = e.seed;
  if (include_timing) {
    j["timing"] = {{"total_s", r.timing.total},
                   {"physics_task_s", r.timing.task},
                   {"camera_s", r.timing.observer},
                   {"steps", r.timing.steps}};
  }
  return j.dump();
}

}  // namespace sagat::assessment
