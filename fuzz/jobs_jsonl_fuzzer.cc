// The batch jobs reader, with the shipped catalogue folders. See fuzz_input.h.
#include <cstddef>
#include <cstdint>

#include "sagat/assessment/batch_jobs.h"

#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string scenarios = sagat::fuzz::InputFolder();
  sagat::fuzz::ReadFileOrRefuse(data, size, ".jsonl", [&](const std::string& path) {
    sagat::assessment::ReadJobs(path, {scenarios + "/objects", scenarios + "/tasks"});
  });
  return 0;
}
