// The trajectory CSV reader (demonstrations, recorded paths). See fuzz_input.h.
#include <cstddef>
#include <cstdint>

#include "sagat/common/trajectory.h"

#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sagat::fuzz::ReadFileOrRefuse(data, size, ".csv",
                                [](const std::string& path) { sagat::ReadTrajectoryCsv(path); });
  return 0;
}
