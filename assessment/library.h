#pragma once
/// @file
/// The task-affordance library L = {τ → {π, A, R, δ, …}} (paper eqs. 1 and 5) and its file.
///
/// File format (JSON, one object):
///
///     {"format": "sagat.library/1",
///      "checksum": "sha256:<64 lowercase hex digits>",
///      "content": {"tasks": {"<task>": {
///         "task": "<task>",
///         "policy": {…the DMP policy file's object, dmp/policy_io.h…},
///         "outcome": {"kind", "time_bins", "occupancy_rows", "occupancy_columns", "u_bins",
///                     "v_bins", "orientation_bins", "area_bins", "max_area_fraction",
///                     "epsilon", "reference", "position_unit", "orientation_measure",
///                     "position_bandwidth", "position_range",
///                     "hand_bandwidth", "hand_range", "area_bandwidth", "area_range",
///                     "orientation_bandwidth", "liquid_bandwidth"},
///         "confidence": {"divergence": "discrete" | "knn", "knn_k", "knn_min_distance",
///                        "min_divergence", "reference_divergence"},
///         "successes": [{"grasp_id", "seed", "distribution": [n], "state_dimension",
///                        "states": [frames · d, row-major]}],           // A
///         "ranked_grasps": [{"id", "position", "rotation", "confidence",
///                            "success"}],                               // R, best first
///         "training_region": {"position", "rotation", "half_size"},     // G* of the training
///         "threshold": {"delta", "intercept", "slope", "log_c_mean", "log_c_scale", "l2",
///                       "youden_threshold", "youden_j", "auc", "auc_low", "auc_high",
///                       "num_success",
///                       "num_failure", "iterations"},                   // δ
///         "camera": {"width", "height", "fx", "fy", "cx", "cy", "near", "far",
///                    "position", "rotation"},                          // X_WC, optical frame
///         "training_object": {"name", "file"},
///         "replays": [{"grasp_id", "seed", "success", "confidence", "status"}],
///         "provenance": {"demo_file", "demo_checksum", "seeds": [...], "generator",
///                        "notes"}}}}}
///
/// Fields added after the first libraries (the task features' outcome fields,
/// "reference_divergence", "auc_low"/"auc_high") are optional on reading, with their defaults
/// (the AUC interval then collapses to the AUC).
///
/// Poses are "position" [x, y, z] (m) and "rotation", the 3 × 3 rotation matrix row-major: the
/// matrix rather than a quaternion because a quaternion does not convert back to the same
/// matrix bit for bit (the policy keeps its own quaternions, dmp/policy_io.h). Numbers are
/// written by nlohmann::json in the shortest form that reads back to the same double, so a
/// loaded library is bit-identical to the saved one; seeds are unsigned 64-bit integers. There
/// is no date in the file: the same inputs give the same bytes.
///
/// The checksum is SHA-256 of the canonical serialisation of "content": nlohmann::json's
/// compact dump (keys sorted, no spaces, shortest round-trip numbers). Load parses the file,
/// re-serialises "content" canonically and compares: any change of a value (not of spacing or
/// of the spelling of one number) is refused.
///
/// Thread-safety: value types and free functions; a Library may be read from many threads.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sagat/assessment/divergence.h"
#include "sagat/assessment/one_shot.h"
#include "sagat/assessment/outcome.h"
#include "sagat/assessment/threshold.h"
#include "sagat/dmp/dmp_policy.h"
#include "sagat/rendering/camera.h"
#include "sagat/scenarios/rollout.h"

namespace sagat::assessment {

/// The format tag this build writes and reads.
inline constexpr const char* kLibraryFormat = "sagat.library/1";

/// A successful outcome α ∈ A and where it came from. Value type.
struct StoredOutcome {
  std::string grasp_id;
  uint64_t seed = 0;
  Outcome outcome;
};

/// One labelled replay of the policy on the training object (training data of δ). Value type.
struct ReplaySummary {
  std::string grasp_id;
  uint64_t seed = 0;
  bool success = false;
  double confidence = 0;  ///< leave-one-out C (learning.h)
  scenarios::RolloutStatus status = scenarios::RolloutStatus::kOk;  ///< the rollout's
};

/// The object the library was learnt on. Value type.
struct ObjectReference {
  std::string name;
  std::string file;
};

/// Where a task's entry came from (no dates: reproducible). Value type.
struct Provenance {
  std::string demo_file;
  std::string demo_checksum;
  std::vector<uint64_t> seeds;
  std::string generator;  ///< e.g. "sagat <kVersion> learn" (common/version.h)
  std::string notes;
};

/// One task's entry of the library. Value type.
struct TaskAffordance {
  std::string task;                      ///< the task's name, e.g. "pour"
  std::optional<dmp::DmpPolicy> policy;  ///< π; required in a saved library
  OutcomeParams outcome_params;          ///< how rollouts become outcomes
  ConfidenceOptions confidence_options;
  std::vector<StoredOutcome> successes;         ///< A
  std::vector<ExperiencedGrasp> ranked_grasps;  ///< R, best first (RankExperiences)
  scenarios::OrientedBox training_region;       ///< G* on the training object
  ConfidenceThreshold threshold;                ///< δ and its classifier
  rendering::Camera camera;                     ///< the camera the outcomes were seen with
  ObjectReference training_object;
  std::vector<ReplaySummary> replays;
  Provenance provenance;

  /// The outcomes of A, in order.
  std::vector<Outcome> outcomes() const;
};

/// Exact equality of every field (the policy by its spec).
bool operator==(const TaskAffordance& a, const TaskAffordance& b);

/// The library: task name → entry. Value type.
struct Library {
  std::map<std::string, TaskAffordance> tasks;
  std::string file;  ///< where it was read from ("" if built in code); not saved

  /// The entry of `task`.
  /// @throws InputError naming the file and the tasks it has, if there is none.
  const TaskAffordance& task(const std::string& task) const;
};

/// The library as JSON text (indented, newline-terminated), with its checksum.
/// @throws InputError if an entry cannot be saved: no policy, a key that differs from its
///   entry's name, a non-finite number, or outcomes that do not match the parameters.
std::string LibraryToJson(const Library& library);

/// Parses library JSON.
/// @param[in] file names the source in errors ("" for none).
/// @throws InputError naming the file and the field: malformed or truncated JSON, a wrong
///   format or version, a checksum mismatch, a missing or mistyped field, an invalid value.
Library LibraryFromJson(const std::string& text, const std::string& file = "");

/// Writes the library atomically (complete or absent). @throws InputError if it cannot.
void SaveLibrary(const std::string& path, const Library& library);

/// Reads a library file (Library::file is set to `path`).
/// @throws InputError as LibraryFromJson, or if the file cannot be read.
Library LoadLibrary(const std::string& path);

/// A library by file, or by the name of a shipped one (scenarios::ScenariosDir()/libraries/
/// <name>.json, e.g. "blue_mug").
/// @throws InputError as LoadLibrary, or naming the name and the folder if neither exists.
Library LoadCatalogueLibrary(const std::string& name_or_path);

}  // namespace sagat::assessment
