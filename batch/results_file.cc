#include "sagat/batch/results_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>
#include <sys/stat.h>

#include "sagat/common/atomic_file.h"
#include "sagat/common/checksum.h"
#include "sagat/common/error.h"
#include "sagat/common/internal/json_reader.h"
#include "sagat/common/read_file.h"

namespace sagat::batch {
namespace {

constexpr const char* kChecksumKey = ",\"checksum\":\"";
constexpr size_t kChecksumSuffix = 13 + 16 + 2;  // ,"checksum":" + 16 hex + "}

void WriteAll(int fd, const std::string& bytes, const std::string& path) {
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ThrowInputError(path, "", std::string("cannot append a result: ") + std::strerror(errno));
    }
    written += static_cast<size_t>(n);
  }
}

// A results file's text: its header and the lines sorted by id.
std::string ResultsText(const std::string& header,
                        const std::map<std::string, std::string>& by_id) {
  std::string text = header + "\n";
  for (const auto& [id, line] : by_id) text += line + "\n";
  return text;
}

}  // namespace

std::string AddChecksum(const std::string& json_object) {
  SAGAT_DEMAND(!json_object.empty() && json_object.back() == '}');
  return json_object.substr(0, json_object.size() - 1) + kChecksumKey + Fnv1a64Hex(json_object) +
         "\"}";
}

bool VerifyChecksum(const std::string& line) {
  if (line.size() < kChecksumSuffix + 2) return false;
  const size_t at = line.size() - kChecksumSuffix;
  if (line.compare(at, 13, kChecksumKey) != 0 || line.compare(line.size() - 2, 2, "\"}") != 0)
    return false;
  const std::string original = line.substr(0, at) + "}";
  return line.compare(at + 13, 16, Fnv1a64Hex(original)) == 0;
}

std::string MakeResultsHeader(const std::string& input_hash, int shard_index, int shard_count,
                              long long expected, const std::string& meta_json) {
  nlohmann::json header;
  header["format"] = kResultsFormat;
  header["input_hash"] = input_hash;
  header["shard"] = {{"index", shard_index}, {"count", shard_count}};
  header["expected"] = expected;
  header["meta"] = nlohmann::json::parse(meta_json);
  return header.dump();
}

ResultsContent ReadResults(const std::string& path) {
  ResultsContent content;
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) return content;
  // a device (/dev/zero) or a pipe could be read forever
  if (!std::filesystem::is_regular_file(status)) {
    ThrowInputError(path, "", "the results file is not a regular file");
  }
  std::ifstream in(path);
  if (!in) return content;
  std::string line;
  // an empty file is a batch killed before its header was written: nothing is lost
  if (in.peek() == std::ifstream::traits_type::eof()) return content;
  content.exists = true;
  if (!std::getline(in, line)) ThrowInputError(path, "", "results file has no header line");
  try {
    const nlohmann::json header = nlohmann::json::parse(line);
    if (header.value("format", "") != kResultsFormat) {
      ThrowInputError(path, "format",
                      "expected '" + std::string(kResultsFormat) + "', got '" +
                          header.value("format", "") + "'");
    }
    content.input_hash = header.value("input_hash", "");
    content.header = line;
    // counts are checked integers (a float such as 1e26 is refused, never cast), at most 1e9 in
    // size, so that a merge's sum over shards cannot overflow
    const internal::JsonReader reader(path);
    if (header.contains("shard")) {
      content.shard_index = reader.Integer(header["shard"], "shard", "index");
      content.shard_count = reader.Integer(header["shard"], "shard", "count");
      if (content.shard_index < 0)
        reader.Fail("shard.index", "must be ≥ 0, got " + std::to_string(content.shard_index));
      if (content.shard_count < 1 || content.shard_index >= content.shard_count) {
        ThrowInputError(path, "shard",
                        "index " + std::to_string(content.shard_index) + " of " +
                            std::to_string(content.shard_count) + " is no shard");
      }
    }
    if (header.contains("expected")) {
      content.expected = reader.Integer(header, "", "expected");
      if (content.expected < -1)
        reader.Fail("expected",
                    "must be ≥ -1 (-1: unknown), got " + std::to_string(content.expected));
    }
  } catch (const nlohmann::json::exception&) {
    ThrowInputError(path, "", "the header line is not JSON (not a sagat results file?)");
  }
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (!VerifyChecksum(line)) {
      ++content.invalid_lines;
      continue;
    }
    try {
      const std::string id = nlohmann::json::parse(line).at("id").get<std::string>();
      content.by_id[id] = line;
    } catch (const nlohmann::json::exception&) {
      ++content.invalid_lines;
    }
  }
  return content;
}

ResultsAppender::ResultsAppender(const std::string& path, const std::string& header_json)
    : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    ThrowInputError(path, "", std::string("cannot open the results file: ") + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd_, &info) != 0)
    ThrowInputError(path, "", std::string("cannot stat: ") + std::strerror(errno));
  if (info.st_size == 0) {
    WriteAll(fd_, header_json + "\n", path_);
    ::fsync(fd_);
  } else {
    // a torn last line (a killed run) must not swallow the next result: end it
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const auto size = static_cast<long long>(in.tellg());
    if (size > 0) {
      in.seekg(size - 1);
      if (in.get() != '\n') WriteAll(fd_, "\n", path_);
    }
  }
}

