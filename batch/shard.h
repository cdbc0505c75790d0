#pragma once
/// @file
/// Shards of a batch and resuming its results: which part of the work this process runs (from
/// `--shard i/n` or a Slurm job array's variables), where its results go, and what an existing
/// results file already holds. No domain types: the work items and the inputs' hash come from
/// the caller.
///
/// Thread-safety: free functions; FindShard reads the environment.

#include <cstddef>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "batch/pool.h"
#include "batch/results_file.h"

namespace sagat::batch {

/// Shard `index` of `count` (0 ≤ index < count). Value type.
struct Shard {
  int index = 0, count = 1;
  std::string origin;  ///< "--shard", "SLURM_ARRAY_TASK_ID/COUNT" or "" (unsharded)
};

/// "i/n", e.g. "2/8". @throws InputError naming `what` unless 0 ≤ i < n with whole numbers.
Shard ParseShard(const std::string& text, const std::string& what = "--shard");

/// Reads an environment variable; nullptr when unset (std::getenv by default).
using EnvironmentReader = std::function<const char*(const char*)>;

/// `option` if given ("i/n"); else a Slurm job array's SLURM_ARRAY_TASK_ID (minus
/// SLURM_ARRAY_TASK_MIN, 0 if unset) of SLURM_ARRAY_TASK_COUNT; else the whole batch (0/1).
/// @throws InputError naming the option or the variables if they are not whole numbers or out
///   of range.
Shard FindShard(const std::string& option, const EnvironmentReader& getenv = nullptr);

/// The results file of a shard: `results.jsonl` → `results.shard-2-of-8.jsonl` (unchanged when
/// unsharded).
std::string ShardPath(const std::string& out, const Shard& shard);

/// What an existing results file means for a run that wants to write it. Value type.
struct ResumeState {
  ResultsContent existing;     ///< what the file holds (exists = false if there is none)
  std::vector<WorkItem> todo;  ///< the items of `work` not in it, in order
  size_t already = 0;          ///< items of `work` it holds
};

/// Reads `out` and splits `work` into done and to do.
/// @throws InputError naming `out` if it exists and `resume` is false, or if its input hash
///   differs from `input_hash` and `allow_changed_inputs` is false.
ResumeState PrepareResume(const std::string& out, const std::string& input_hash,
                          const std::vector<WorkItem>& work, bool resume,
                          bool allow_changed_inputs);

}  // namespace sagat::batch
