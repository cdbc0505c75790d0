#include "sagat/assessment/learning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "sagat/common/error.h"
#include "sagat/common/statistics.h"

namespace sagat::assessment {

std::vector<Confidence> CalcLeaveOneOutConfidences(const std::vector<LabelledReplay>& replays,
                                                   const ConfidenceOptions& options,
                                                   const std::vector<bool>* in_a) {
  SAGAT_THROW_UNLESS(in_a == nullptr || in_a->size() == replays.size(), in_a->size());
  std::vector<Confidence> out;
  out.reserve(replays.size());
  for (size_t i = 0; i < replays.size(); ++i) {
    // A without replay i
    std::vector<Outcome> others;
    for (size_t j = 0; j < replays.size(); ++j) {
      const bool member = in_a ? (*in_a)[j] : replays[j].success;
      if (j != i && member) others.push_back(replays[j].outcome);
    }
    out.push_back(CalcConfidence(others, replays[i].outcome, options));
  }
  return out;
}

double CalcReferenceDivergence(const std::vector<LabelledReplay>& replays,
                               const ConfidenceOptions& options, const std::vector<bool>* in_a) {
  const std::vector<Confidence> loo = CalcLeaveOneOutConfidences(replays, options, in_a);
  std::vector<double> d;
  for (size_t i = 0; i < replays.size(); ++i) {
    if (!replays[i].success || loo[i].best < 0) continue;
    const double best = loo[i].kl[static_cast<size_t>(loo[i].best)];
    if (std::isfinite(best)) d.push_back(std::max(best, 0.0));
  }
  if (d.size() < 2) return 1.0;
  const double median = Median(std::move(d));
  return median > 0 ? median : 1.0;
}

std::vector<double> CalcSpreadWeights(const OutcomeParams& params,
                                      const std::vector<LabelledReplay>& replays) {
  if (params.kind != OutcomeKind::kTaskFeatures || !params.feature_weights.empty())
    ThrowInputError("", "outcome", "spread weights need task features made with equal weights");
  std::vector<const Outcome*> successes;
  for (const LabelledReplay& r : replays) {
    if (!r.success) continue;
    if (r.outcome.distribution.size() != params.num_bins())
      ThrowInputError("", "replays",
                      "the success '" + r.grasp.id + "' has no outcome of these parameters");
    successes.push_back(&r.outcome);
  }
  if (successes.size() < 2) return {};
  // each success's divergence from its nearest other success, by feature
  const int features = params.num_task_features();
  std::vector<std::vector<double>> parts(features);
  for (size_t i = 0; i < successes.size(); ++i) {
    size_t nearest = i;
    double smallest = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < successes.size(); ++j) {
      if (j == i) continue;
      const double d = CalcKlDivergence(successes[j]->distribution, successes[i]->distribution);
      if (d < smallest) smallest = d, nearest = j;
    }
    const std::vector<double> d =
        CalcDivergenceByFeature(params, *successes[nearest], *successes[i]);
    for (int f = 0; f < features; ++f) parts[f].push_back(std::max(d[f], 0.0));
  }
  std::vector<double> spread(features);
  double mean_spread = 0;
  for (int f = 0; f < features; ++f) {
    spread[f] = Median(std::move(parts[f]));
    mean_spread += spread[f] / features;
  }
  if (!(mean_spread > 0)) return {};
  std::vector<double> weights(features);
  double mean_weight = 0;
  for (int f = 0; f < features; ++f) {
    weights[f] = 1.0 / (spread[f] + mean_spread);
    mean_weight += weights[f] / features;
  }
  for (double& w : weights) w /= mean_weight;
  return weights;
}

