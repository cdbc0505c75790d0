#pragma once
/// @file
/// Checkpointed results as JSON Lines. The first line is a header naming the format and a hash
/// of the inputs; every other line is one result object ending in a checksum field:
///   {"format":"sagat.results/1","input_hash":"…","meta":{…}}
///   {"id":"mug/pour/c0007", …,"checksum":"<16 hex digits of FNV-1a over the line without it>"}
/// Results are appended with one write(2) each on an O_APPEND descriptor and synced, so a kill
/// at any moment leaves at most one torn last line, which reading detects and skips. A finished
/// batch rewrites the file sorted by id (through a temporary file and a rename).

#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace sagat::batch {

inline constexpr const char* kResultsFormat = "sagat.results/1";

/// Appends `,"checksum":"…"}` to a one-line JSON object (which must end in '}').
std::string AddChecksum(const std::string& json_object);
/// True if the line carries a checksum that matches its content.
bool VerifyChecksum(const std::string& line);

/// What a results file holds.
struct ResultsContent {
  bool exists = false;
  std::string input_hash;
  std::string header;  ///< the header line as written
  /// The shard the file holds and how many results it should have when complete (from the
  /// header; 0/1 and −1 when the header does not say).
  int shard_index = 0, shard_count = 1;
  long long expected = -1;
  std::map<std::string, std::string> by_id;  ///< the valid lines by id
  size_t invalid_lines = 0;                  ///< torn or edited lines (skipped)
};

/// The header line of a results file: the format, the inputs' hash, the shard and the number
/// of results the file holds when complete (for merge to verify), and free `meta_json`.
std::string MakeResultsHeader(const std::string& input_hash, int shard_index, int shard_count,
                              long long expected, const std::string& meta_json = "{}");

/// Reads a results file. A missing file is empty (exists = false).
/// @throws InputError naming the file if the header is missing or of another format.
ResultsContent ReadResults(const std::string& path);

/// Appends results to a file (creating it with `header_json` if it does not exist). Not
/// thread-safe: one writer; the thread pool serialises calls.
class ResultsAppender {
 public:
  /// @throws InputError naming the path if the folder is missing, read-only or full.
  ResultsAppender(const std::string& path, const std::string& header_json);
  ~ResultsAppender();
  ResultsAppender(const ResultsAppender&) = delete;
  ResultsAppender& operator=(const ResultsAppender&) = delete;

  /// Appends one result object (its checksum is added here) and syncs it to disk.
  /// @throws InputError if the write fails (e.g. a full disk); earlier lines stay intact.
  void Append(const std::string& json_object);

 private:
  std::string path_;
  int fd_ = -1;
};

/// Rewrites a results file as its header (`new_header` when given) and its valid lines sorted
/// by id, atomically; a file that is already so is not written (it may be on read-only media).
/// Returns the number of results. @throws InputError if reading or writing fails.
size_t SortResultsFile(const std::string& path, const std::string& new_header = "");

/// Rewrites a results file (atomically) with `header` and only its results whose id is in
/// `keep`, sorted; the others are appended to `set_aside` (created with the file's old header
/// when new), so that no result is lost. Returns how many were set aside.
/// @throws InputError if reading or writing fails.
size_t SetAsideResults(const std::string& path, const std::string& header,
                       const std::set<std::string>& keep, const std::string& set_aside);

/// What a merge joined and what it found missing. Value type.
struct MergeReport {
  size_t results = 0;  ///< valid results written
  /// One sentence per problem, each naming its file: torn or invalid lines, a shard with fewer
  /// results than its header expects, a shard of the set not given, fewer results than the
  /// batch has. Empty: the merge is complete.
  std::vector<std::string> problems;
};

/// Joins several results files with the same input hash into one sorted file (shards of one
/// batch) and verifies it: every line's checksum, each file's results against its header's
/// expected count, the shard set (every index of the count, one count) and the total. The
/// valid results are written whatever it finds. Duplicates must agree byte for byte.
/// @throws InputError on a hash mismatch, a conflicting duplicate, shards of different counts
///   or an unreadable input.
MergeReport MergeResultsFiles(const std::vector<std::string>& inputs, const std::string& output);

}  // namespace sagat::batch
