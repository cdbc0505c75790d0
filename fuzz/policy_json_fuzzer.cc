// The DMP policy reader. See fuzz_input.h.
#include <cstddef>
#include <cstdint>

#include "sagat/dmp/policy_io.h"

#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sagat::fuzz::ReadFileOrRefuse(data, size, ".json",
                                [](const std::string& path) { sagat::dmp::LoadPolicy(path); });
  return 0;
}
