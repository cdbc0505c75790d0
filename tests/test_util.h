#pragma once
// Small helpers shared by the test suites.

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "sagat/common/error.h"

namespace sagat::test {

// Whether a sanitizer replaces malloc (tools/run_sanitizers.sh): its allocator ignores mallopt.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizerAllocator = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitizerAllocator = true;
#else
inline constexpr bool kSanitizerAllocator = false;
#endif
#else
inline constexpr bool kSanitizerAllocator = false;
#endif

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

// Runs a Python script with Debian's /usr/bin/python3 (which has NumPy, installed by
// tools/setup.sh), e.g. to write .npy and .npz files as NumPy writes them. Returns its result.
inline CommandResult RunPython(const std::string& name, const std::string& script) {
  const std::string path = Write(name + ".py", script);
  return RunCommand("/usr/bin/python3 " + path);
}

// The number of lines of a file (0 if it does not exist).
inline size_t CountFileLines(const std::string& path) {
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Starts `command` (through the shell, output discarded) and kills it with SIGKILL as soon as
// `watched` has at least `lines` lines. Returns false if the command ended first or the lines
// did not come within `give_up`.
inline bool RunAndKillAtLines(const std::string& command, const std::string& watched, size_t lines,
                              std::chrono::seconds give_up = std::chrono::seconds(300)) {
  const pid_t pid = fork();
  if (pid < 0) return false;
  if (pid == 0) {
    const std::string line = "exec " + command + " > /dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + give_up;
  while (CountFileLines(watched) < lines) {
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const bool reached = CountFileLines(watched) >= lines;
  if (waitpid(pid, &status, WNOHANG) == pid) return false;
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return reached;
}

}  // namespace sagat::test
