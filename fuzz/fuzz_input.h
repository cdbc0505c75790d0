#pragma once
/// @file
/// What every fuzz target shares. A reader is given the fuzzer's bytes as a file of its own
/// (the readers take paths, and the file checks are part of what is fuzzed), and it must do one
/// of two things: read it, or refuse it with sagat::InputError naming the file. Anything else
/// is a crash for libFuzzer: another exception escapes to std::terminate, a sanitizer report
/// or SAGAT_DEMAND aborts, and a refusal that names no file aborts here.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "sagat/common/error.h"

namespace sagat::fuzz {

/// The folder of this process's files: $TMPDIR (or /tmp)/sagat-fuzz-<pid>, made once. The input
/// is written to its folder `input/`; beside it, links to the shipped scenario folders
/// (`cameras/`, `demos/`, `objects/`, ...) let the paths of the seed files ("../cameras/pour.yaml")
/// lead to real files, so that the fuzzer gets past them.
inline const std::string& InputFolder() {
  static const std::string folder = [] {
    namespace fs = std::filesystem;
    const char* tmp = std::getenv("TMPDIR");
    const fs::path root =
        fs::path(tmp && *tmp ? tmp : "/tmp") / ("sagat-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(root / "input");
    const fs::path scenarios = fs::path(SAGAT_SOURCE_DIR) / "scenarios";
    for (const fs::directory_entry& entry : fs::directory_iterator(scenarios)) {
      if (entry.is_directory() && !fs::exists(root / entry.path().filename()))
        fs::create_directory_symlink(entry.path(), root / entry.path().filename());
    }
    return root.string();
  }();
  return folder;
}

/// Writes the bytes to InputFolder()/input/input<extension> (the same file every run) and
/// returns its path.
inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& extension) {
  const std::string path = InputFolder() + "/input/input" + extension;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

/// Runs read(); an InputError is the expected refusal of bad input, and must name the input's
/// folder (the file itself or a file beside it that it names). Other exceptions escape.
template <typename Read>
void ReadOrRefuse(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    if (std::string(e.what()).find(InputFolder()) == std::string::npos) {
      std::fprintf(stderr, "fuzz: a refusal that names no file: %s\n", e.what());
      std::abort();
    }
  }
}

/// The common case: the bytes as a file with `extension`, given to read(path).
template <typename Read>
void ReadFileOrRefuse(const uint8_t* data, size_t size, const std::string& extension, Read&& read) {
  const std::string path = WriteInput(data, size, extension);
  ReadOrRefuse([&] { read(path); });
}

}  // namespace sagat::fuzz
