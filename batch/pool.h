#pragma once
/// @file
/// Runs independent work items on a pool of threads with a dynamic queue. Each thread owns one
/// Worker, created in that thread (an OSMesa context, for one, must never change threads).
/// Results reach the caller one at a time, in completion order; the caller makes the output
/// order-independent (the results file is sorted by id at the end).

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace sagat::batch {

/// One unit of work. `index` is its position in the input; `id` is stable across runs.
struct WorkItem {
  size_t index = 0;
  std::string id;
};

/// What a Worker made of an item: one JSON object as text (one line, no newline), and whether
/// it counts as a failure. Failures are results, recorded like any other.
struct ItemResult {
  std::string id;
  std::string json;
  bool failed = false;
};

/// Evaluates items; one instance per thread. Implementations must be deterministic per item:
/// the result may depend on the item only, never on the thread or the order.
class Worker {
 public:
  virtual ~Worker() = default;
  virtual ItemResult Evaluate(const WorkItem& item) = 0;
};
using WorkerFactory = std::function<std::unique_ptr<Worker>()>;

/// A result for an item whose evaluation threw: {"id", "status": "error", "message"} (the
/// name of scenarios::RolloutStatus::kError).
ItemResult MakeErrorResult(const WorkItem& item, const std::string& message);

/// What a pool does with an exception out of Worker::Evaluate. A std::logic_error (a broken
/// invariant) or anything that is not a std::runtime_error always propagates: it is never an
/// item's failure.
enum class WorkerErrors {
  /// A std::runtime_error becomes the item's MakeErrorResult() and the pool goes on (a batch
  /// that isolates a failing item).
  kRecord,
  /// The first exception stops the pool: no further item starts, and it is rethrown after the
  /// running items finished.
  kPropagate,
};

struct PoolSummary {
  int num_threads_given = 0;
  int num_threads_used = 0;
  size_t evaluated = 0;
  size_t failed = 0;
};

/// Reads an environment variable; nullptr when unset (std::getenv by default).
using EnvironmentReader = std::function<const char*(const char*)>;

/// The CPUs this process may use: the CPUs of its affinity mask (sched_getaffinity, which
/// taskset, cgroup cpusets and Slurm's binding restrict), or SLURM_CPUS_PER_TASK when that is
/// set and smaller; at least 1.
/// @throws InputError naming SLURM_CPUS_PER_TASK and its value if it is not a whole number ≥ 1.
int AvailableCpus(const EnvironmentReader& getenv = nullptr);

/// `requested` threads if > 0, else (0) AvailableCpus().
int ResolveThreads(int requested);

/// Evaluates every item on `num_threads` threads (0: the CPUs this process may use). An exception
/// thrown by a Worker is handled as `errors` says. `on_result` is called under a lock, so it may
/// write to one file. If it or a Worker's factory throws (a full disk), the pool stops taking new
/// items, delivers none of the others, and rethrows after joining; so does a propagated Worker
/// error.
PoolSummary RunThreadPool(const std::vector<WorkItem>& items, const WorkerFactory& make_worker,
                          int num_threads, const std::function<void(ItemResult)>& on_result,
                          WorkerErrors errors);

}  // namespace sagat::batch
