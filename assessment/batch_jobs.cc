#include "sagat/assessment/batch_jobs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sagat/assessment/internal/sha256.h"
#include "sagat/assessment/scoring.h"
#include "sagat/common/error.h"
#include "sagat/common/internal/json_reader.h"
#include "sagat/common/pose.h"
#include "sagat/common/read_file.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/scenarios/catalogue.h"
#include "sagat/scenarios/fill.h"

namespace sagat::assessment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Reads the fields of one job line.
class JobReader {
 public:
  JobReader(const std::string& path, int line, const json& j, const CatalogueDirs& catalogue)
      : path_(path),
        line_(line),
        j_(j),
        catalogue_(catalogue),
        folder_(fs::path(path).parent_path()) {}

  std::string Field(const std::string& key) const {
    return "line " + std::to_string(line_) + ": " + key;
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    ThrowInputError(path_, Field(key), what);
  }

  void CheckKnown(const json& object, const std::string& prefix,
                  const std::vector<std::string>& known) const {
    for (const auto& [key, value] : object.items()) {
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        Fail(prefix + key, "unknown field (known: " + list + ")");
      }
    }
  }

  std::string Text(const json& object, const std::string& key, const std::string& field) const {
    if (!object.contains(key)) Fail(field, "missing");
    if (!object[key].is_string() || object[key].get<std::string>().empty()) {
      Fail(field, "expected a non-empty string, got " + object[key].dump());
    }
    return object[key].get<std::string>();
  }

  // An integer in [min, max] (by default an int's range: a count never wraps).
  int64_t Integer(const json& object, const std::string& key, const std::string& field,
                  int64_t fallback, int64_t min,
                  int64_t max = std::numeric_limits<int>::max()) const {
    if (!object.contains(key)) return fallback;
    return IntegerValue(object[key], field, min, max);
  }
  int64_t IntegerValue(const json& v, const std::string& field, int64_t min, int64_t max) const {
    if (!v.is_number_integer()) Fail(field, "expected an integer, got " + v.dump());
    if (v.is_number_unsigned() &&
        v.get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
      Fail(field, "must be ≤ " + std::to_string(max) + ", got " + v.dump());
    }
    const int64_t value = v.get<int64_t>();
    if (value < min)
      Fail(field, "must be ≥ " + std::to_string(min) + ", got " + std::to_string(value));
    if (value > max)
      Fail(field, "must be ≤ " + std::to_string(max) + ", got " + std::to_string(value));
    return value;
  }

  // A path relative to the jobs file's folder; with `catalogue_dir`, a name looks there too.
  std::string ResolveFile(const std::string& key, const std::string& value,
                          const std::string& catalogue_dir) const {
    fs::path p(value);
    if (p.is_relative()) p = folder_ / p;
    if (fs::is_regular_file(p)) return p.lexically_normal().string();
    if (!catalogue_dir.empty()) {
      const fs::path named = fs::path(catalogue_dir) / (value + ".yaml");
      if (fs::is_regular_file(named)) return named.string();
      Fail(key, "'" + value + "' is neither a file nor a name in " + catalogue_dir);
    }
    Fail(key, "no such file '" + p.string() + "'");
  }

  // The job, or one job per seed of "seeds" (named "<id>-s<seed>").
  std::vector<BatchJob> Read() const {
    if (!j_.is_object()) Fail("", "expected a JSON object, got " + j_.dump());
    CheckKnown(
        j_, "",
        {"id", "object", "task", "library", "candidates", "seed", "seeds", "particles", "faults"});
    BatchJob job;
    job.line = line_;
    job.id = Text(j_, "id", "id");
    if (job.id.find('/') != std::string::npos)
      Fail("id", "must not contain '/', got '" + job.id + "'");
    job.object = ResolveFile("object", Text(j_, "object", "object"), catalogue_.objects);
    job.task = ResolveFile("task", Text(j_, "task", "task"), catalogue_.tasks);
    job.library = ResolveFile("library", Text(j_, "library", "library"), "");
    job.seed = static_cast<uint64_t>(
        Integer(j_, "seed", "seed", 1, 0, std::numeric_limits<int64_t>::max()));
    job.particles = static_cast<int>(Integer(j_, "particles", "particles", -1, 0));
    job.candidates = ReadCandidateSource();
    ReadFaults(&job);
    if (!j_.contains("seeds")) return {job};
    if (j_.contains("seed")) Fail("seeds", "give either 'seed' or 'seeds', not both");
    const json& seeds = j_["seeds"];
    if (!seeds.is_array() || seeds.empty())
      Fail("seeds", "expected a non-empty list of integers ≥ 0, got " + seeds.dump());
    std::vector<BatchJob> jobs;
    std::set<int64_t> seen;
    for (size_t i = 0; i < seeds.size(); ++i) {
      const std::string field = "seeds[" + std::to_string(i) + "]";
      const int64_t seed = IntegerValue(seeds[i], field, 0, std::numeric_limits<int64_t>::max());
      if (!seen.insert(seed).second) Fail(field, "duplicate seed " + std::to_string(seed));
      BatchJob one = job;
      one.seed = static_cast<uint64_t>(seed);
      one.id = job.id + "-s" + std::to_string(seed);
      jobs.push_back(std::move(one));
    }
    return jobs;
  }

 private:
  CandidateSource ReadCandidateSource() const {
    CandidateSource source;
    if (!j_.contains("candidates") || !j_["candidates"].is_object()) {
      Fail("candidates",
           "missing or not an object ({\"file\": F} or {\"sample\": N, \"seed\": S})");
    }
    const json& c = j_["candidates"];
    CheckKnown(
        c, "candidates.",
        {"file", "format", "tool_offset", "detector_frame", "closing_axis", "sample", "seed"});
    if (!c.contains("file")) {
      for (const char* key : {"format", "tool_offset", "detector_frame", "closing_axis"}) {
        if (c.contains(key)) Fail(std::string("candidates.") + key, "only with 'file'");
      }
      source.sample = static_cast<int>(Integer(c, "sample", "candidates.sample", 0, 1));
      if (source.sample == 0) Fail("candidates", "give 'file' or 'sample' (≥ 1)");
      source.sample_seed = static_cast<uint64_t>(
          Integer(c, "seed", "candidates.seed", 1, 0, std::numeric_limits<int64_t>::max()));
      return source;
    }
    if (c.contains("sample")) Fail("candidates", "give either 'file' or 'sample', not both");
    source.file = ResolveFile("candidates.file", Text(c, "file", "candidates.file"), "");
    if (c.contains("format")) {
      try {
        source.format = scenarios::ParseCandidateFormat(Text(c, "format", "candidates.format"),
                                                        Field("candidates.format"));
      } catch (const InputError& e) {
        ThrowInputError(path_, Field("candidates.format"), e.what());
      }
    }
    // the detector conventions, as sagat candidates --tool-offset, --detector-frame, ...
    if (c.contains("tool_offset")) {
      const json& v = c["tool_offset"];
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        Fail("candidates.tool_offset", "expected a number (m), got " + v.dump());
      source.import.tool_offset = v.get<double>();
    }
    if (c.contains("detector_frame")) {
      const json& v = c["detector_frame"];
      Vector7d pose;
      bool ok = v.is_array() && v.size() == 7;
      for (size_t k = 0; ok && k < 7; ++k) {
        ok = v[k].is_number();
        if (ok) pose[static_cast<int>(k)] = v[k].get<double>();
      }
      if (!ok)
        Fail("candidates.detector_frame", "expected [x, y, z, qx, qy, qz, qw], got " + v.dump());
      try {
        source.import.X_OD = PoseFromXyzQxyzw(pose, "");
      } catch (const InputError& e) {
        Fail("candidates.detector_frame", e.what());
      }
    }
    if (c.contains("closing_axis")) {
      const json& v = c["closing_axis"];
      if (!v.is_string() || (v.get<std::string>() != "x" && v.get<std::string>() != "y"))
        Fail("candidates.closing_axis", "expected \"x\" or \"y\", got " + v.dump());
      source.import.closing_axis = v.get<std::string>()[0];
    }
    return source;
  }

  void ReadFaults(BatchJob* job) const {
    if (j_.contains("faults")) {
      if (!j_["faults"].is_object())
        Fail("faults", "expected {candidate id: fault}, got " + j_["faults"].dump());
      for (const auto& [id, value] : j_["faults"].items()) {
        if (!value.is_string()) Fail("faults." + id, "expected a string, got " + value.dump());
        job->faults[id] =
            scenarios::ParseInjectedFault(value.get<std::string>(), path_, Field("faults." + id));
      }
    }
  }

  const std::string& path_;
  int line_;
  const json& j_;
  const CatalogueDirs& catalogue_;
  fs::path folder_;
};

}  // namespace

