#pragma once
/// @file
/// Runs an experiment: per object and task, the two arms of the paper's Table I from one
/// candidate set, each judged in perturbed trials.
///
/// Per object o and task τ (a "cell"):
///  1. Candidates: the antipodal sampler (seed = the config's) until `candidates_in_region`
///     lie in G* (or `max_sample` were drawn); the first ones in G*, in sampler order, are the
///     candidate set.
///  2. Selection: every candidate is forward simulated once with the camera and scored
///     against the library (assessment::ScoreCandidates: one scene, settled from the seed, for the
///     cell). This one pass gives the rejection rate (C ≤ δ), the ROC data (C against the ground
///     truth of that rollout), the one-shot cost (Algorithm 1, assessment::RunOneShotTransfer,
///     replayed on these rollouts: its callback returns the stored outcome, which is what
///     simulating again with the same seed would give), the random-order cost (seeded permutations)
///     and the exhaustive cost (all of them).
///  3. The picks. Stand-alone: the highest detector score (scenarios::FindBaseline). +sagat:
///     the grasp Algorithm 1 returns (the paper: the first above δ in the one-shot order); when
///     no candidate passes δ, the highest-confidence candidate (ties: the earlier in the
///     one-shot order), flagged as a fallback. +sagat arg max: the arg max of C over every
///     candidate of the cell (assessment::SelectArgMax, ties: the earlier in the one-shot
///     order), δ or not; it spends every rollout to take the best.
///  4. Judging: each pick runs in `trials` perturbed trials, without the camera, judged by the
///     task's ground truth. Trial k of a cell has the same perturbation for both arms (paired):
///     gripper friction μ, fill (× the nominal particle count), the trial seed (its own
///     scene: the particles' spawn jitter), a grasp pose error (a translation and a rotation in the
///     grasp frame) and, for tasks with a target, the target moved on the table. Trial seeds are
///     derived from the config seed, the object, the task and k, and never equal the pick's
///     selection seed.
///  5. Infeasible cells: when neither a selection rollout nor any trial of any arm succeeds, the
///     cell is flagged `infeasible`; Table I's rates leave it out (the report lists it).
///  6. The hand-frame arm: the stand-alone pick executed with the hand-frame policy (the task's
///     demonstration fitted as the taught hand path, TaskPolicySpec::frame kHand), in the same
///     trials; its trials are never shared with an object-centric arm.
///
/// Particles: the nominal count of an object is the fill every command uses
/// (scenarios::ChooseFill: the task's fill of the training object carried over by capacity, or
/// by depth for a shake), times the config's particle_scale; at least 4 (or the fill, if
/// smaller) and at most the capacity.
///
/// Deterministic: the same configuration gives bit-identical results (timing aside) for any
/// thread count.

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/assessment/scoring.h"
#include "sagat/assessment/transfer.h"
#include "sagat/experiments/config.h"

namespace sagat::experiments {

/// The perturbation of one trial. Value type.
struct TrialParams {
  int index = 0;
  uint64_t seed = 0;    ///< the trial's scene seed (the particles' spawn jitter)
  double friction = 0;  ///< μ between the pads and the object
  double fill = 1;      ///< factor on the nominal particle count
  int particles = 0;    ///< particles spawned
  Eigen::Vector3d position_offset = Eigen::Vector3d::Zero();  ///< m, in the grasp frame E
  Eigen::Vector3d rotation_offset = Eigen::Vector3d::Zero();  ///< rad, axis × angle in E
  bool moves_target = false;                                  ///< the task has a target
  Eigen::Vector2d target_offset = Eigen::Vector2d::Zero();    ///< m, in the world's x, y
};

/// One perturbed trial of a pick. Value type.
struct TrialResult {
  TrialParams params;
  /// the rollout's status (kInvalidInput with the InputError as its reason if it could not run)
  scenarios::RolloutStatus status = scenarios::RolloutStatus::kOk;
  bool success = false;
  std::vector<std::string> failed;                   ///< names of the failed ground-truth criteria
  std::vector<std::string> reasons;                  ///< their texts
  double in_target = 0, in_source = 0, spilled = 0;  ///< final fractions of the particles
};

/// One arm of a cell. Value type.
struct ArmResult {
  std::string arm;     ///< "stand_alone", "sagat", "sagat_argmax", "oracle" or "stand_alone_hand"
  int candidate = -1;  ///< index into CellResult::candidates; −1: no pick (no trials)
  std::string grasp_id;
  double confidence = 0;           ///< C of its selection rollout
  bool accepted = false;           ///< C > δ
  bool selection_success = false;  ///< the ground truth of its selection rollout
  bool fallback = false;           ///< +sagat only: no candidate passed δ
  double d_h = 0;                  ///< m, grasp centre to the action region's centre (object frame)
  std::vector<TrialResult> trials;
  std::string contact_sheet;  ///< file name in the pictures folder ("" none)

