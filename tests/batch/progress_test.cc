#include "sagat/batch/progress.h"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace sagat::batch {
namespace {

TEST(Progress, CountsDoneAndFailedIncludingResumedWork) {
  Progress progress(10, 4, nullptr);
  progress.Add(false);
  progress.Add(true);
  const std::string line = progress.Line();
  EXPECT_NE(line.find("6/10 (60.0 %)"), std::string::npos) << line;
  EXPECT_NE(line.find("1 failed"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA"), std::string::npos) << line;
}

TEST(Progress, WritesLogLinesWhenNotATerminal) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  Progress progress(2, 0, file, 0.0, "sagat score");
  progress.Add(false);
  progress.Add(false);
  progress.Finish();
  std::rewind(file);
  char buffer[512] = {};
  const size_t n = std::fread(buffer, 1, sizeof(buffer) - 1, file);
  std::fclose(file);
  const std::string text(buffer, n);
  EXPECT_NE(text.find("sagat score: 2/2 (100.0 %)"), std::string::npos) << text;
}

}  // namespace
}  // namespace sagat::batch
