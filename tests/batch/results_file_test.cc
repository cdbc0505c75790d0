#include "sagat/batch/results_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "sagat/common/error.h"

namespace sagat::batch {
namespace {

const std::string kHeader = R"({"format":"sagat.results/1","input_hash":"abc"})";

std::string Fresh(const std::string& name) {
  const std::string path = ::testing::TempDir() + name;
  std::filesystem::remove(path);
  return path;
}

TEST(ResultsFile, ChecksumDetectsAnEdit) {
  const std::string line = AddChecksum(R"({"id":"a","confidence":0.5})");
  EXPECT_TRUE(VerifyChecksum(line));
  std::string edited = line;
  edited[edited.find("0.5") + 2] = '6';
  EXPECT_FALSE(VerifyChecksum(edited));
  EXPECT_FALSE(VerifyChecksum(R"({"id":"a"})"));
}

TEST(ResultsFile, AppendReadAndSortRoundTrip) {
  const std::string path = Fresh("results.jsonl");
  {
    ResultsAppender out(path, kHeader);
    out.Append(R"({"id":"b","x":2})");
    out.Append(R"({"id":"a","x":1})");
  }
  ResultsContent c = ReadResults(path);
  EXPECT_TRUE(c.exists);
  EXPECT_EQ(c.input_hash, "abc");
  ASSERT_EQ(c.by_id.size(), 2u);
  EXPECT_EQ(SortResultsFile(path), 2u);
  std::ifstream in(path);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, kHeader);
  EXPECT_NE(first.find("\"id\":\"a\""), std::string::npos);
}

TEST(ResultsFile, ATornLastLineIsSkippedAndTheNextAppendIsClean) {
  const std::string path = Fresh("torn.jsonl");
  {
    ResultsAppender out(path, kHeader);
    out.Append(R"({"id":"a","x":1})");
  }
  std::ofstream(path, std::ios::app) << R"({"id":"b","x":)";  // a kill mid-write
  ResultsContent c = ReadResults(path);
  EXPECT_EQ(c.by_id.size(), 1u);
  EXPECT_EQ(c.invalid_lines, 1u);
  {
    ResultsAppender out(path, kHeader);
    out.Append(R"({"id":"b","x":2})");
  }
  c = ReadResults(path);
  EXPECT_EQ(c.by_id.size(), 2u);
  EXPECT_EQ(c.invalid_lines, 1u);
}

TEST(ResultsFile, ForeignFileIsRefused) {
  const std::string path = Fresh("foreign.jsonl");
  std::ofstream(path) << "{\"format\":\"other/1\"}\n";
  try {
    ReadResults(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("foreign.jsonl"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("other/1"), std::string::npos);
  }
}

TEST(ResultsFile, ReadOnlyFolderIsAClearErrorAndKeepsEarlierResults) {
  const std::string folder = ::testing::TempDir() + "readonly_results";
  std::filesystem::create_directories(folder);
  const std::string path = folder + "/r.jsonl";
  std::filesystem::remove(path);
  {
    ResultsAppender out(path, kHeader);
    out.Append(R"({"id":"a","x":1})");
  }
  std::filesystem::permissions(path, std::filesystem::perms::owner_read);
  if (::access(path.c_str(), W_OK) != 0) {
    EXPECT_THROW(ResultsAppender(path, kHeader), InputError);
  }
  std::filesystem::permissions(
      path, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  EXPECT_EQ(ReadResults(path).by_id.size(), 1u);
  // root ignores permissions; a read-only file system refuses everyone
  try {
    ResultsAppender("/proc/self/sagat_results.jsonl", kHeader);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/self/sagat_results.jsonl"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(ResultsFile, FullDiskIsAClearError) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  try {
    ResultsAppender out("/dev/full", kHeader);  // its header already cannot be written
    out.Append(R"({"id":"a","x":1})");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos);
  }
}

TEST(ResultsFile, AnEmptyFileFromAKillBeforeTheHeaderIsStartedAfresh) {
  const std::string path = Fresh("empty.jsonl");
  std::ofstream(path).close();
  EXPECT_FALSE(ReadResults(path).exists);
  ResultsAppender(path, kHeader).Append(R"({"id":"a","x":1})");
  const ResultsContent content = ReadResults(path);
  EXPECT_EQ(content.header, kHeader);
  EXPECT_EQ(content.by_id.size(), 1u);
}

TEST(ResultsFile, MergeJoinsShardsAndRefusesAnotherBatch) {
  const std::string a = Fresh("shard0.jsonl"), b = Fresh("shard1.jsonl"), c = Fresh("other.jsonl");
  ResultsAppender(a, kHeader).Append(R"({"id":"x","v":1})");
  ResultsAppender(b, kHeader).Append(R"({"id":"y","v":2})");
  ResultsAppender(c, R"({"format":"sagat.results/1","input_hash":"zzz"})")
      .Append(R"({"id":"z","v":3})");
  const std::string merged = Fresh("merged.jsonl");
  EXPECT_EQ(MergeResultsFiles({a, b}, merged), 2u);
  EXPECT_EQ(ReadResults(merged).by_id.size(), 2u);
  EXPECT_THROW(MergeResultsFiles({a, c}, merged), InputError);
}

}  // namespace
}  // namespace sagat::batch
