#pragma once
// Small helpers shared by the test suites.

#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>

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

// What a shell command printed (stdout and stderr) and its exit code.
struct CommandResult {
  int code;
  std::string output;
};

// Runs `command` through the shell, its output captured in the test's temporary folder.
inline CommandResult RunCommand(const std::string& command) {
  const std::string log = ::testing::TempDir() + "command_output.txt";
  const int status = std::system((command + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WEXITSTATUS(status), text.str()};
}

}  // namespace sagat::test
