#include "sagat/batch/results_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <sys/stat.h>

#include "sagat/common/atomic_file.h"
#include "sagat/common/checksum.h"
#include "sagat/common/error.h"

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

size_t SortResultsFile(const std::string& path) {
  const ResultsContent content = ReadResults(path);
  if (!content.exists) ThrowInputError(path, "", "no such results file");
  std::string text = content.header + "\n";
  for (const auto& [id, line] : content.by_id) text += line + "\n";
  WriteFileAtomically(path, text);
  return content.by_id.size();
}

size_t MergeResultsFiles(const std::vector<std::string>& inputs, const std::string& output) {
  if (inputs.empty()) ThrowInputError("", "inputs", "no results files to merge");
  ResultsContent merged;
  for (const std::string& path : inputs) {
    const ResultsContent c = ReadResults(path);
    if (!c.exists) ThrowInputError(path, "", "no such results file");
    if (merged.header.empty()) {
      merged.header = c.header;
      merged.input_hash = c.input_hash;
    } else if (c.input_hash != merged.input_hash) {
      ThrowInputError(path, "input_hash",
                      "'" + c.input_hash + "' differs from '" + merged.input_hash + "' of " +
                          inputs.front() + ": not shards of one batch");
    }
    for (const auto& [id, line] : c.by_id) {
      const auto [it, inserted] = merged.by_id.emplace(id, line);
      if (!inserted && it->second != line)
        ThrowInputError(path, id, "conflicts with another shard's result");
    }
  }
  std::string text = merged.header + "\n";
  for (const auto& [id, line] : merged.by_id) text += line + "\n";
  WriteFileAtomically(output, text);
  return merged.by_id.size();
}

}  // namespace sagat::batch
