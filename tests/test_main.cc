// GoogleTest main for every sagat test. The library logs nothing: errors are exceptions or
// statuses (README, Design), and only the `sagat` command writes to stderr. So whatever reaches
// this process's stderr while a test runs (file descriptor 2: the library, or Bullet, OSMesa,
// OpenCV and FFmpeg under it) fails the program, each test named with what it wrote.
#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SAGAT_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SAGAT_TEST_SANITIZED 1
#endif
#endif
#ifdef SAGAT_TEST_SANITIZED
#include <sanitizer/common_interface_defs.h>
#endif

namespace {

// Reads bytes [from, to) of a file descriptor.
std::string ReadRange(int fd, off_t from, off_t to) {
  std::string text(static_cast<size_t>(to - from), '\0');
  ssize_t done = 0;
  while (done < to - from) {
    const ssize_t n =
        pread(fd, text.data() + done, static_cast<size_t>(to - from - done), from + done);
    if (n <= 0) break;
    done += n;
  }
  text.resize(static_cast<size_t>(done));
  return text;
}

// Notes, per test, what reached the captured stderr while it ran.
class StderrWatch : public ::testing::EmptyTestEventListener {
 public:
  explicit StderrWatch(int fd) : fd_(fd) {}
  void OnTestStart(const ::testing::TestInfo&) override {
    std::fflush(stderr);
    start_ = lseek(fd_, 0, SEEK_END);
  }
  void OnTestEnd(const ::testing::TestInfo& info) override {
    std::fflush(stderr);
    const off_t end = lseek(fd_, 0, SEEK_END);
    if (end > start_) {
      written_.emplace_back(std::string(info.test_suite_name()) + "." + info.name(),
                            ReadRange(fd_, start_, end));
    }
  }
  const std::vector<std::pair<std::string, std::string>>& written() const { return written_; }

 private:
  int fd_;
  off_t start_ = 0;
  std::vector<std::pair<std::string, std::string>> written_;
};

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // stderr goes to a file for the run (stdout, GoogleTest's own, stays)
  const char* dir = std::getenv("TEST_TMPDIR");
  std::string path = std::string(dir != nullptr ? dir : "/tmp") + "/stderr_XXXXXX";
  const int capture = mkstemp(path.data());
  if (capture < 0) {
    std::perror("test main: cannot create the stderr capture file");
    return 2;
  }
  unlink(path.c_str());
  std::fflush(stderr);
  const int original = dup(2);
  dup2(capture, 2);
#ifdef SAGAT_TEST_SANITIZED
  // a sanitizer's report ends the process: it goes to the real stderr, not the lost capture
  __sanitizer_set_report_fd(reinterpret_cast<void*>(static_cast<intptr_t>(original)));
#endif
  auto* watch = new StderrWatch(capture);
  ::testing::UnitTest::GetInstance()->listeners().Append(watch);  // GoogleTest owns it
  int code = RUN_ALL_TESTS();
  std::fflush(stderr);
  dup2(original, 2);
  for (const auto& [test, text] : watch->written()) {
    std::printf("[  STDERR  ] %s wrote to stderr:\n%s\n", test.c_str(), text.c_str());
    code = 1;
  }
  const off_t total = lseek(capture, 0, SEEK_END);
  if (watch->written().empty() && total > 0) {
    // outside any test (set-up or tear-down of the program)
    std::printf("[  STDERR  ] written outside the tests:\n%s\n",
                ReadRange(capture, 0, total).c_str());
    code = 1;
  }
  if (code != 0 && !watch->written().empty())
    std::printf("[  FAILED  ] the library and what it runs on must write nothing to stderr\n");
  return code;
}