std::vector<BatchJob> ReadJobs(const std::string& path, const CatalogueDirs& catalogue) {
  std::ifstream in(path);
  if (!in) ThrowInputError(path, "", "cannot open the jobs file");
  std::vector<BatchJob> jobs;
  std::set<std::string> ids;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const size_t first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    const json j = ::sagat::internal::ParseJson(text, path, "line " + std::to_string(line));
    for (BatchJob& job : JobReader(path, line, j, catalogue).Read()) {
      job.text = text;
      if (!ids.insert(job.id).second) {
        ThrowInputError(path, "line " + std::to_string(line) + ": id",
                        "duplicate job id '" + job.id + "'");
      }
      jobs.push_back(std::move(job));
    }
  }
  if (jobs.empty()) ThrowInputError(path, "", "no job in the file");
  return jobs;
}

BatchPlan PlanBatch(const std::string& jobs_path, const std::vector<BatchJob>& jobs) {
  BatchPlan plan;
  std::string hashed = "sagat.batch/1\n" + ReadWholeFile(jobs_path, "jobs file");
  std::string job_hashed;  // the current job's line and files
  auto hash_file = [&](const std::string& path) {
    const std::string text = "\n--- " + fs::path(path).filename().string() + "\n" +
                             ReadWholeFile(path, "a file " + jobs_path + " names");
    hashed += text;
    job_hashed += text;
  };
  // each file is loaded once, however many jobs name it (a library is megabytes in memory, a
  // mesh object is voxelised on loading)
  std::map<std::string, std::shared_ptr<const scenarios::ObjectModel>> objects;
  std::map<std::string, std::shared_ptr<const Library>> libraries;
  std::map<std::string, scenarios::TaskSpec> tasks;
  for (const BatchJob& spec : jobs) {
    const std::string where = "line " + std::to_string(spec.line) + " (job '" + spec.id + "')";
    BatchPlan::Job job;
    job.spec = spec;
    try {
      auto& object = objects[spec.object];
      if (!object) object = scenarios::LoadObject(spec.object);
      job.object = object;
      auto task = tasks.find(spec.task);
      if (task == tasks.end())
        task = tasks.emplace(spec.task, scenarios::LoadTaskSpec(spec.task)).first;
      job.task = task->second;
      job.task = scenarios::WithFill(*job.object, job.task, {spec.particles, 0});
      auto& library = libraries[spec.library];
      if (!library) library = std::make_shared<const Library>(LoadLibrary(spec.library));
      job.library = library;
      job.entry = &job.library->task(job.task.name);
      if (!spec.candidates.file.empty()) {
        const scenarios::CandidateSet set = scenarios::ReadCandidates(
            spec.candidates.file, spec.candidates.format, spec.candidates.import, &job.rejected);
        if (!set.object.empty() && set.object != job.object->spec.name) {
          ThrowInputError(
              spec.candidates.file, "object",
              "the candidates are for '" + set.object + "', not '" + job.object->spec.name + "'");
        }
        job.candidates = set.candidates;
      } else {
        scenarios::CandidateOptions options;
        options.num_candidates = spec.candidates.sample;
        job.candidates = scenarios::SampleAntipodalCandidates(*job.object, job.task, options,
                                                              spec.candidates.sample_seed);
      }
    } catch (const InputError& e) {
      ThrowInputError(jobs_path, where, e.what());
    }
    job_hashed = "sagat.job/1\n" + spec.id + "\n" + spec.text;
    hash_file(spec.object);
    if (!job.object->spec.mesh_path.empty()) hash_file(job.object->spec.mesh_path);
    hash_file(spec.task);
    hash_file(spec.library);
    if (!spec.candidates.file.empty()) hash_file(spec.candidates.file);
    const std::string digest = internal::Sha256Text(job_hashed);  // "sha256:<64 hex>"
    job.input_hash = digest.substr(digest.find(':') + 1, 16);
    const size_t j = plan.jobs.size();
    std::set<std::string> ids;
    auto add = [&](bool rejected, size_t index, const std::string& candidate) {
      if (!ids.insert(candidate).second) {
        ThrowInputError(jobs_path, where, "duplicate candidate id '" + candidate + "'");
      }
      plan.items.push_back({j, rejected, index, spec.id + "/" + candidate});
    };
    for (size_t i = 0; i < job.candidates.size(); ++i) add(false, i, job.candidates[i].id);
    for (size_t i = 0; i < job.rejected.size(); ++i) add(true, i, job.rejected[i].id);
    plan.jobs.push_back(std::move(job));
  }
  // the library entries point into the libraries, which the shared_ptrs keep in place
  std::sort(plan.items.begin(), plan.items.end(),
            [](const BatchPlan::Item& a, const BatchPlan::Item& b) { return a.id < b.id; });
  plan.input_hash = internal::Sha256Text(hashed);
  return plan;
}

