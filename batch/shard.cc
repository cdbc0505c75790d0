#include "batch/shard.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "common/error.h"

namespace sagat::batch {
namespace {

// A whole number written as all of `text`. @throws std::invalid_argument otherwise.
int WholeNumber(const std::string& text) {
  size_t used = 0;
  const int n = std::stoi(text, &used);
  if (used != text.size()) throw std::invalid_argument(text);
  return n;
}

}  // namespace

Shard ParseShard(const std::string& text, const std::string& what) {
  Shard s;
  s.origin = what;
  const size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no '/'");
    s.index = WholeNumber(text.substr(0, slash));
    s.count = WholeNumber(text.substr(slash + 1));
  } catch (const std::exception&) {
    ThrowInputError("", what, "expected i/n (e.g. 0/8), got '" + text + "'");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) {
    ThrowInputError("", what, "need 0 ≤ i < n, got '" + text + "'");
  }
  return s;
}

Shard FindShard(const std::string& option, const EnvironmentReader& getenv) {
  if (!option.empty()) return ParseShard(option);
  const EnvironmentReader read =
      getenv ? getenv : [](const char* name) { return std::getenv(name); };
  const char* id = read("SLURM_ARRAY_TASK_ID");
  const char* count = read("SLURM_ARRAY_TASK_COUNT");
  if (id == nullptr || count == nullptr) return {};
  const char* min = read("SLURM_ARRAY_TASK_MIN");
  const std::string what = "SLURM_ARRAY_TASK_ID/COUNT";
  int index = 0;
  try {
    index = WholeNumber(id) - (min ? WholeNumber(min) : 0);
  } catch (const std::exception&) {
    ThrowInputError("", what,
                    std::string("expected whole numbers, got SLURM_ARRAY_TASK_ID '") + id +
                        "', SLURM_ARRAY_TASK_MIN '" + (min ? min : "") + "'");
  }
  return ParseShard(std::to_string(index) + "/" + count, what);
}

std::string ShardPath(const std::string& out, const Shard& shard) {
  if (shard.count == 1) return out;
  const std::filesystem::path p(out);
  const std::string name = p.stem().string() + ".shard-" + std::to_string(shard.index) + "-of-" +
                           std::to_string(shard.count) + p.extension().string();
  return (p.parent_path() / name).string();
}

ResumeState PrepareResume(const std::string& out, const std::string& input_hash,
                          const std::vector<WorkItem>& work, bool resume,
                          bool allow_changed_inputs) {
  ResumeState state;
  state.existing = ReadResults(out);
  if (state.existing.exists) {
    if (!resume) {
      ThrowInputError(out, "",
                      "results exist; pass --resume to continue them, or choose another --out");
    }
    if (state.existing.input_hash != input_hash && !allow_changed_inputs) {
      ThrowInputError(out, "input_hash",
                      "'" + state.existing.input_hash + "' differs from the inputs' '" +
                          input_hash +
                          "': the jobs or a file they name changed; pass --allow-changed-inputs "
                          "to resume anyway");
    }
  }
  for (const WorkItem& item : work) {
    if (state.existing.by_id.count(item.id)) {
      ++state.already;
    } else {
      state.todo.push_back(item);
    }
  }
  return state;
}

}  // namespace sagat::batch
