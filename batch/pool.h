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

/// A result for an item whose evaluation threw: status "error" with the message.
ItemResult MakeErrorResult(const WorkItem& item, const std::string& message);

struct PoolSummary {
  int num_threads_given = 0;
  int num_threads_used = 0;
  size_t evaluated = 0;
  size_t failed = 0;
};

/// Evaluates every item on `num_threads` threads (0: all cores). An exception thrown by a
/// Worker becomes that item's error result; the pool goes on. `on_result` is called under a
/// lock, so it may write to one file. If it throws (a full disk), the pool stops taking new
/// items, finishes none of the others, and rethrows after joining.
PoolSummary RunThreadPool(const std::vector<WorkItem>& items, const WorkerFactory& make_worker,
                          int num_threads, const std::function<void(ItemResult)>& on_result);

}  // namespace sagat::batch
