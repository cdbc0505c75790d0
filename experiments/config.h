#pragma once
/// @file
/// The configuration of an experiment (`sagat experiment --config FILE`): which library, which
/// objects and tasks, how many candidates and perturbed trials, and the perturbation ranges.
///
/// File format (YAML; unknown keys are refused; errors name the file, the field and the value):
///
///     name: paper
///     library: ../libraries/blue_mug.json   # relative to this file
///     objects: novel            # every catalogue object but the library's training object,
///                               # or a list of names / files
///     tasks: [pour, shake, handover]
///     seed: 1                   # or seeds: [1, 2, 3, 4, 5], or replicates: 5 (seeds 1…5):
///                               # each object × task is run from every seed (replicates)
///     candidates: {in_region: 20, max_sample: 800}
///     trials: 20                # perturbed trials per pick
///     random_orders: 200        # seeded permutations for the random-order cost
///     particle_scale: 1.0       # × each object's nominal particle count (quick runs: < 1)
///     pictures: true            # a contact sheet of each pick's selection rollout
///     perturbations:
///       friction: [0.6, 1.0]    # μ between pads and object, uniform
///       fill: [0.8, 1.0]        # × the nominal particle count, uniform
///       position_noise_mm: 3    # grasp centre moved uniformly in a ball of this radius
///       rotation_noise_deg: 3   # grasp turned by up to this about a uniform axis
///       target_offset_mm: 20    # pour target moved uniformly in a disc of this radius
///     objects_dir: ...          # optional, relative to this file (default: the catalogue)
///     tasks_dir: ...            # optional (default: the shipped tasks)
///
/// Thread-safety: value types and free functions.

#include <cstdint>
#include <string>
#include <vector>

namespace sagat::experiments {

/// A closed interval [lo, hi] a parameter is drawn from uniformly.
struct Range {
  double lo = 0, hi = 0;
};

/// How each perturbed trial differs from the selection rollout. Value type.
struct PerturbationRanges {
  Range friction{0.6, 1.0};           ///< μ between the pads and the object (nominal 0.8)
  Range fill{0.8, 1.0};               ///< factor on the nominal particle count
  double position_noise = 0.003;      ///< m, radius of the ball the grasp centre moves in
  double rotation_noise = 0.0523599;  ///< rad, largest turn of the grasp (3°)
  double target_offset = 0.02;        ///< m, radius of the disc the pour target moves in
};

/// The most perturbed trials per pick an experiment runs.
inline constexpr int kMaxTrials = 100000;

/// An experiment. Value type; paths are resolved when loaded.
struct ExperimentConfig {
  std::string file;  ///< where it was read from ("" if built in code)
  std::string name = "experiment";
  std::string library;  ///< the task-affordance library file
  /// Object names or files as written, "novel" expanded (sorted by file name).
  std::vector<std::string> objects;
  std::vector<std::string> object_files;  ///< resolved, one per object
  std::vector<std::string> tasks;         ///< task names or files as written
  std::string objects_dir, tasks_dir;     ///< the catalogue's folders used
  /// The scene seeds: each object × task is evaluated once per seed (a replicate: its own
  /// candidate sample, selection rollouts and trials). Non-empty, no repeats.
  std::vector<uint64_t> seeds = {1};
  int candidates_in_region =
      20;                ///< G* candidates per object and task (fewer if the sampler finds fewer)
  int max_sample = 800;  ///< the most candidates sampled to find them
  int trials = 20;       ///< perturbed trials per pick, ≤ kMaxTrials
  int random_orders = 200;      ///< seeded permutations for the random-order cost
  double particle_scale = 1.0;  ///< × the nominal particle count, in (0, 1]
  bool pictures = true;
  PerturbationRanges perturbations;
  bool quick = false;  ///< shrunk by MakeQuick

  /// @return false with a message naming the first bad field. Nullable: error.
  bool IsValid(std::string* error) const;
};

/// @throws InputError naming the configuration's file and the field IsValid names.
void CheckExperimentConfig(const ExperimentConfig& config);

/// "seed 1" or "seeds 1, 2, 3": how outputs name the replicates.
std::string DescribeSeeds(const ExperimentConfig& config);

/// Reads a configuration file.
/// @param[in] scenarios_dir the shipped scenarios folder (default objects and tasks folders).
/// @throws InputError naming the file, the field and the value.
ExperimentConfig LoadExperimentConfig(const std::string& path, const std::string& scenarios_dir);

/// The `--quick` variant: the first two objects, the first task, the first seed, at most 6
/// candidates, 3 trials per pick, 50 random orders, and particles scaled by at most 0.5.
ExperimentConfig MakeQuick(ExperimentConfig config);

}  // namespace sagat::experiments
