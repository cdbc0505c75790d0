#pragma once
// Small helpers shared by the test suites.

#include <unistd.h>

#include <atomic>
#include <cstdio>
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

// Runs `command` through the shell, its output captured in a file of its own in the temporary
// folder (test programs run in parallel and share that folder).
inline CommandResult RunCommand(const std::string& command) {
  static std::atomic<int> calls{0};
  const std::string log = ::testing::TempDir() + "command_output." + std::to_string(getpid()) +
                          "." + std::to_string(calls++) + ".txt";
  const int status = std::system((command + " > " + log + " 2>&1").c_str());
  std::stringstream text;
  {
    std::ifstream in(log);
    text << in.rdbuf();
  }
  std::remove(log.c_str());
  return {WEXITSTATUS(status), text.str()};
}

}  // namespace sagat::test
