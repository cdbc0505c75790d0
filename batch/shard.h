#pragma once
/// @file
/// Shards of a batch and resuming its results: which part of the work this process runs (from
/// `--shard i/n` or a job array's variables: Slurm, SGE, LSF, PBS, Kubernetes), where its
/// results go, and what an existing
/// results file already holds. No domain types: the work items and the inputs' hash come from
/// the caller.
///
/// Thread-safety: free functions; FindShard reads the environment.

#include <cstddef>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sagat/batch/pool.h"
#include "sagat/batch/results_file.h"

namespace sagat::batch {

/// Shard `index` of `count` (0 ≤ index < count). Value type.
struct Shard {
  int index = 0, count = 1;
  /// "--shard", the variables it came from ("SLURM_ARRAY_TASK_ID/COUNT", "SGE_TASK_ID",
  /// "JOB_COMPLETION_INDEX of --shards", ...) or "" (unsharded)
  std::string origin;
};

/// "i/n", e.g. "2/8". @throws InputError naming `what` unless 0 ≤ i < n with whole numbers.
Shard ParseShard(const std::string& text, const std::string& what = "--shard");

/// The shard this process runs: `option` if given ("i/n"); else the array index of the job
/// scheduler that started it; else the whole batch (0/1). The schedulers' variables:
///   Slurm       SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN (0 if unset) of
///               SLURM_ARRAY_TASK_COUNT (without a count, and no `shards`, the whole batch);
///   SGE         (SGE_TASK_ID − SGE_TASK_FIRST) / SGE_TASK_STEPSIZE (1-based: FIRST and
///               STEPSIZE default to 1; "undefined", outside an array, is unset) of
///               (SGE_TASK_LAST − SGE_TASK_FIRST) / SGE_TASK_STEPSIZE + 1;
///   LSF         LSB_JOBINDEX − 1 (1-based; 0, outside an array, is unset);
///   PBS Pro     PBS_ARRAY_INDEX, Torque PBS_ARRAYID (0-based: submit with -J 0-(n-1), -t);
///   Kubernetes  JOB_COMPLETION_INDEX (0-based, an Indexed Job).
/// The count is `shards` (--shards) if > 0, else SAGAT_SHARDS when set, else the scheduler's;
/// given by both, they must agree. LSF, PBS and Kubernetes give none, so one must be given.
/// Every value must be whole decimal digits (no sign, no spaces).
/// @throws InputError naming the option or the variable and its value if a value is not a
///   whole number, the index is not below the count, no count is known, two schedulers' indices
///   are set, `option` and `shards` are both given, or `shards` is given without an index.
Shard FindShard(const std::string& option, const EnvironmentReader& getenv = nullptr,
                int shards = 0);

/// The results file of a shard: `results.jsonl` → `results.shard-2-of-8.jsonl` (unchanged when
/// unsharded).
std::string ShardPath(const std::string& out, const Shard& shard);

/// What an existing results file means for a run that wants to write it. Value type.
struct ResumeState {
  ResultsContent existing;      ///< what the file holds (exists = false if there is none)
  std::vector<WorkItem> todo;   ///< the items of `work` not in it (or to run again), in order
  size_t already = 0;           ///< items of `work` it holds and keeps
  size_t again = 0;             ///< items of `work` it holds but that `run_again` sends back
  bool inputs_changed = false;  ///< its input hash differs (allowed by allow_changed_inputs)
};

/// Says whether an existing result line must be run again (e.g. it timed out, or its job's
/// inputs changed); nullptr: none.
using RunAgainPredicate = std::function<bool(const std::string& line, bool inputs_changed)>;

/// Reads `out` and splits `work` into done and to do; a held result for which `run_again`
/// is true goes back into to do (its new line replaces it when the file is sorted).
/// @throws InputError naming `out` if it exists and `resume` is false, or if its input hash
///   differs from `input_hash` and `allow_changed_inputs` is false.
ResumeState PrepareResume(const std::string& out, const std::string& input_hash,
                          const std::vector<WorkItem>& work, bool resume, bool allow_changed_inputs,
                          const RunAgainPredicate& run_again = nullptr);

namespace internal {
/// A whole number written in 1 to 9 decimal digits and nothing else; nullopt otherwise.
std::optional<long> ParseWholeNumber(const std::string& text);
}  // namespace internal

}  // namespace sagat::batch
