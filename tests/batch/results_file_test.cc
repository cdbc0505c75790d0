#include "sagat/batch/results_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <sys/stat.h>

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

// Found by the fuzzer: a float or an out-of-range count in the header was cast to int (UB).
TEST(ResultsFile, AHeaderCountThatIsNoWholeNumberIsRefusedByName) {
  const std::string path = Fresh("bad_counts.jsonl");
  const std::vector<std::pair<std::string, std::string>> headers = {
      {R"("shard":{"index":0,"count":1e26})", "shard.count"},
      {R"("shard":{"index":-1,"count":2})", "shard.index"},
      {R"("shard":{"index":0,"count":18446744073709551615})", "shard.count"},
      {R"("expected":1.5)", "expected"},
      {R"("expected":-2)", "expected"},
  };
  for (const auto& [fields, field] : headers) {
    std::ofstream(path) << R"({"format":"sagat.results/1","input_hash":"abc",)" << fields << "}\n";
    try {
      ReadResults(path);
      ADD_FAILURE() << fields;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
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
  const MergeReport report = MergeResultsFiles({a, b}, merged);
  EXPECT_EQ(report.results, 2u);
  EXPECT_TRUE(report.problems.empty());  // headers without shards or counts: nothing to check
  EXPECT_EQ(ReadResults(merged).by_id.size(), 2u);
  EXPECT_THROW(MergeResultsFiles({a, c}, merged), InputError);
}

// Three shards of five results: a complete merge, then one with a shard missing, a torn line,
// a CRLF line and a short shard, each named; the valid results are written either way.
TEST(ResultsFile, MergeVerifiesChecksumsCountsAndTheShardSet) {
  std::string shard[3];
  for (int i = 0; i < 3; ++i) {
    shard[i] = Fresh("part" + std::to_string(i) + ".jsonl");
    const int n = i == 0 ? 2 : i == 1 ? 2 : 1;  // items k with k mod 3 = i, of 0..4
    ResultsAppender out(shard[i], MakeResultsHeader("abc", i, 3, n));
    for (int k = i; k < 5; k += 3) out.Append(R"({"id":"c)" + std::to_string(k) + R"("})");
  }
  const std::string merged = Fresh("verified.jsonl");
  MergeReport report = MergeResultsFiles({shard[0], shard[1], shard[2]}, merged);
  EXPECT_EQ(report.results, 5u);
  EXPECT_TRUE(report.problems.empty()) << report.problems.front();
  const ResultsContent whole = ReadResults(merged);
  EXPECT_EQ(whole.shard_count, 1);
  EXPECT_EQ(whole.expected, 5);

  // shard 1 torn in its last line and one line turned CRLF; shard 2 not given
  std::ifstream in(shard[1]);
  std::string header, first, second;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  in.close();
  std::ofstream(shard[1]) << header << "\n" << first << "\r\n" << second.substr(0, 10);
  report = MergeResultsFiles({shard[0], shard[1]}, merged);
  EXPECT_EQ(report.results, 2u);
  std::string all;
  for (const std::string& p : report.problems) all += p + "\n";
  ASSERT_EQ(report.problems.size(), 3u) << all;
  EXPECT_NE(all.find(shard[1] + ": 2 torn or invalid lines"), std::string::npos) << all;
  EXPECT_NE(all.find(shard[1] + " (shard 1/3): 0 of 2 results, 2 missing"), std::string::npos)
      << all;
  EXPECT_NE(all.find("shard 2/3 is missing"), std::string::npos) << all;
  EXPECT_EQ(ReadResults(merged).by_id.size(), 2u);
  EXPECT_EQ(ReadResults(merged).expected, -1);  // a shard is missing: the total is unknown

  // shards of another count are not one batch
  const std::string other = Fresh("part_of_4.jsonl");
  ResultsAppender(other, MakeResultsHeader("abc", 3, 4, 1)).Append(R"({"id":"c3"})");
  EXPECT_THROW(MergeResultsFiles({shard[0], other}, merged), InputError);
}

// An already sorted file is left alone (it may be on read-only media); an unsorted one is
// replaced.
TEST(ResultsFile, SortingASortedFileDoesNotWriteIt) {
  const std::string path = Fresh("sorted.jsonl");
  {
    ResultsAppender out(path, kHeader);
    out.Append(R"({"id":"b"})");
    out.Append(R"({"id":"a"})");
  }
  const auto inode = [&] {
    struct stat info {};
    ::stat(path.c_str(), &info);
    return info.st_ino;
  };
  const auto before = inode();
  SortResultsFile(path);
  const auto sorted = inode();
  EXPECT_NE(sorted, before);  // rewritten through a temporary file and a rename
  SortResultsFile(path);
  EXPECT_EQ(inode(), sorted);
}

TEST(ResultsFile, SetAsideMovesResultsWithTheirChecksums) {
  const std::string path = Fresh("aside.jsonl"), aside = Fresh("aside.jsonl.stale");
  {
    ResultsAppender out(path, kHeader);
    for (const char* id : {"a", "b", "c"}) out.Append(R"({"id":")" + std::string(id) + "\"}");
  }
  const std::string header = MakeResultsHeader("new", 0, 1, 2);
  EXPECT_EQ(SetAsideResults(path, header, {"a", "c"}, aside), 1u);
  const ResultsContent kept = ReadResults(path), moved = ReadResults(aside);
  EXPECT_EQ(kept.input_hash, "new");
  EXPECT_EQ(kept.by_id.size(), 2u);
  EXPECT_EQ(moved.input_hash, "abc");
  ASSERT_EQ(moved.by_id.size(), 1u);
  EXPECT_EQ(moved.by_id.count("b"), 1u);
  EXPECT_EQ(moved.invalid_lines, 0u);
}

}  // namespace
}  // namespace sagat::batch
