#pragma once
/// @file
/// Building one task's library entry from labelled replays of the policy on the training object
/// (the paper's 9 replays from different grasps): A, R and δ.
///
///  - A = the outcomes of the successful replays, in input order.
///  - Each replay's confidence is leave-one-out: C of replay i against A without replay i's
///    own outcome (against itself D = 0 and C would be 1 / D_min). A success that is the only
///    one has no reference and gets C = 0.
///  - R = every replay's grasp relative to the training region, X_RG = X_OR⁻¹ X_OG, with that
///    confidence and its label, ranked by RankExperiences (successful first, then C).
///  - δ = FitThreshold(confidences, labels): it needs at least one success and one failure.
///
/// A `sagat learn` is then: fit π, run K rollouts with the camera, label them by the task's
/// ground truth, CalcOutcome each, BuildTaskAffordance, put the entry in a Library and
/// SaveLibrary.
///
/// Thread-safety: a free function on values; safe from any thread.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "assessment/library.h"
#include "scenarios/grasp.h"

namespace sagat::assessment {

/// One labelled replay. Value type.
struct LabelledReplay {
  scenarios::GraspCandidate grasp;  ///< X_OG on the training object
  uint64_t seed = 0;
  Outcome outcome;                  ///< made with the entry's outcome parameters
  bool success = false;             ///< the task's ground truth
  std::string status = "ok";        ///< the rollout's status name
};

/// What BuildTaskAffordance needs besides the replays. Value type.
struct LearningInputs {
  LearningInputs(std::string task_name, dmp::DmpPolicy task_policy)
      : task(std::move(task_name)), policy(std::move(task_policy)) {}

  std::string task;
  dmp::DmpPolicy policy;
  OutcomeParams outcome_params;
  ConfidenceOptions confidence_options;
  ThresholdOptions threshold_options;
  GraspRegion training_region;
  rendering::Camera camera;
  ObjectReference training_object;
  Provenance provenance;  ///< its seeds are filled from the replays if empty
};

/// Leave-one-out confidences of the replays (see the file comment), in input order.
/// @throws InputError as CalcConfidence.
std::vector<Confidence> CalcLeaveOneOutConfidences(const std::vector<LabelledReplay>& replays,
                                                   const ConfidenceOptions& options);

/// The entry for `inputs.task` (see the file comment).
/// @throws InputError if the task name is empty, the parameters or the region are invalid, an
///   outcome does not match the outcome parameters, there is no success or no failure among
///   the replays (δ cannot be fitted), or grasp ids repeat.
TaskAffordance BuildTaskAffordance(const LearningInputs& inputs,
                                   const std::vector<LabelledReplay>& replays);

}  // namespace sagat::assessment
