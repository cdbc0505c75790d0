// The batch results reader, and a merge of the input with itself. Result lines carry a
// checksum; so that the fuzzer reaches what lies behind it, every line after the header that
// ends in '}' is signed again the way the writer signs it. See fuzz_input.h.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "sagat/batch/results_file.h"

#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::string text, line;
  for (int n = 0; std::getline(in, line); ++n) {
    const size_t signed_at = line.rfind(",\"checksum\":\"");
    if (n > 0 && signed_at != std::string::npos) line = line.substr(0, signed_at) + "}";
    if (n > 0 && line.size() > 1 && line.back() == '}') line = sagat::batch::AddChecksum(line);
    text += line + (in.eof() ? "" : "\n");
  }
  sagat::fuzz::ReadFileOrRefuse(reinterpret_cast<const uint8_t*>(text.data()), text.size(),
                                ".jsonl", [](const std::string& path) {
                                  sagat::batch::ReadResults(path);
                                  sagat::batch::MergeResultsFiles({path}, path + ".merged");
                                });
  return 0;
}
