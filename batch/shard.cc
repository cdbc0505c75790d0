#include "sagat/batch/shard.h"

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "sagat/common/error.h"

namespace sagat::batch {
namespace {

// A whole number written as all of `text` (decimal digits only, or one leading '-').
// @throws std::invalid_argument otherwise.
int WholeNumber(const std::string& text) {
  const bool negative = !text.empty() && text[0] == '-';
  const std::optional<long> n = internal::ParseWholeNumber(negative ? text.substr(1) : text);
  if (!n) throw std::invalid_argument(text);
  return static_cast<int>(negative ? -*n : *n);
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

namespace {

// The environment a FindShard reads, and its strict number parsing.
class ShardEnvironment {
 public:
  explicit ShardEnvironment(const EnvironmentReader& getenv)
      : read_(getenv ? getenv : [](const char* name) { return std::getenv(name); }) {}

  // The variable's text; nullptr when unset, or set to `unset_value` (a scheduler's "not an
  // array job").
  const char* Text(const char* name, const char* unset_value = nullptr) const {
    const char* value = read_(name);
    if (value != nullptr && unset_value != nullptr && std::string(value) == unset_value)
      return nullptr;
    return value;
  }

  // The variable as a whole number ≥ min; `fallback` when unset.
  long Number(const char* name, long fallback, long min = 0) const {
    const char* value = Text(name);
    if (value == nullptr) return fallback;
    const std::optional<long> n = internal::ParseWholeNumber(value);
    if (!n || *n < min) {
      ThrowInputError("", name,
                      "expected a whole number ≥ " + std::to_string(min) + ", got '" + value + "'");
    }
    return *n;
  }

 private:
  EnvironmentReader read_;
};

// The index (and the count, if the scheduler gives one; 0 if not) of one scheduler's array.
struct ArrayIndex {
  std::string variable;  // the index variable, e.g. "SGE_TASK_ID"
  std::string origin;    // how the index was computed, for messages
  long index = 0;
  long count = 0;
  std::string count_origin;
};

std::vector<ArrayIndex> FindArrayIndices(const ShardEnvironment& env) {
  std::vector<ArrayIndex> found;
  if (env.Text("SLURM_ARRAY_TASK_ID") != nullptr) {
    const long id = env.Number("SLURM_ARRAY_TASK_ID", 0);
    const long min = env.Number("SLURM_ARRAY_TASK_MIN", 0);
    found.push_back({"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN", id - min,
                     env.Number("SLURM_ARRAY_TASK_COUNT", 0, 1), "SLURM_ARRAY_TASK_COUNT"});
  }
  if (env.Text("SGE_TASK_ID", "undefined") != nullptr) {
    const long id = env.Number("SGE_TASK_ID", 0, 1);
    const long first =
        env.Text("SGE_TASK_FIRST", "undefined") ? env.Number("SGE_TASK_FIRST", 1, 1) : 1;
    const long step =
        env.Text("SGE_TASK_STEPSIZE", "undefined") ? env.Number("SGE_TASK_STEPSIZE", 1, 1) : 1;
    if ((id - first) % step != 0) {
      ThrowInputError("", "SGE_TASK_ID",
                      "'" + std::to_string(id) + "' is not SGE_TASK_FIRST " +
                          std::to_string(first) + " plus a multiple of SGE_TASK_STEPSIZE " +
                          std::to_string(step));
    }
    long count = 0;
    if (env.Text("SGE_TASK_LAST", "undefined") != nullptr) {
      count = (env.Number("SGE_TASK_LAST", 0, first) - first) / step + 1;
    }
    found.push_back({"SGE_TASK_ID", "(SGE_TASK_ID − SGE_TASK_FIRST) / SGE_TASK_STEPSIZE",
                     (id - first) / step, count, "SGE_TASK_LAST"});
  }
  if (env.Text("LSB_JOBINDEX", "0") != nullptr) {
    found.push_back(
        {"LSB_JOBINDEX", "LSB_JOBINDEX − 1", env.Number("LSB_JOBINDEX", 1, 1) - 1, 0, ""});
  }
  for (const char* pbs : {"PBS_ARRAY_INDEX", "PBS_ARRAYID"}) {
    if (env.Text(pbs) != nullptr) found.push_back({pbs, pbs, env.Number(pbs, 0), 0, ""});
  }
  if (env.Text("JOB_COMPLETION_INDEX") != nullptr) {
    found.push_back({"JOB_COMPLETION_INDEX", "JOB_COMPLETION_INDEX",
                     env.Number("JOB_COMPLETION_INDEX", 0), 0, ""});
  }
  return found;
}

}  // namespace

namespace internal {

std::optional<long> ParseWholeNumber(const std::string& text) {
  if (text.empty() || text.size() > 9) return std::nullopt;
  long n = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    n = 10 * n + (c - '0');
  }
  return n;
}

}  // namespace internal

Shard FindShard(const std::string& option, const EnvironmentReader& getenv, int shards) {
  if (!option.empty()) {
    if (shards > 0) ThrowInputError("", "--shards", "give --shard i/n or --shards n, not both");
    return ParseShard(option);
  }
  if (shards < 0) ThrowInputError("", "--shards", "must be ≥ 1, got " + std::to_string(shards));
  const ShardEnvironment env(getenv);
  const std::vector<ArrayIndex> found = FindArrayIndices(env);
  if (found.size() > 1) {
    ThrowInputError("", found[1].variable,
                    "set together with " + found[0].variable +
                        ": two schedulers' array indices; unset one, or give --shard i/n");
  }
  if (found.empty()) {
    if (shards > 0) {
      ThrowInputError("", "--shards",
                      "needs a job array's index (SLURM_ARRAY_TASK_ID, SGE_TASK_ID, LSB_JOBINDEX, "
                      "PBS_ARRAY_INDEX, PBS_ARRAYID or JOB_COMPLETION_INDEX); none is set");
    }
    return {};
  }
  const ArrayIndex& array = found[0];
  // the count: --shards, else SAGAT_SHARDS, else the scheduler's; two given must agree
  long count = array.count;
  std::string count_origin = array.count_origin;
  const long given = shards > 0 ? shards : env.Number("SAGAT_SHARDS", 0, 1);
  const std::string given_origin = shards > 0 ? "--shards" : "SAGAT_SHARDS";
  if (given > 0) {
    if (array.count > 0 && array.count != given) {
      ThrowInputError("", given_origin,
                      std::to_string(given) + " differs from the " + std::to_string(array.count) +
                          " shards " + array.count_origin + " says");
    }
    count = given;
    count_origin = given_origin;
  }
  if (count == 0) {
    // a Slurm array without its count stays the whole batch, as before
    if (array.variable == "SLURM_ARRAY_TASK_ID") return {};
    ThrowInputError("", array.variable,
                    "the array gives no shard count: pass --shards N or set SAGAT_SHARDS");
  }
  if (array.index < 0 || array.index >= count) {
    ThrowInputError("", array.variable,
                    "shard index " + std::to_string(array.index) + " (" + array.origin +
                        ", from '" + env.Text(array.variable.c_str()) + "') is not in 0.." +
                        std::to_string(count - 1) + " (" + std::to_string(count) + " shards from " +
                        count_origin + ")");
  }
  Shard shard;
  shard.index = static_cast<int>(array.index);
  shard.count = static_cast<int>(count);
  shard.origin = array.variable == "SLURM_ARRAY_TASK_ID" && count_origin == array.count_origin
                     ? "SLURM_ARRAY_TASK_ID/COUNT"
                     : array.variable + " of " + count_origin;
  return shard;
}

std::string ShardPath(const std::string& out, const Shard& shard) {
  if (shard.count == 1) return out;
  const std::filesystem::path p(out);
  const std::string name = p.stem().string() + ".shard-" + std::to_string(shard.index) + "-of-" +
                           std::to_string(shard.count) + p.extension().string();
  return (p.parent_path() / name).string();
}

ResumeState PrepareResume(const std::string& out, const std::string& input_hash,
                          const std::vector<WorkItem>& work, bool resume, bool allow_changed_inputs,
                          const RunAgainPredicate& run_again) {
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
  state.inputs_changed = state.existing.exists && state.existing.input_hash != input_hash;
  for (const WorkItem& item : work) {
    const auto held = state.existing.by_id.find(item.id);
    if (held == state.existing.by_id.end()) {
      state.todo.push_back(item);
    } else if (run_again && run_again(held->second, state.inputs_changed)) {
      ++state.again;
      state.todo.push_back(item);
    } else {
      ++state.already;
    }
  }
  return state;
}

}  // namespace sagat::batch