namespace {

class BatchWorker : public batch::Worker {
 public:
  BatchWorker(const BatchPlan& plan, const BatchOptions& options,
              std::shared_ptr<scenarios::SceneCache> scenes)
      : plan_(plan), options_(options), scenes_(std::move(scenes)) {}

  batch::ItemResult Evaluate(const batch::WorkItem& work) override {
    const BatchPlan::Item& item = plan_.items.at(work.index);
    const BatchPlan::Job& job = plan_.jobs[item.job];
    json j;
    std::string candidate;
    scenarios::RolloutStatus status = scenarios::RolloutStatus::kInvalidCandidate;
    if (item.rejected) {
      const scenarios::RejectedCandidate& r = job.rejected[item.index];
      candidate = r.id;
      j["status"] = scenarios::StatusName(status);
      j["message"] = r.message;
    } else {
      const scenarios::GraspCandidate& grasp = job.candidates[item.index];
      candidate = grasp.id;
      const auto fault = job.spec.faults.find(grasp.id);
      EvaluationLimits limits;
      limits.timeout_s = options_.timeout_s;
      if (fault != job.spec.faults.end()) limits.fault = fault->second;
      const uint64_t seed = job.spec.seed;  // the job's scene
      try {
        const CandidateEvaluation e = Scorer(item.job).Evaluate(grasp, seed, {}, limits);
        status = e.status();
        j = json::parse(EvaluationToJson(e, false));
      } catch (const std::runtime_error& e) {
        // the machinery failed for this candidate (a renderer, an injected exception): its
        // result, and the batch goes on; a broken invariant (std::logic_error) ends the batch
        status = scenarios::RolloutStatus::kError;
        j = json::object();
        j["status"] = scenarios::StatusName(status);
        j["message"] = e.what();
        j["seed"] = seed;
      }
    }
    j["id"] = item.id;
    j["job"] = job.spec.id;
    j["job_hash"] = job.input_hash;
    j["candidate"] = candidate;
    return {item.id, j.dump(), scenarios::IsFailure(status)};
  }

