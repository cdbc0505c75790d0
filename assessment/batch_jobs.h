#pragma once
/// @file
/// Batch scoring: a jobs file names objects, tasks, libraries, candidates and seeds; every
/// candidate of every job becomes one work item, forward simulated and judged on the thread or
/// MPI pool of batch/, and recorded as one line of a results file (batch/results_file.h).
///
/// Jobs file: JSON Lines, one job per line ('#' lines and blank lines are skipped):
///
///     {"id": "travel-pour", "object": "travel_mug", "task": "pour",
///      "library": "../libraries/blue_mug.json",
///      "candidates": {"sample": 200, "seed": 7},            (or {"file": F, "format": "gpd"})
///      "seed": 1, "particles": 300, "faults": {"s0003-0-0": "unstable"}}
///
/// A detector's file takes its conventions as `sagat candidates` does: {"file": F, "format":
/// "contact_graspnet_npz", "tool_offset": 0.1034, "detector_frame": [x, y, z, qx, qy, qz, qw],
/// "closing_axis": "y"}. "seeds": [1, 2, 3] instead of "seed" makes one job per seed, named
/// "<id>-s<seed>" (a seed listed twice is refused).
///
/// Relative paths are relative to the jobs file's folder; "object" and "task" may also be names
/// from the catalogue. "seed" names the job's scene (the liquid settled once, shared by
/// every candidate of the job),
/// "particles" overrides the task's liquid count, "faults" injects failures by candidate id
/// ("unstable", "integrator", "timeout", "exception"; for testing fault isolation).
///
/// A result's id is "<job id>/<candidate id>". Every result depends on its item only, so the
/// results do not depend on the thread count, the ranks, the schedule or the shard.

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "sagat/assessment/library.h"
#include "sagat/batch/pool.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/rollout.h"
#include "sagat/scenarios/task.h"

namespace sagat::assessment {

/// Where a job's candidates come from.
struct CandidateSource {
  std::string file;  ///< a candidates file; "" to sample
  scenarios::CandidateFormat format = scenarios::CandidateFormat::kSagat;
  scenarios::DetectorImport import;  ///< a detector file's conventions
  int sample = 0;                    ///< how many to sample (when file is "")
  uint64_t sample_seed = 1;          ///< the sampler's seed
};

/// One line of a jobs file, with its paths resolved. Value type.
struct BatchJob {
  std::string id;
  int line = 0;         ///< in the jobs file
  std::string object;   ///< object file
  std::string task;     ///< task file, or a task name the catalogue resolves
  std::string library;  ///< library file
  CandidateSource candidates;
  uint64_t seed = 1;
  int particles = -1;  ///< the task's liquid particle count when ≥ 0
  std::map<std::string, scenarios::InjectedFault> faults;  ///< by candidate id
  std::string text;  ///< the jobs file's line it came from, as written
};

/// The catalogue folders that object and task names are looked up in.
struct CatalogueDirs {
  std::string objects;
  std::string tasks;
};

/// Reads a jobs file. @throws InputError naming the file, "line N: field" and the value, for
/// malformed JSON, a missing or unknown field, a duplicate job id, a missing file.
std::vector<BatchJob> ReadJobs(const std::string& path, const CatalogueDirs& catalogue);

/// Everything a batch needs, loaded once and shared read-only by every worker.
struct BatchPlan {
  struct Job {
    BatchJob spec;
    std::shared_ptr<const scenarios::ObjectModel> object;
    scenarios::TaskSpec task;
    std::shared_ptr<const Library> library;
    const TaskAffordance* entry = nullptr;  ///< library->task(task.name)
    std::vector<scenarios::GraspCandidate> candidates;
    std::vector<scenarios::RejectedCandidate> rejected;  ///< malformed entries of its file
    /// SHA-256 (16 hex digits) over its id, its line and every file it names: each of its
    /// results carries it as "job_hash", so a resume with changed inputs re-runs only the
    /// results of the jobs that changed.
    std::string input_hash;
  };
  /// One candidate of one job (read or rejected).
  struct Item {
    size_t job = 0;
    bool rejected = false;
    size_t index = 0;  ///< into the job's candidates or rejected
    std::string id;    ///< "<job id>/<candidate id>"
  };
  std::vector<Job> jobs;
  std::vector<Item> items;  ///< sorted by id
  /// SHA-256 over the jobs file and every file its jobs name (object, mesh, task,
  /// library, candidates): a batch resumes only into results of the same inputs.
  std::string input_hash;
};

/// Loads every job. @throws InputError naming the jobs file, the job and the cause; a
/// malformed candidate entry is not an error (it becomes a rejected item).
BatchPlan PlanBatch(const std::string& jobs_path, const std::vector<BatchJob>& jobs);

struct BatchOptions {
  double timeout_s = 0;  ///< per rollout, wall clock; 0: none
};

/// Workers for the pool: each owns a CameraView (so it must be created in the thread that
/// uses it) and evaluates plan.items[item.index]. A result is the candidate's evaluation
/// (EvaluationToJson without timing) with "id", "job", "job_hash" and "candidate"; rejected
/// candidates (invalid_candidate), failed rollouts and runtime errors (error) are results with
/// their status and message, and a result is failed when scenarios::IsFailure(status).
batch::WorkerFactory MakeBatchWorkerFactory(const BatchPlan& plan, const BatchOptions& options);

/// The work items of shard `shard` of `num_shards` (item k when k mod num_shards == shard),
/// without those already in `done`. Their index points into plan.items.
std::vector<batch::WorkItem> SelectWork(const BatchPlan& plan, int shard, int num_shards,
                                        const std::set<std::string>& done);

}  // namespace sagat::assessment
