#pragma once
/// @file
/// The same pool past one machine: under `mpirun -np K`, rank 0 hands out items one at a time
/// (a dynamic queue) and writes every result; ranks 1…K−1 each run one Worker. The results
/// are those of a single-process run (each depends on its item only). Without MPI at build
/// time (SAGAT_HAVE_MPI unset) the session is never active and RunMpiPool refuses to run.

#include <functional>

#include "sagat/batch/pool.h"

namespace sagat::batch {

/// True when this process was started by mpirun with more than one rank.
bool LaunchedUnderMpi();

/// True if this build can run over MPI ranks.
bool HaveMpi();

/// Initialises MPI for the lifetime of the object (only when LaunchedUnderMpi()).
/// @throws InputError if launched under mpirun but built without MPI.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ends every rank of the job with `code` (for an error on one rank that the others, waiting
  /// for work, would never learn of).
  [[noreturn]] void Abort(int code) const;

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

/// Runs the items over the ranks of an active session. Only rank 0's `items` are used: it
/// sends each item (index and id) to the next free worker, whose Worker evaluates it; the
/// other ranks may pass an empty list. `on_result` runs on rank 0 only. A Worker's exception
/// is handled as in RunThreadPool; one that propagates leaves RunMpiPool on its rank (the
/// caller ends the job: MpiSession::Abort).
/// @pre session.active() and session.size() ≥ 2.
PoolSummary RunMpiPool(const MpiSession& session, const std::vector<WorkItem>& items,
                       const WorkerFactory& make_worker,
                       const std::function<void(ItemResult)>& on_result, WorkerErrors errors);

/// The one entry of a command that may run under mpirun: over the ranks of an active session
/// (RunMpiPool; a worker rank passes no items and returns when rank 0 is done, and rank 0 with
/// no items releases the workers at once), else on `num_threads` threads (RunThreadPool).
/// Nullable: session.
inline PoolSummary RunPool(const MpiSession* session, int num_threads,
                           const std::vector<WorkItem>& items, const WorkerFactory& make_worker,
                           const std::function<void(ItemResult)>& on_result, WorkerErrors errors) {
  if (session != nullptr && session->active())
    return RunMpiPool(*session, items, make_worker, on_result, errors);
  return RunThreadPool(items, make_worker, num_threads, on_result, errors);
}

}  // namespace sagat::batch
