#include "sagat/assessment/transfer_decision.h"

#include <nlohmann/json.hpp>

#include "sagat/assessment/one_shot.h"
#include "sagat/common/error.h"
#include "sagat/common/pose.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/scene_cache.h"

namespace sagat::assessment {

const char* TransferSearchName(TransferSearch search) {
  switch (search) {
    case TransferSearch::kOneShot:
      return "one_shot";
    case TransferSearch::kExhaustive:
      return "exhaustive";
    case TransferSearch::kOneShotOnly:
      return "one_shot_only";
  }
  return "?";
}

TransferSearch ParseTransferSearch(const std::string& name, const std::string& what) {
  for (TransferSearch s :
       {TransferSearch::kOneShot, TransferSearch::kExhaustive, TransferSearch::kOneShotOnly}) {
    if (name == TransferSearchName(s)) return s;
  }
  ThrowInputError("", what,
                  "unknown search '" + name + "' (known: one_shot, exhaustive, one_shot_only)");
}

int TransferDecision::num_rollouts() const {
  return search == TransferSearch::kOneShotOnly ? result.num_rollouts
                                                : static_cast<int>(ordered.size());
}

bool TransferDecision::Succeeded(const CandidateAssessment& candidate) const {
  return evaluations.at(candidate.grasp.id).run.success.success;
}

TransferDecision DecideTransfer(const scenarios::ObjectModel& object,
                                const scenarios::TaskSpec& task, const TaskAffordance& entry,
                                const std::vector<scenarios::GraspCandidate>& candidates,
                                uint64_t seed, TransferSearch search, int num_threads,
                                const std::function<void(size_t)>& on_done,
                                const std::string& source) {
  TransferDecision d;
  d.object = object.spec.name;
  d.task = task.name;
  d.search = search;
  d.delta = entry.threshold.delta;
  d.num_candidates = candidates.size();
  // G*, the baseline and the one-shot order
  const scenarios::OrientedBox& region = object.spec.GraspRegion(task.name);
  const auto pruned = scenarios::PruneToRegion(candidates, region);
  if (pruned.empty()) {
    ThrowInputError(source, "candidates",
                    "none of the " + std::to_string(candidates.size()) +
                        " candidates lies in G* of " + object.spec.name + " for " + task.name);
  }
  if (const auto baseline = scenarios::FindBaseline(candidates, region))
    d.baseline = candidates[*baseline];
  for (const auto& o : OrderCandidates(pruned, region, entry.ranked_grasps))
    d.ordered.push_back(o.grasp);

  // the forward simulations: every candidate in G* (in parallel), unless only Algorithm 1's
  // own rollouts are wanted (one at a time, stopping at the first above δ)
  if (search == TransferSearch::kOneShotOnly) {
    rendering::CameraView view;
    scenarios::SceneCache scenes(1);  // every candidate starts from the one settled scene
    const CandidateScorer scorer(object, task, *entry.policy, &entry, &view, &scenes);
    d.result = RunOneShotTransfer(
        d.ordered,
        [&](const scenarios::GraspCandidate& grasp) {
          const auto e = scorer.Evaluate(grasp, seed);
          d.evaluations[grasp.id] = e;
          return e.outcome;
        },
        entry, d.delta);
    return d;
  }
  const auto all =
      ScoreCandidates(object, task, *entry.policy, &entry, d.ordered, seed, num_threads, on_done);
  std::vector<CandidateAssessment> assessments;
  for (size_t i = 0; i < all.size(); ++i) {
    assessments.push_back({static_cast<int>(i), all[i].grasp, all[i].confidence, false});
    d.evaluations[all[i].grasp.id] = all[i];
  }
  d.result = search == TransferSearch::kExhaustive ? SelectBest(assessments, d.delta)
                                                   : SelectFirstAboveDelta(assessments, d.delta);
  d.argmax = SelectArgMax(assessments, d.delta);
  return d;
}

std::string TransferDecisionToJson(const TransferDecision& d) {
  const auto grasp_json = [&](const CandidateAssessment& c) {
    const Vector7d pose = PoseToXyzQxyzw(c.grasp.X_OG);
    return nlohmann::json{
        {"id", c.grasp.id},           {"pose", std::vector<double>(pose.data(), pose.data() + 7)},
        {"width", c.grasp.width},     {"confidence", c.confidence.confidence},
        {"passes_delta", c.accepted}, {"ground_truth_success", d.Succeeded(c)}};
  };
  nlohmann::json j;
  j["task"] = d.task;
  j["object"] = d.object;
  j["mode"] = d.search == TransferSearch::kExhaustive ? "exhaustive" : "one_shot";
  j["delta"] = d.delta;
  j["candidates"] = d.num_candidates;
  j["in_region"] = d.ordered.size();
  j["rollouts"] = d.num_rollouts();
  j["algorithm1_rollouts"] = d.result.num_rollouts;
  j["baseline"] = d.baseline ? nlohmann::json(d.baseline->id) : nlohmann::json(nullptr);
  j["grasp"] = d.result.found ? grasp_json(d.result.choice()) : nlohmann::json(nullptr);
  if (d.search != TransferSearch::kOneShotOnly)
    j["argmax"] = d.argmax.found ? grasp_json(d.argmax.choice()) : nlohmann::json(nullptr);
  if (d.search != TransferSearch::kExhaustive) {
    j["tried"] = nlohmann::json::array();
    for (const auto& c : d.result.evaluated) j["tried"].push_back(grasp_json(c));
  }
  return j.dump(1) + "\n";
}

}  // namespace sagat::assessment
