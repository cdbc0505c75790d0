// The library reader. A mutated library almost never matches its checksum, so that the
// fuzzer reaches the fields behind it, an input that parses as JSON with a "content" is signed
// again first (as a user who edits a library and re-signs it would). See fuzz_input.h.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "sagat/assessment/internal/sha256.h"
#include "sagat/assessment/library.h"

#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  nlohmann::json root = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (root.is_object() && root.contains("content")) {
    root["checksum"] = sagat::assessment::internal::Sha256Text(root["content"].dump());
    text = root.dump(1);
  }
  sagat::fuzz::ReadFileOrRefuse(
      reinterpret_cast<const uint8_t*>(text.data()), text.size(), ".json",
      [](const std::string& path) { sagat::assessment::LoadLibrary(path); });
  return 0;
}
