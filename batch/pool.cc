#include "batch/pool.h"

#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

namespace sagat::batch {

ItemResult MakeErrorResult(const WorkItem& item, const std::string& message) {
  nlohmann::json j;
  j["id"] = item.id;
  j["status"] = "error";
  j["message"] = message;
  return {item.id, j.dump(), true};
}

PoolSummary RunThreadPool(const std::vector<WorkItem>& items, const WorkerFactory& make_worker,
                          int num_threads, const std::function<void(ItemResult)>& on_result,
                          WorkerErrors errors) {
  PoolSummary summary;
  summary.num_threads_given = num_threads;
  int threads =
      num_threads > 0 ? num_threads : static_cast<int>(std::thread::hardware_concurrency());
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
