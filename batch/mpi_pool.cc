#include "batch/mpi_pool.h"

#include <mpi.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "common/error.h"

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

bool LaunchedUnderMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const char* value = std::getenv(name);
    if (value && std::atoi(value) > 1) return true;
  }
  return false;
}

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!LaunchedUnderMpi()) return;
  MPI_Init(argc, argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

PoolSummary RunMpiPool(const MpiSession& session, const std::vector<WorkItem>& items,
                       const WorkerFactory& make_worker,
                       const std::function<void(ItemResult)>& on_result) {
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
      MPI_Status status;
      MPI_Probe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &status);
      int size = 0;
      MPI_Get_count(&status, MPI_CHAR, &size);
      std::string bytes(static_cast<size_t>(size), '\0');
      MPI_Recv(bytes.data(), size, MPI_CHAR, status.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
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
      long long index = -1;
      if (error.empty() && next < items.size()) index = static_cast<long long>(next++);
      if (index < 0) ++finished_workers;
      MPI_Send(&index, 1, MPI_LONG_LONG, status.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
    }
    if (!error.empty()) throw InputError(error);
    return summary;
  }
  // worker: ask, evaluate, send the result back with the next request
  std::unique_ptr<Worker> worker = make_worker();
  std::string message = Pack(nullptr);
  for (;;) {
    MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
    long long index = -1;
    MPI_Recv(&index, 1, MPI_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0) break;
    const WorkItem& item = items[static_cast<size_t>(index)];
    ItemResult result;
    try {
      result = worker->Evaluate(item);
    } catch (const std::exception& e) {
      result = MakeErrorResult(item, e.what());
    }
    ++summary.evaluated;
    if (result.failed) ++summary.failed;
    message = Pack(&result);
  }
  return summary;
}

}  // namespace sagat::batch
