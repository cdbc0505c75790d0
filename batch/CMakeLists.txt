# Floor 2: parallel and distributed execution of independent work items (threads, MPI ranks:
# RunPool picks them and releases idle ranks), with checkpointed results, shards and resuming
# them, and progress; no domain types. May
# include: common.
set(batch_sources pool.cc progress.cc results_file.cc shard.cc mpi_launch.cc)
set(batch_deps)
if(MPI_CXX_FOUND)
  list(APPEND batch_sources mpi_pool.cc)
  list(APPEND batch_deps MPI::MPI_CXX)
else()
  list(APPEND batch_sources mpi_pool_none.cc)
endif()
sagat_add_module(batch
  SOURCES ${batch_sources}
  PUBLIC_DEPS sagat::common Threads::Threads ${batch_deps}
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
if(MPI_CXX_FOUND)
  target_compile_definitions(sagat_batch PUBLIC SAGAT_HAVE_MPI=1)
endif()
