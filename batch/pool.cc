#include "sagat/batch/pool.h"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "sagat/batch/shard.h"
#include "sagat/common/error.h"

namespace sagat::batch {

ItemResult MakeErrorResult(const WorkItem& item, const std::string& message) {
  nlohmann::json j;
  j["id"] = item.id;
  j["status"] = "error";
  j["message"] = message;
  return {item.id, j.dump(), true};
}

int AvailableCpus(const EnvironmentReader& getenv) {
  const EnvironmentReader read =
      getenv ? getenv : [](const char* name) { return std::getenv(name); };
  // the CPUs of this process's affinity mask
  int cpus = 0;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) cpus = CPU_COUNT(&set);
  if (cpus <= 0) cpus = static_cast<int>(std::thread::hardware_concurrency());
  // Slurm's allocation, when it is smaller than the mask (a step without CPU binding)
  if (const char* slurm = read("SLURM_CPUS_PER_TASK"); slurm != nullptr) {
    const std::optional<long> n = internal::ParseWholeNumber(slurm);
    if (!n || *n < 1) {
      ThrowInputError("", "SLURM_CPUS_PER_TASK",
                      std::string("expected a whole number ≥ 1, got '") + slurm + "'");
    }
    if (cpus <= 0 || *n < cpus) cpus = static_cast<int>(*n);
  }
  return std::max(1, cpus);
}

int ResolveThreads(int requested) { return requested > 0 ? requested : AvailableCpus(); }

PoolSummary RunThreadPool(const std::vector<WorkItem>& items, const WorkerFactory& make_worker,
                          int num_threads, const std::function<void(ItemResult)>& on_result,
                          WorkerErrors errors) {
  PoolSummary summary;
  summary.num_threads_given = num_threads;
  int threads = ResolveThreads(num_threads);
  threads =
      std::max(1, std::min<int>(threads, static_cast<int>(std::max<size_t>(1, items.size()))));
  summary.num_threads_used = threads;
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::exception_ptr error;  // the first one that stops the pool
  auto fail = [&](std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!error) error = e;
    stop = true;
  };
  auto deliver = [&](ItemResult result) {
    std::lock_guard<std::mutex> lock(mutex);
    if (error) return;
    try {
      ++summary.evaluated;
      if (result.failed) ++summary.failed;
      on_result(std::move(result));
    } catch (...) {
      error = std::current_exception();
      stop = true;
    }
  };
  auto run = [&] {
    std::unique_ptr<Worker> worker;
    try {
      worker = make_worker();
    } catch (...) {
      fail(std::current_exception());
      return;
    }
    // dynamic queue: each thread takes the next unclaimed item
    for (size_t i = next++; i < items.size() && !stop; i = next++) {
      ItemResult result;
      try {
        result = worker->Evaluate(items[i]);
      } catch (const std::runtime_error& e) {
        if (errors == WorkerErrors::kPropagate) {
          fail(std::current_exception());
          return;
        }
        result = MakeErrorResult(items[i], e.what());
      } catch (...) {
        // a std::logic_error (a broken invariant), or anything else, is never an item's failure
        fail(std::current_exception());
        return;
      }
      deliver(std::move(result));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(run);
  run();
  for (auto& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
  return summary;
}

}  // namespace sagat::batch