TaskAffordance BuildTaskAffordance(const LearningInputs& inputs,
                                   const std::vector<LabelledReplay>& replays) {
  if (inputs.task.empty()) ThrowInputError("", "task", "the task has no name");
  inputs.outcome_params.Validate();
  inputs.confidence_options.Validate();
  std::string error;
  if (!inputs.training_region.IsValid(&error)) throw InputError("training region: " + error);
  // every outcome must come from the entry's parameters, and ids must be unique
  std::set<std::string> ids;
  for (const LabelledReplay& r : replays) {
    if (!ids.insert(r.grasp.id).second)
      ThrowInputError("", "replays", "the grasp id '" + r.grasp.id + "' repeats");
    if (!r.outcome.empty() && r.outcome.distribution.size() != inputs.outcome_params.num_bins()) {
      ThrowInputError("", "replays",
                      "the outcome of '" + r.grasp.id + "' has " +
                          std::to_string(r.outcome.distribution.size()) +
                          " bins, the parameters give " +
                          std::to_string(inputs.outcome_params.num_bins()));
    }
    if (r.success && r.outcome.empty())
      ThrowInputError("", "replays", "the successful replay '" + r.grasp.id + "' has no outcome");
  }

  TaskAffordance e;
  e.task = inputs.task;
  e.policy = inputs.policy;
  e.outcome_params = inputs.outcome_params;
  e.confidence_options = inputs.confidence_options;

  e.training_region = inputs.training_region;
  e.camera = inputs.camera;
  e.training_object = inputs.training_object;
  e.provenance = inputs.provenance;
  // A: every success, or max_outcomes of them evenly spaced; states only for the k-NN
  std::vector<size_t> success_index;
  for (size_t i = 0; i < replays.size(); ++i) {
    if (replays[i].success) success_index.push_back(i);
  }
  const size_t keep = inputs.max_outcomes > 0
                          ? std::min(success_index.size(), static_cast<size_t>(inputs.max_outcomes))
                          : success_index.size();
  std::vector<bool> in_a(replays.size(), false);
  for (size_t k = 0; k < keep; ++k) in_a[success_index[k * success_index.size() / keep]] = true;
  std::vector<LabelledReplay> kept = replays;
  for (size_t i = 0; i < kept.size(); ++i) {
    if (e.confidence_options.divergence == DivergenceKind::kDiscrete)
      kept[i].outcome.states.resize(0, kept[i].outcome.states.cols());
    if (in_a[i]) e.successes.push_back({kept[i].grasp.id, kept[i].seed, kept[i].outcome});
  }
  // D_ref: the spread of the successes around A
  if (inputs.normalise_confidence) {
    ConfidenceOptions raw = inputs.confidence_options;
    raw.reference_divergence = 0;
    e.confidence_options.reference_divergence = CalcReferenceDivergence(replays, raw, &in_a);
  }
  // leave-one-out confidences, R and δ
  const std::vector<Confidence> loo =
      CalcLeaveOneOutConfidences(replays, e.confidence_options, &in_a);
  std::vector<double> confidences;
  std::vector<bool> labels;
  std::vector<ExperiencedGrasp> experiences;
  for (size_t i = 0; i < replays.size(); ++i) {
    const LabelledReplay& r = replays[i];
    confidences.push_back(loo[i].confidence);
    labels.push_back(r.success);
    experiences.push_back({r.grasp.id, CalcRegionTransform(inputs.training_region, r.grasp.X_OG),
                           loo[i].confidence, r.success});
    e.replays.push_back({r.grasp.id, r.seed, r.success, loo[i].confidence, r.status});
  }
  e.ranked_grasps = RankExperiences(std::move(experiences));
  // the classes δ is fitted on: successes, and failures that have an outcome to score
  const int successes = static_cast<int>(std::count(labels.begin(), labels.end(), true));
  const int failures =
      static_cast<int>(std::count_if(replays.begin(), replays.end(), [](const LabelledReplay& r) {
        return !r.success && !r.outcome.empty();
      }));
  // when too few failures have an outcome but enough failures exist (e.g. only unreachable
  // candidates fail), δ is fitted with the C = 0 failures too, and the entry says so
  const int all_failures = static_cast<int>(labels.size()) - successes;
  const bool only_empty_failures =
      failures < inputs.min_per_class && all_failures >= inputs.min_per_class;
  if (inputs.min_per_class > 1 && only_empty_failures) {
    if (!e.provenance.notes.empty()) e.provenance.notes += "; ";
    e.provenance.notes += "delta fitted with the failures without an outcome (" +
                          std::to_string(failures) + " of " + std::to_string(all_failures) +
                          " failures have one, fewer than " + std::to_string(inputs.min_per_class) +
                          ")" +
                          (failures == 0 ? ": it rejects only candidates without task frames" : "");
  }
  if (inputs.min_per_class > 1 && !only_empty_failures &&
      (successes < inputs.min_per_class || failures < inputs.min_per_class)) {
    ThrowInputError("", "replays",
                    "cannot fit δ: " + std::to_string(successes) + " successes and " +
                        std::to_string(failures) + " failures with an outcome, δ needs at least " +
                        std::to_string(inputs.min_per_class) + " of each");
  }
  try {
    e.threshold = FitThreshold(confidences, labels, inputs.threshold_options);
  } catch (const InputError& err) {
    ThrowInputError("", "replays",
                    std::string("cannot fit δ: ") + err.what() +
                        " (replay the policy from grasps that fail as well as grasps that "
                        "succeed)");
  }
  if (e.provenance.seeds.empty()) {
    for (const LabelledReplay& r : replays) e.provenance.seeds.push_back(r.seed);
  }
  return e;
}

}  // namespace sagat::assessment
