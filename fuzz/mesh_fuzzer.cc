// The mesh reader (assimp behind common/mesh.h) on one format, SAGAT_FUZZ_EXTENSION (".obj",
// ".stl"). See fuzz_input.h for what counts as a crash.
#include <cstddef>
#include <cstdint>

#include "sagat/common/mesh.h"

#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sagat::fuzz::ReadFileOrRefuse(data, size, SAGAT_FUZZ_EXTENSION,
                                [](const std::string& path) { sagat::LoadMesh(path); });
  return 0;
}
