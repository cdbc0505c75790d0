#include "sagat/experiments/config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "sagat/assessment/library.h"
#include "sagat/common/error.h"
#include "sagat/common/internal/yaml_fields.h"
#include "sagat/scenarios/candidates.h"
#include "sagat/scenarios/catalogue.h"

namespace sagat::experiments {
namespace {

namespace fs = std::filesystem;
using ::sagat::internal::YamlFields;

std::string Resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

std::string Str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Range ReadRange(const YamlFields& f, const std::string& key, Range fallback) {
  if (!f.Has(key)) return fallback;
  const YAML::Node n = f.node()[key];
  if (!n.IsSequence() || n.size() != 2) f.Fail(key, "expected [lo, hi]");
  Range r;
  try {
    r.lo = n[0].as<double>();
    r.hi = n[1].as<double>();
  } catch (const YAML::Exception&) {
    f.Fail(key, "expected two numbers, got [" + n[0].Scalar() + ", " + n[1].Scalar() + "]");
  }
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || r.lo > r.hi) {
    f.Fail(key, "expected finite lo ≤ hi, got [" + Str(r.lo) + ", " + Str(r.hi) + "]");
  }
  return r;
}

std::vector<std::string> ReadNames(const YamlFields& f, const std::string& key) {
  if (!f.Has(key)) f.Fail(key, "missing");
  const YAML::Node n = f.node()[key];
  std::vector<std::string> names;
  if (n.IsScalar()) {
    names.push_back(n.Scalar());
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsScalar() || n[i].Scalar().empty()) {
        f.Fail(key + "[" + std::to_string(i) + "]", "expected a name");
      }
      names.push_back(n[i].Scalar());
    }
  } else {
    f.Fail(key, "expected a name or a list of names");
  }
  if (names.empty()) f.Fail(key, "the list is empty");
  return names;
}

}  // namespace

void CheckExperimentConfig(const ExperimentConfig& c) {
  std::string error;
  if (c.IsValid(&error)) return;
  const size_t colon = error.find(':');
  ThrowInputError(c.file, error.substr(0, colon), error.substr(colon + 2));
}

bool ExperimentConfig::IsValid(std::string* error) const {
  auto fail = [&](const std::string& field, const std::string& detail) {
    if (error) *error = field + ": " + detail;
    return false;
  };
  const PerturbationRanges& p = perturbations;
  if (candidates_in_region < 1)
    return fail("candidates.in_region", "must be ≥ 1, got " + std::to_string(candidates_in_region));
  if (max_sample < candidates_in_region) {
    return fail("candidates.max_sample",
                "must be ≥ candidates.in_region, got " + std::to_string(max_sample));
  }
  if (trials < 1 || trials > kMaxTrials) {
    return fail("trials", "must be in [1, " + std::to_string(kMaxTrials) + "], got " +
                              std::to_string(trials));
  }
  if (max_sample > scenarios::kMaxSampledCandidates) {
    return fail("candidates.max_sample", "must be ≤ " +
                                             std::to_string(scenarios::kMaxSampledCandidates) +
                                             ", got " + std::to_string(max_sample));
  }
  if (random_orders < 1)
    return fail("random_orders", "must be ≥ 1, got " + std::to_string(random_orders));
  if (!(particle_scale > 0 && particle_scale <= 1)) {
    return fail("particle_scale", "must be in (0, 1], got " + Str(particle_scale));
  }
  if (!(p.friction.lo > 0))
    return fail("perturbations.friction", "μ must be positive, got " + Str(p.friction.lo));
  if (!(p.fill.lo > 0 && p.fill.hi <= 2)) {
    return fail("perturbations.fill",
                "factors must lie in (0, 2], got [" + Str(p.fill.lo) + ", " + Str(p.fill.hi) + "]");
  }
  if (!(p.position_noise >= 0 && p.position_noise <= 0.02)) {
    return fail("perturbations.position_noise_mm",
                "must be in [0, 20], got " + Str(p.position_noise * 1e3));
  }
  if (!(p.rotation_noise >= 0 && p.rotation_noise <= M_PI / 6)) {
    return fail("perturbations.rotation_noise_deg",
                "must be in [0, 30], got " + Str(p.rotation_noise * 180 / M_PI));
  }
  if (!(p.target_offset >= 0 && p.target_offset <= 0.1)) {
    return fail("perturbations.target_offset_mm",
                "must be in [0, 100], got " + Str(p.target_offset * 1e3));
  }
  if (seeds.empty()) return fail("seeds", "no seed");
  for (size_t i = 0; i < seeds.size(); ++i) {
    if (std::find(seeds.begin(), seeds.begin() + i, seeds[i]) != seeds.begin() + i) {
      return fail("seeds[" + std::to_string(i) + "]",
                  "seed " + std::to_string(seeds[i]) + " is listed twice");
    }
  }
  if (objects.empty()) return fail("objects", "no object");
  if (tasks.empty()) return fail("tasks", "no task");
  return true;
}

