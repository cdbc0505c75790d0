// The candidate reader on one format (SAGAT_FUZZ_FORMAT, a scenarios::CandidateFormat, with
// SAGAT_FUZZ_EXTENSION), strict and lenient. See fuzz_input.h.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sagat/scenarios/candidates.h"

#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using sagat::scenarios::CandidateFormat;
  sagat::fuzz::ReadFileOrRefuse(data, size, SAGAT_FUZZ_EXTENSION, [](const std::string& path) {
    sagat::scenarios::ReadCandidates(path, CandidateFormat::SAGAT_FUZZ_FORMAT);
  });
  sagat::fuzz::ReadOrRefuse([] {
    std::vector<sagat::scenarios::RejectedCandidate> rejected;
    sagat::scenarios::ReadCandidates(
        sagat::fuzz::InputFolder() + "/input/input" SAGAT_FUZZ_EXTENSION,
        CandidateFormat::SAGAT_FUZZ_FORMAT, {}, &rejected);
  });
  return 0;
}
