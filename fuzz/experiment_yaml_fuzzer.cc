// The experiment configuration reader, with the shipped scenarios. See fuzz_input.h.
#include <cstddef>
#include <cstdint>

#include "sagat/experiments/config.h"

#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string scenarios = sagat::fuzz::InputFolder();
  sagat::fuzz::ReadFileOrRefuse(data, size, ".yaml", [&](const std::string& path) {
    sagat::experiments::LoadExperimentConfig(path, scenarios);
  });
  return 0;
}