ExperimentConfig LoadExperimentConfig(const std::string& path, const std::string& scenarios_dir) {
  const YamlFields f = YamlFields::Load(path);
  f.RejectUnknown({"name", "library", "objects", "tasks", "seed", "seeds", "replicates",
                   "candidates", "trials", "random_orders", "particle_scale", "pictures",
                   "perturbations", "objects_dir", "tasks_dir"});
  const std::string dir = fs::path(path).parent_path().string();
  ExperimentConfig c;
  c.file = path;
  c.name = f.String("name", fs::path(path).stem().string());
  c.library = Resolve(f.String("library"), dir);
  if (!fs::exists(c.library)) f.Fail("library", c.library + ": no such file");
  c.objects_dir =
      f.Has("objects_dir") ? Resolve(f.String("objects_dir"), dir) : scenarios_dir + "/objects";
  c.tasks_dir = f.Has("tasks_dir") ? Resolve(f.String("tasks_dir"), dir) : scenarios_dir + "/tasks";
  if (f.Has("seed") + f.Has("seeds") + f.Has("replicates") > 1)
    f.Fail("seeds", "give one of seed, seeds and replicates");
  auto read_seed = [&](const YAML::Node& n, const std::string& field) {
    try {
      return n.as<uint64_t>();
    } catch (const YAML::Exception&) {
      f.Fail(field, "expected a non-negative integer, got '" + n.Scalar() + "'");
    }
  };
  if (f.Has("seed")) c.seeds = {read_seed(f.node()["seed"], "seed")};
  if (f.Has("seeds")) {
    const YAML::Node n = f.node()["seeds"];
    if (!n.IsSequence() || n.size() == 0) f.Fail("seeds", "expected a non-empty list of seeds");
    c.seeds.clear();
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string field = "seeds[" + std::to_string(i) + "]";
      c.seeds.push_back(read_seed(n[i], field));
    }
  }
  if (f.Has("replicates")) {
    const int k = f.Int("replicates", 1);
    if (k < 1 || k > 1000) f.Fail("replicates", "must be in [1, 1000], got " + std::to_string(k));
    c.seeds.clear();
    for (int i = 1; i <= k; ++i) c.seeds.push_back(static_cast<uint64_t>(i));
  }
  if (f.Has("candidates")) {
    const YamlFields cand = f.Child("candidates");
    cand.RejectUnknown({"in_region", "max_sample"});
    c.candidates_in_region = cand.Int("in_region", c.candidates_in_region);
    c.max_sample = cand.Int("max_sample", std::max(c.max_sample, 10 * c.candidates_in_region));
  }
  c.trials = f.Int("trials", c.trials);
  c.random_orders = f.Int("random_orders", c.random_orders);
  c.particle_scale = f.Double("particle_scale", c.particle_scale);
  c.pictures = f.Bool("pictures", c.pictures);
  if (f.Has("perturbations")) {
    const YamlFields p = f.Child("perturbations");
    p.RejectUnknown(
        {"friction", "fill", "position_noise_mm", "rotation_noise_deg", "target_offset_mm"});
    PerturbationRanges& r = c.perturbations;
    r.friction = ReadRange(p, "friction", r.friction);
    r.fill = ReadRange(p, "fill", r.fill);
    r.position_noise = p.Double("position_noise_mm", r.position_noise * 1e3) * 1e-3;
    r.rotation_noise = p.Double("rotation_noise_deg", r.rotation_noise * 180 / M_PI) * M_PI / 180;
    r.target_offset = p.Double("target_offset_mm", r.target_offset * 1e3) * 1e-3;
  }

  // tasks: names or files; each must be in the library
  const assessment::Library library = assessment::LoadLibrary(c.library);
  c.tasks = ReadNames(f, "tasks");
  for (size_t i = 0; i < c.tasks.size(); ++i) {
    const std::string field = "tasks[" + std::to_string(i) + "]";
    if (fs::exists(Resolve(c.tasks[i], dir))) c.tasks[i] = Resolve(c.tasks[i], dir);
    std::string name;
    try {
      name = scenarios::ResolveTask(c.tasks[i], c.tasks_dir).name;
    } catch (const InputError& e) {
      f.Fail(field, "'" + c.tasks[i] + "': " + e.what());
    }
    if (!library.tasks.count(name))
      f.Fail(field, "'" + name + "' is not in the library " + c.library);
  }

  // objects: "novel" is every catalogue object but the library's training objects
  const std::vector<std::string> names = ReadNames(f, "objects");
  if (names.size() == 1 && names[0] == "novel") {
    std::set<std::string> training;
    for (const auto& [task, entry] : library.tasks) training.insert(entry.training_object.name);
    for (const std::string& file : scenarios::ListObjectFiles(c.objects_dir)) {
      const std::string name = fs::path(file).stem().string();
      if (training.count(name)) continue;
      c.objects.push_back(name);
      c.object_files.push_back(file);
    }
  } else {
    for (size_t i = 0; i < names.size(); ++i) {
      try {
        c.object_files.push_back(scenarios::ResolveObjectFile(names[i], c.objects_dir));
      } catch (const InputError& e) {
        f.Fail("objects[" + std::to_string(i) + "]", "'" + names[i] + "': " + e.what());
      }
      c.objects.push_back(names[i]);
    }
  }
  CheckExperimentConfig(c);
  return c;
}

std::string DescribeSeeds(const ExperimentConfig& config) {
  std::string text = config.seeds.size() == 1 ? "seed " : "seeds ";
  for (size_t i = 0; i < config.seeds.size(); ++i)
    text += (i ? ", " : "") + std::to_string(config.seeds[i]);
  return text;
}

ExperimentConfig MakeQuick(ExperimentConfig c) {
  c.quick = true;
  if (c.objects.size() > 2) {
    c.objects.resize(2);
    c.object_files.resize(2);
  }
  c.tasks.resize(1);
  c.seeds.resize(1);
  c.candidates_in_region = std::min(c.candidates_in_region, 6);
  c.trials = std::min(c.trials, 3);
  c.random_orders = std::min(c.random_orders, 50);
  c.particle_scale = std::min(c.particle_scale, 0.5);
  return c;
}

}  // namespace sagat::experiments