ResultsAppender::~ResultsAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultsAppender::Append(const std::string& json_object) {
  WriteAll(fd_, AddChecksum(json_object) + "\n", path_);
  if (::fdatasync(fd_) != 0)
    ThrowInputError(path_, "", std::string("cannot sync: ") + std::strerror(errno));
}

size_t SortResultsFile(const std::string& path, const std::string& new_header) {
  const ResultsContent content = ReadResults(path);
  if (!content.exists) ThrowInputError(path, "", "no such results file");
  const std::string text =
      ResultsText(new_header.empty() ? content.header : new_header, content.by_id);
  if (ReadWholeFile(path, "results file") != text) WriteFileAtomically(path, text);
  return content.by_id.size();
}

size_t SetAsideResults(const std::string& path, const std::string& header,
                       const std::set<std::string>& keep, const std::string& set_aside) {
  const ResultsContent content = ReadResults(path);
  if (!content.exists) ThrowInputError(path, "", "no such results file");
  std::map<std::string, std::string> kept;
  std::vector<std::string> stale;
  for (const auto& [id, line] : content.by_id) {
    if (keep.count(id)) {
      kept.emplace(id, line);
    } else {
      stale.push_back(line);
    }
  }
  if (!stale.empty()) {
    ResultsAppender aside(set_aside, content.header);
    // without their checksums, which Append writes again
    for (const std::string& line : stale)
      aside.Append(line.substr(0, line.rfind(kChecksumKey)) + "}");
  }
  WriteFileAtomically(path, ResultsText(header, kept));
  return stale.size();
}

MergeReport MergeResultsFiles(const std::vector<std::string>& inputs, const std::string& output) {
  if (inputs.empty()) ThrowInputError("", "inputs", "no results files to merge");
  ResultsContent merged;
  MergeReport report;
  std::map<int, long long> shards;  // index → its expected results (−1 unknown)
  long long expected_total = -1;    // the batch's results (a whole batch's file)
  for (const std::string& path : inputs) {
    const ResultsContent c = ReadResults(path);
    if (!c.exists) ThrowInputError(path, "", "no such results file");
    const std::string shard =
        "shard " + std::to_string(c.shard_index) + "/" + std::to_string(c.shard_count);
    if (merged.header.empty()) {
      merged = c;
      merged.by_id.clear();
    } else if (c.input_hash != merged.input_hash) {
      ThrowInputError(path, "input_hash",
                      "'" + c.input_hash + "' differs from '" + merged.input_hash + "' of " +
                          inputs.front() + ": not shards of one batch");
    } else if (c.shard_count != merged.shard_count) {
      ThrowInputError(path, "shard",
                      shard + " is not one of the " + std::to_string(merged.shard_count) +
                          " shards of " + inputs.front());
    }
    shards.emplace(c.shard_index, c.expected);
    if (c.invalid_lines > 0) {
      report.problems.push_back(path + ": " + std::to_string(c.invalid_lines) +
                                " torn or invalid lines (checksum mismatch, CRLF or truncated) "
                                "were left out; run the shard again with --resume");
    }
    if (c.expected >= 0 && static_cast<long long>(c.by_id.size()) < c.expected) {
      report.problems.push_back(path + " (" + shard + "): " + std::to_string(c.by_id.size()) +
                                " of " + std::to_string(c.expected) + " results, " +
                                std::to_string(c.expected - c.by_id.size()) + " missing");
    }
    if (c.shard_count == 1) expected_total = c.expected;
    for (const auto& [id, line] : c.by_id) {
      const auto [it, inserted] = merged.by_id.emplace(id, line);
      if (!inserted && it->second != line)
        ThrowInputError(path, id, "conflicts with another shard's result");
    }
  }
  for (int i = 0; i < merged.shard_count; ++i) {
    if (!shards.count(i)) {
      report.problems.push_back("shard " + std::to_string(i) + "/" +
                                std::to_string(merged.shard_count) +
                                " is missing (no file given holds it)");
    }
  }
  if (expected_total >= 0 && static_cast<long long>(merged.by_id.size()) < expected_total) {
    report.problems.push_back(std::to_string(merged.by_id.size()) + " of the batch's " +
                              std::to_string(expected_total) + " results");
  }
  // the merged file is the whole batch: shard 0/1, expecting every shard's results
  nlohmann::json header = nlohmann::json::parse(merged.header);
  long long expected = static_cast<int>(shards.size()) == merged.shard_count ? 0 : -1;
  for (const auto& [index, n] : shards) expected = n < 0 || expected < 0 ? -1 : expected + n;
  header["shard"] = {{"index", 0}, {"count", 1}};
  header["expected"] = expected;
  WriteFileAtomically(output, ResultsText(header.dump(), merged.by_id));
  report.results = merged.by_id.size();
  return report;
}

}  // namespace sagat::batch
