// The MPI pool of a build without MPI: never active; refuses to run under mpirun.
#include <cstdlib>

#include "sagat/batch/mpi_pool.h"
#include "sagat/common/error.h"

namespace sagat::batch {

bool HaveMpi() { return false; }

MpiSession::MpiSession(int*, char***) {
  if (LaunchedUnderMpi()) {
    throw InputError(
        "this sagat was built without MPI (install libopenmpi-dev and rebuild); "
        "run it without mpirun, or use --shard");
  }
}

MpiSession::~MpiSession() = default;

void MpiSession::Abort(int code) const { std::exit(code); }

PoolSummary RunMpiPool(const MpiSession&, const std::vector<WorkItem>&, const WorkerFactory&,
                       const std::function<void(ItemResult)>&, WorkerErrors) {
  throw InputError("this sagat was built without MPI");
}

}  // namespace sagat::batch