 private:
  const CandidateScorer& Scorer(size_t job_index) {
    auto& scorer = scorers_[job_index];
    if (!scorer) {
      const BatchPlan::Job& job = plan_.jobs[job_index];
      scorer = std::make_unique<CandidateScorer>(*job.object, job.task, *job.entry->policy,
                                                 job.entry, &view_, scenes_.get(), job_index);
    }
    return *scorer;
  }

  const BatchPlan& plan_;
  BatchOptions options_;
  std::shared_ptr<scenarios::SceneCache> scenes_;  // shared by the threads, one scene per job
  rendering::CameraView view_;                     // this thread's OSMesa context
  std::map<size_t, std::unique_ptr<CandidateScorer>> scorers_;
};

}  // namespace

batch::WorkerFactory MakeBatchWorkerFactory(const BatchPlan& plan, const BatchOptions& options) {
  // the work goes job by job (items are sorted by id), so a few scenes suffice
  auto scenes = std::make_shared<scenarios::SceneCache>(8);
  return [&plan, options, scenes] { return std::make_unique<BatchWorker>(plan, options, scenes); };
}

std::vector<batch::WorkItem> SelectWork(const BatchPlan& plan, int shard, int num_shards,
                                        const std::set<std::string>& done) {
  SAGAT_DEMAND(num_shards >= 1 && shard >= 0 && shard < num_shards);
  std::vector<batch::WorkItem> work;
  for (size_t k = 0; k < plan.items.size(); ++k) {
    if (static_cast<int>(k % static_cast<size_t>(num_shards)) != shard) continue;
    if (done.count(plan.items[k].id)) continue;
    work.push_back({k, plan.items[k].id});
  }
  return work;
}

}  // namespace sagat::assessment
