#pragma once
// Small helpers shared by the test suites.

#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "common/error.h"

namespace sagat::test {

// Writes `text` to a file in the test's temporary folder and returns its path.
inline std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// The message of the InputError that `f` throws, or "" if it throws none.
inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace sagat::test
