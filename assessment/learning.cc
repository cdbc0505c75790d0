#include "assessment/learning.h"

#include <set>

#include "common/error.h"

namespace sagat::assessment {

std::vector<Confidence> CalcLeaveOneOutConfidences(const std::vector<LabelledReplay>& replays,
                                                   const ConfidenceOptions& options) {
  std::vector<Confidence> out;
  out.reserve(replays.size());
  for (size_t i = 0; i < replays.size(); ++i) {
    // A without replay i
    std::vector<Outcome> others;
    for (size_t j = 0; j < replays.size(); ++j) {
      if (j != i && replays[j].success) others.push_back(replays[j].outcome);
    }
    out.push_back(CalcConfidence(others, replays[i].outcome, options));
  }
  return out;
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
      ThrowInputError("", "replays", "the outcome of '" + r.grasp.id + "' has " +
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
  // A
  for (const LabelledReplay& r : replays) {
    if (r.success) e.successes.push_back({r.grasp.id, r.seed, r.outcome});
  }
  // leave-one-out confidences, R and δ
  const std::vector<Confidence> loo = CalcLeaveOneOutConfidences(replays, inputs.confidence_options);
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
