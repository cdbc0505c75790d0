#include "sagat/batch/mpi_pool.h"

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

#include "sagat/common/error.h"

namespace sagat::batch {
namespace {

constexpr int kTagResult = 1;  // worker → rank 0: an optional result, and a request for work
constexpr int kTagWork = 2;    // rank 0 → worker: an item index, or −1 for "done"

// Message layout: [has_result][failed] id '\0' json
std::string Pack(const ItemResult* result) {
  if (!result) return std::string(2, '\0');
  std::string bytes;
  bytes += '\1';
  bytes += result->failed ? '\1' : '\0';
  bytes += result->id;
  bytes += '\0';
  bytes += result->json;
  return bytes;
}

bool Unpack(const std::string& bytes, ItemResult* result) {
  SAGAT_DEMAND(bytes.size() >= 2);
  if (bytes[0] == '\0') return false;
  result->failed = bytes[1] != '\0';
  const size_t end = bytes.find('\0', 2);
  SAGAT_DEMAND(end != std::string::npos);
  result->id = bytes.substr(2, end - 2);
  result->json = bytes.substr(end + 1);
  return true;
}

}  // namespace

bool HaveMpi() { return true; }

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!LaunchedUnderMpi()) return;
  MPI_Init(argc, argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
}

void MpiSession::Abort(int code) const {
  std::fflush(nullptr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();  // MPI_Abort does not return
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

PoolSummary RunMpiPool(const MpiSession& session, const std::vector<WorkItem>& items,
                       const WorkerFactory& make_worker,
                       const std::function<void(ItemResult)>& on_result, WorkerErrors errors) {
  SAGAT_DEMAND(session.active() && session.size() >= 2);
  PoolSummary summary;
  summary.num_threads_given = session.size();
  summary.num_threads_used = session.size() - 1;
  if (session.rank() == 0) {
    // coordinator: answer every request with the next item, then with −1 once per worker
    size_t next = 0;
    int finished_workers = 0;
    std::string error;
    while (finished_workers < session.size() - 1) {
      // poll rather than block: Open MPI's blocking probe spins, taking a core from a worker
      MPI_Status status;
      for (int arrived = 0;;) {
        MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &arrived, &status);
        if (arrived) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      int size = 0;
      MPI_Get_count(&status, MPI_CHAR, &size);
      std::string bytes(static_cast<size_t>(size), '\0');
      MPI_Recv(bytes.data(), size, MPI_CHAR, status.MPI_SOURCE, kTagResult, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      ItemResult result;
      if (Unpack(bytes, &result) && error.empty()) {
        ++summary.evaluated;
        if (result.failed) ++summary.failed;
        try {
          on_result(std::move(result));
        } catch (const std::exception& e) {
          error = e.what();  // stop handing out work; drain the workers
        }
      }
      // the next item as [index, 8 bytes][id], or nothing for "done"
      std::string work;
      if (error.empty() && next < items.size()) {
        const WorkItem& item = items[next++];
        const uint64_t index = item.index;
        work.assign(reinterpret_cast<const char*>(&index), sizeof index);
        work += item.id;
      } else {
        ++finished_workers;
      }
      MPI_Send(work.data(), static_cast<int>(work.size()), MPI_CHAR, status.MPI_SOURCE, kTagWork,
               MPI_COMM_WORLD);
    }
    if (!error.empty()) throw InputError(error);
    return summary;
  }
  // worker: ask, evaluate, send the result back with the next request
  std::unique_ptr<Worker> worker = make_worker();
  std::string message = Pack(nullptr);
  for (;;) {
    MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kTagResult,
             MPI_COMM_WORLD);
    MPI_Status status;
    MPI_Probe(0, kTagWork, MPI_COMM_WORLD, &status);
    int size = 0;
    MPI_Get_count(&status, MPI_CHAR, &size);
    std::string work(static_cast<size_t>(size), '\0');
    MPI_Recv(work.data(), size, MPI_CHAR, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (work.empty()) break;
    SAGAT_DEMAND(work.size() >= sizeof(uint64_t));
    uint64_t index = 0;
    std::memcpy(&index, work.data(), sizeof index);
    const WorkItem item{static_cast<size_t>(index), work.substr(sizeof index)};
    ItemResult result;
    try {
      result = worker->Evaluate(item);
    } catch (const std::runtime_error& e) {
      // anything else (a std::logic_error) propagates: the command ends every rank
      if (errors == WorkerErrors::kPropagate) throw;
      result = MakeErrorResult(item, e.what());
    }
    ++summary.evaluated;
    if (result.failed) ++summary.failed;
    message = Pack(&result);
  }
  return summary;
}

}  // namespace sagat::batch
