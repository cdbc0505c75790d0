// Whether mpirun started this process: the same for builds with and without MPI.
#include <cstdlib>

#include "sagat/batch/mpi_pool.h"

namespace sagat::batch {

bool LaunchedUnderMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const char* value = std::getenv(name);
    if (value && std::atoi(value) > 1) return true;
  }
  return false;
}

}  // namespace sagat::batch