  int successes() const;
};

/// The arms of a cell, in CellResult::arm's order.
inline constexpr int kNumArms = 5;
/// The arm that executes the hand-frame policy (TaskPolicySpec::frame kHand); the others run
/// the library's object-centric one.
inline constexpr int kHandFrameArm = 4;

/// One object, task and scene seed (a replicate). Value type.
struct CellResult {
  std::string object, object_file, task;
  uint64_t seed = 1;      ///< the cell's scene seed (sampler, selection, trial draws)
  size_t seed_index = 0;  ///< in the configuration's seeds
  size_t object_index = 0, task_index = 0;  ///< in the configuration's lists
  int capacity = 0;         ///< particles the object's cavity holds on the spawn lattice
  int particles = 0;        ///< nominal particles of its rollouts
  int sampled = 0;          ///< candidates drawn by the sampler
  int in_region_found = 0;  ///< of them in G*
  double delta = 0;
  std::vector<assessment::CandidateEvaluation> candidates;  ///< the set, scored, sampler order
  std::vector<int> one_shot_order;  ///< indices into candidates, best prospect first
  bool one_shot_found = false;
  int one_shot_rollouts = 0;            ///< Algorithm 1's rollouts (all when none passes)
  bool one_shot_first_success = false;  ///< its choice succeeded in its selection rollout
  std::vector<int>
      random_order_rollouts;  ///< rollouts to acceptance per permutation (all when none)
  int exhaustive_rollouts = 0;
  int rejected = 0;             ///< candidates with C ≤ δ
  int selection_successes = 0;  ///< candidates whose selection rollout succeeded
  ArmResult stand_alone, sagat;
  ArmResult sagat_argmax;  ///< the arg-max variant (its trials shared with an arm of the same pick)
  /// The upper bound from this candidate set: the best detector score among the candidates
  /// whose selection rollout succeeded (candidate −1 when none did).
  ArmResult oracle;
  /// The stand-alone pick executed with the hand-frame policy (the taught hand path from the
  /// candidate's grasp, as before the policy became object-centric), in the same trials: what
  /// the object-centric policy adds. Not counted in `infeasible`.
  ArmResult stand_alone_hand;
  /// The expected success of a uniformly random G* candidate: the fraction of the selection
  /// rollouts that succeeded (no extra rollouts).
  double random_in_region = 0;
  bool same_pick = false;  ///< stand-alone and +sagat chose the same candidate
  /// ROC AUC of C against the selection rollouts' ground truth within this cell; −1 with one
  /// class only.
  double auc = -1;
  /// No grasp we tried can do the task here: no candidate's selection rollout and no trial of
  /// any arm succeeded. Reported apart and left out of the task's rates, so that an object no
  /// grasp can serve counts against neither arm.
  bool infeasible = false;

  /// Arm a: 0 stand-alone, 1 +sagat, 2 +sagat arg max, 3 oracle, 4 stand-alone with the
  /// hand-frame policy.
  ArmResult& arm(int a) {
    return a == 0   ? stand_alone
           : a == 1 ? sagat
           : a == 2 ? sagat_argmax
           : a == 3 ? oracle
                    : stand_alone_hand;
  }
  const ArmResult& arm(int a) const { return const_cast<CellResult*>(this)->arm(a); }
  /// A selector can matter here: some selection rollouts succeeded and some failed.
  bool choice_exists() const {
    return selection_successes > 0 && selection_successes < static_cast<int>(candidates.size());
  }
};

/// Per task, the training object's reference for d_h. Value type.
struct DemoSpatial {
  std::string task;
  std::vector<double> d_h;  ///< m, one per successful library replay (A)
  double mean = 0;
};

/// An object and task that could not be evaluated. Value type.
struct SkippedCell {
  std::string object, task, reason;
  uint64_t seed = 1;  ///< the replicate it was found in
};

/// What RunExperiment did, besides the results. Not reproducible (wall-clock).
struct ExperimentTiming {
  double sampling = 0, selection = 0, trials = 0, pictures = 0, total = 0;  ///< s
  int threads = 0;
  int rollouts = 0;        ///< forward simulations run
  int resumed_trials = 0;  ///< trials read from the journal instead of run
};

/// Everything an experiment produced. Value type.
struct ExperimentResult {
  ExperimentConfig config;
  std::vector<CellResult> cells;     ///< seeds × objects × tasks, in the config's order
  std::vector<SkippedCell> skipped;  ///< per seed, the cells without a grasp region or a candidate
                                     ///< in G* (not in `cells`)
  std::vector<DemoSpatial> demo_spatial;
  ExperimentTiming timing;
};

/// Options of RunExperiment. Defaults inline.
struct RunOptions {
  int threads = 0;                ///< 0: the CPUs this process may use (batch::AvailableCpus)
  std::FILE* progress = nullptr;  ///< Nullable: where the progress display goes
  std::string pictures_dir;       ///< contact sheets go here when the config asks ("" none)
  /// Every finished trial is appended here (batch results format, a checksum per line, the
  /// inputs' hash in the header), so that a killed run can resume ("" none).
  std::string journal;
  /// Reuse the journal's trials instead of running them again (the selection rollouts, a third
  /// of the work, are run again: they are deterministic). A journal written for other inputs
  /// is an InputError; without `resume` an existing journal is started afresh.
  bool resume = false;
};

/// The hash a trial journal is tied to: the configuration, the library, the objects' and the
/// tasks' files and sagat's version.
/// @throws InputError if one of the files cannot be read.
std::string CalcExperimentInputHash(const ExperimentConfig& config);

/// Runs the experiment (see the file comment).
/// An object and task without any sampled candidate in G* is skipped (listed in `skipped`).
/// @throws InputError for inputs that cannot be used (an object without a cavity, a task
///   missing from the library).
ExperimentResult RunExperiment(const ExperimentConfig& config, const RunOptions& options);

/// The perturbation of trial k of a cell (see the file comment).
TrialParams DrawTrialParams(const ExperimentConfig& config, uint64_t seed,
                            const std::string& object, const std::string& task, int k,
                            int nominal_particles, int capacity, bool has_target);

}  // namespace sagat::experiments
