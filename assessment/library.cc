#include "sagat/assessment/library.h"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "sagat/assessment/internal/sha256.h"
#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"
#include "sagat/common/internal/json_fields.h"
#include "sagat/common/internal/json_reader.h"
#include "sagat/common/read_file.h"
#include "sagat/dmp/policy_io.h"
#include "sagat/scenarios/catalogue.h"

namespace sagat::assessment {
namespace {

using nlohmann::json;

using ::sagat::internal::FieldsToJson;
using ::sagat::internal::JoinField;
using ::sagat::internal::JsonReader;
using ::sagat::internal::ReadFieldsJson;

// How far a stored distribution's bins may sum from 1: the rounding of normalising a few
// hundred bins, far below any edit.
constexpr double kDistributionSumTolerance = 1e-9;

// ---- writing ----------------------------------------------------------------------------------

// Refuses numbers JSON cannot hold (they would be written as null).
double Finite(double v, const std::string& field) {
  if (!std::isfinite(v)) ThrowInputError("", field, "cannot save a number that is not finite");
  return v;
}

// A pose as "position" [x, y, z] and "rotation" [9, row-major]: the matrix itself, so that a
// loaded pose is bit-identical (a quaternion would not convert back exactly).
json PoseJson(const Pose& X, const std::string& field) {
  json j;
  const Eigen::Vector3d p = X.translation();
  j["position"] = {Finite(p.x(), field), Finite(p.y(), field), Finite(p.z(), field)};
  json r = json::array();
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) r.push_back(Finite(X.linear()(row, col), field));
  }
  j["rotation"] = r;
  return j;
}

json CameraJson(const rendering::Camera& c, const std::string& field) {
  json j{{"width", c.width},
         {"height", c.height},
         {"fx", Finite(c.fx, field)},
         {"fy", Finite(c.fy, field)},
         {"cx", Finite(c.cx, field)},
         {"cy", Finite(c.cy, field)},
         {"near", Finite(c.near, field)},
         {"far", Finite(c.far, field)}};
  const json pose = PoseJson(c.X_WC, field);
  j["position"] = pose["position"];
  j["rotation"] = pose["rotation"];
  return j;
}

json TaskJson(const TaskAffordance& e, const std::string& field) {
  if (!e.policy) ThrowInputError("", field + ".policy", "the entry has no policy");
  e.outcome_params.Validate(field + ".outcome");
  e.confidence_options.Validate(field + ".confidence");
  json j;
  j["task"] = e.task;
  j["policy"] = json::parse(dmp::PolicyToJson(*e.policy));
  j["outcome"] = FieldsToJson(e.outcome_params, field + ".outcome");
  j["confidence"] = FieldsToJson(e.confidence_options, field + ".confidence");
  // A
  json successes = json::array();
  for (size_t i = 0; i < e.successes.size(); ++i) {
    const StoredOutcome& s = e.successes[i];
    const std::string f = field + ".successes[" + std::to_string(i) + "]";
    if (s.outcome.distribution.size() != e.outcome_params.num_bins()) {
      ThrowInputError("", f + ".distribution",
                      "has " + std::to_string(s.outcome.distribution.size()) +
                          " bins, the outcome parameters give " +
                          std::to_string(e.outcome_params.num_bins()));
    }
    json d = json::array();
    for (Eigen::Index k = 0; k < s.outcome.distribution.size(); ++k)
      d.push_back(Finite(s.outcome.distribution[k], f + ".distribution"));
    json states = json::array();
    for (Eigen::Index r = 0; r < s.outcome.states.rows(); ++r) {
      for (Eigen::Index c = 0; c < s.outcome.states.cols(); ++c)
        states.push_back(Finite(s.outcome.states(r, c), f + ".states"));
    }
    successes.push_back(json{{"grasp_id", s.grasp_id},
                             {"seed", s.seed},
                             {"distribution", d},
                             {"state_dimension", s.outcome.states.cols()},
                             {"states", states}});
  }
  j["successes"] = successes;
  // R
  json ranked = json::array();
  for (size_t i = 0; i < e.ranked_grasps.size(); ++i) {
    const ExperiencedGrasp& g = e.ranked_grasps[i];
    const std::string f = field + ".ranked_grasps[" + std::to_string(i) + "]";
    json r = PoseJson(g.X_RG, f);
    r["id"] = g.id;
    r["confidence"] = Finite(g.confidence, f + ".confidence");
    r["success"] = g.success;
    ranked.push_back(r);
  }
  j["ranked_grasps"] = ranked;
  json region = PoseJson(e.training_region.X_OB, field + ".training_region");
  region["half_size"] = {Finite(e.training_region.half_size.x(), field + ".training_region"),
                         Finite(e.training_region.half_size.y(), field + ".training_region"),
                         Finite(e.training_region.half_size.z(), field + ".training_region")};
  j["training_region"] = region;
  j["threshold"] = FieldsToJson(e.threshold, field + ".threshold");
  j["camera"] = CameraJson(e.camera, field + ".camera");
  j["training_object"] = json{{"name", e.training_object.name}, {"file", e.training_object.file}};
  json replays = json::array();
  for (size_t i = 0; i < e.replays.size(); ++i) {
    const ReplaySummary& r = e.replays[i];
    replays.push_back(
        json{{"grasp_id", r.grasp_id},
             {"seed", r.seed},
             {"success", r.success},
             {"confidence", Finite(r.confidence, field + ".replays[" + std::to_string(i) + "]")},
             {"status", scenarios::StatusName(r.status)}});
  }
  j["replays"] = replays;
  j["provenance"] = json{{"demo_file", e.provenance.demo_file},
                         {"demo_checksum", e.provenance.demo_checksum},
                         {"seeds", e.provenance.seeds},
                         {"generator", e.provenance.generator},
                         {"notes", e.provenance.notes}};
  return j;
}

// ---- reading ----------------------------------------------------------------------------------

// Reads fields with errors that name the file and the dotted field path.
// the generic field reading is shared (common/internal/json_reader.h); poses are this
// format's own
class Reader : public ::sagat::internal::JsonReader {
 public:
  using JsonReader::JsonReader;

  Pose ReadPose(const json& parent, const std::string& parent_name) const {
    const Eigen::VectorXd p = Vector(parent, parent_name, "position", 3);
    const Eigen::VectorXd r = Vector(parent, parent_name, "rotation", 9);
    Pose X = Pose::Identity();
    X.translation() = p;
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) X.linear()(row, col) = r[3 * row + col];
    }
    // a rotation: orthonormal with determinant +1 (to rounding)
    const Eigen::Matrix3d R = X.linear();
    if ((R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
        R.determinant() < 0) {
      Fail(JoinField(parent_name, "rotation"), "is not a rotation matrix");
    }
    return X;
  }
};

OutcomeParams ReadOutcomeParams(const Reader& in, const json& j, const std::string& f) {
  OutcomeParams p;
  // the task features' fields are absent from libraries written before them: the defaults
  ReadFieldsJson(in, j, f, &p,
                 {"region",
                  "reference",
                  "position_unit",
                  "orientation_measure",
                  "position_bandwidth",
                  "position_range",
                  "hand_bandwidth",
                  "hand_range",
                  "area_bandwidth",
                  "area_range",
                  "orientation_bandwidth",
                  "liquid_bandwidth",
                  "clearance",
                  "clearance_measure",
                  "clearance_bandwidth",
                  "clearance_range",
                  "hand_rate",
                  "hand_rate_lag",
                  "hand_rate_bandwidth",
                  "hand_rate_range",
                  "feature_weights"});
  std::string error;
  if (!p.IsValid(&error)) in.Fail(f, error);
  return p;
}

ConfidenceOptions ReadConfidence(const Reader& in, const json& j, const std::string& f) {
  ConfidenceOptions c;
  ReadFieldsJson(in, j, f, &c, {"reference_divergence"});
  std::string error;
  if (!c.IsValid(&error)) in.Fail(f, error);
  return c;
}

ConfidenceThreshold ReadThreshold(const Reader& in, const json& j, const std::string& f) {
  ConfidenceThreshold t;
  ReadFieldsJson(in, j, f, &t, {"auc_low", "auc_high", "num_fitted"});
  // libraries written before the interval and the fitted count: their stand-ins
  if (!j.contains("auc_low")) t.auc_low = t.auc_high = t.auc;
  if (!j.contains("num_fitted")) t.num_fitted = t.num_success + t.num_failure;
  if (!(t.log_c_scale > 0)) in.Fail(JoinField(f, "log_c_scale"), "must be positive");
  if (!(t.delta >= 0)) in.Fail(JoinField(f, "delta"), "must be ≥ 0");
  // an AUC and its interval's ends are in [0, 1] and in order (a percentile bootstrap interval
  // need not hold the estimate); J = TPR − FPR in [−1, 1]
  const auto require = [&](bool ok, const char* name, double value, const char* what) {
    if (!ok) in.Fail(JoinField(f, name), std::string(what) + ", got " + JsonReader::Short(value));
  };
  require(t.auc >= 0 && t.auc <= 1, "auc", t.auc, "must lie in [0, 1]");
  require(t.auc_low >= 0 && t.auc_low <= 1, "auc_low", t.auc_low, "must lie in [0, 1]");
  require(t.auc_high >= t.auc_low && t.auc_high <= 1, "auc_high", t.auc_high,
          "must lie in [auc_low, 1]");
  require(t.youden_j >= -1 && t.youden_j <= 1, "youden_j", t.youden_j, "must lie in [-1, 1]");
  require(t.l2 >= 0, "l2", t.l2, "must be ≥ 0");
  require(t.num_success >= 0, "num_success", t.num_success, "must be ≥ 0");
  require(t.num_failure >= 0, "num_failure", t.num_failure, "must be ≥ 0");
  require(t.iterations >= 0, "iterations", t.iterations, "must be ≥ 0");
  require(t.num_fitted >= 0, "num_fitted", t.num_fitted, "must be ≥ 0");
  return t;
}

rendering::Camera ReadCamera(const Reader& in, const json& j, const std::string& f) {
  in.RejectUnknown(
      j, f, {"width", "height", "fx", "fy", "cx", "cy", "near", "far", "position", "rotation"});
  rendering::Camera c;
  c.width = in.Integer(j, f, "width");
  c.height = in.Integer(j, f, "height");
  c.fx = in.Number(j, f, "fx");
  c.fy = in.Number(j, f, "fy");
  c.cx = in.Number(j, f, "cx");
  c.cy = in.Number(j, f, "cy");
  c.near = in.Number(j, f, "near");
  c.far = in.Number(j, f, "far");
  c.X_WC = in.ReadPose(j, f);
  std::string error;
  if (!c.IsValid(&error)) in.Fail(f, error);
  return c;
}

TaskAffordance ReadTask(const Reader& in, const json& j, const std::string& f,
                        const std::string& key) {
  in.RejectUnknown(
      j, f,
      {"task", "policy", "outcome", "confidence", "successes", "ranked_grasps", "training_region",
       "threshold", "camera", "training_object", "replays", "provenance"});
  TaskAffordance e;
  e.task = in.String(j, f, "task");
  if (e.task != key)
    in.Fail(JoinField(f, "task"), "is '" + e.task + "' under the key '" + key + "'");
  // π
  const json& policy = in.Object(j, f, "policy");
  try {
    e.policy = dmp::PolicyFromJson(policy.dump(), "");
  } catch (const InputError& err) {
    in.Fail(JoinField(f, "policy"), err.what());
  }
  e.outcome_params = ReadOutcomeParams(in, in.Object(j, f, "outcome"), JoinField(f, "outcome"));
  e.confidence_options =
      ReadConfidence(in, in.Object(j, f, "confidence"), JoinField(f, "confidence"));
  // A
  const json& successes = in.Array(j, f, "successes");
  for (size_t i = 0; i < successes.size(); ++i) {
    const std::string g = JoinField(f, "successes") + "[" + std::to_string(i) + "]";
    const json& s = successes[i];
    in.RejectUnknown(s, g, {"grasp_id", "seed", "distribution", "state_dimension", "states"});
    StoredOutcome stored;
    stored.grasp_id = in.String(s, g, "grasp_id");
    stored.seed = in.Unsigned(s, g, "seed");
    stored.outcome.distribution = in.Vector(s, g, "distribution", e.outcome_params.num_bins());
    for (Eigen::Index k = 0; k < stored.outcome.distribution.size(); ++k) {
      if (!(stored.outcome.distribution[k] > 0))
        in.Fail(JoinField(g, "distribution"), "entry " + std::to_string(k) + " is not positive");
    }
    // α is a distribution: its bins sum to 1 (to rounding)
    const double total = stored.outcome.distribution.sum();
    if (!(std::abs(total - 1) <= kDistributionSumTolerance)) {
      in.Fail(JoinField(g, "distribution"),
              "sums to " + JsonReader::Short(total) + ", not 1 (a distribution)");
    }
    const int d = in.Integer(s, g, "state_dimension");
    if (d != StateDimension(e.outcome_params))
      in.Fail(JoinField(g, "state_dimension"),
              "expected " + std::to_string(StateDimension(e.outcome_params)));
    const Eigen::VectorXd flat = in.Vector(s, g, "states", -1);
    if (flat.size() % d != 0)
      in.Fail(JoinField(g, "states"), "its length is not a multiple of " + std::to_string(d));
    stored.outcome.states.resize(flat.size() / d, d);
    for (Eigen::Index r = 0; r < stored.outcome.states.rows(); ++r)
      stored.outcome.states.row(r) = flat.segment(r * d, d).transpose();
    e.successes.push_back(std::move(stored));
  }
  // R
  const json& ranked = in.Array(j, f, "ranked_grasps");
  for (size_t i = 0; i < ranked.size(); ++i) {
    const std::string g = JoinField(f, "ranked_grasps") + "[" + std::to_string(i) + "]";
    in.RejectUnknown(ranked[i], g, {"id", "position", "rotation", "confidence", "success"});
    ExperiencedGrasp r;
    r.id = in.String(ranked[i], g, "id");
    r.X_RG = in.ReadPose(ranked[i], g);
    r.confidence = in.Number(ranked[i], g, "confidence");
    if (!(r.confidence >= 0))
      in.Fail(JoinField(g, "confidence"), "must be ≥ 0, got " + JsonReader::Short(r.confidence));
    r.success = in.Bool(ranked[i], g, "success");
    e.ranked_grasps.push_back(std::move(r));
  }
  // G*, δ, camera, object, replays, provenance
  const std::string rf = JoinField(f, "training_region");
  const json& region = in.Object(j, f, "training_region");
  in.RejectUnknown(region, rf, {"position", "rotation", "half_size"});
  e.training_region.X_OB = in.ReadPose(region, rf);
  e.training_region.half_size = in.Vector(region, rf, "half_size", 3);
  std::string error;
  if (!e.training_region.IsValid(&error)) in.Fail(rf, error);
  e.threshold = ReadThreshold(in, in.Object(j, f, "threshold"), JoinField(f, "threshold"));
  e.camera = ReadCamera(in, in.Object(j, f, "camera"), JoinField(f, "camera"));
  const json& object = in.Object(j, f, "training_object");
  in.RejectUnknown(object, JoinField(f, "training_object"), {"name", "file"});
  e.training_object.name = in.String(object, JoinField(f, "training_object"), "name");
  e.training_object.file = in.String(object, JoinField(f, "training_object"), "file");
  const json& replays = in.Array(j, f, "replays");
  for (size_t i = 0; i < replays.size(); ++i) {
    const std::string g = JoinField(f, "replays") + "[" + std::to_string(i) + "]";
    in.RejectUnknown(replays[i], g, {"grasp_id", "seed", "success", "confidence", "status"});
    ReplaySummary r;
    r.grasp_id = in.String(replays[i], g, "grasp_id");
    r.seed = in.Unsigned(replays[i], g, "seed");
    r.success = in.Bool(replays[i], g, "success");
    r.confidence = in.Number(replays[i], g, "confidence");
    if (!(r.confidence >= 0))
      in.Fail(JoinField(g, "confidence"), "must be ≥ 0, got " + JsonReader::Short(r.confidence));
    const std::string status = in.String(replays[i], g, "status");
    if (!scenarios::ParseStatus(status, &r.status)) {
      in.Fail(JoinField(g, "status"), "'" + status + "' is not a rollout status");
    }
    e.replays.push_back(std::move(r));
  }
  const std::string pf = JoinField(f, "provenance");
  const json& provenance = in.Object(j, f, "provenance");
  in.RejectUnknown(provenance, pf, {"demo_file", "demo_checksum", "seeds", "generator", "notes"});
  e.provenance.demo_file = in.String(provenance, pf, "demo_file");
  e.provenance.demo_checksum = in.String(provenance, pf, "demo_checksum");
  const json& seeds = in.Array(provenance, pf, "seeds");
  for (size_t i = 0; i < seeds.size(); ++i)
    e.provenance.seeds.push_back(
        in.UnsignedValue(seeds[i], JoinField(pf, "seeds") + "[" + std::to_string(i) + "]"));
  e.provenance.generator = in.String(provenance, pf, "generator");
  e.provenance.notes = in.String(provenance, pf, "notes");
  return e;
}

std::string Checksum(const json& content) { return internal::Sha256Text(content.dump()); }

}  // namespace

std::vector<Outcome> TaskAffordance::outcomes() const {
  std::vector<Outcome> out;
  out.reserve(successes.size());
  for (const StoredOutcome& s : successes) out.push_back(s.outcome);
  return out;
}

bool operator==(const TaskAffordance& a, const TaskAffordance& b) {
  auto same_pose = [](const Pose& x, const Pose& y) { return x.matrix() == y.matrix(); };
  if (a.task != b.task || a.policy.has_value() != b.policy.has_value()) return false;
  if (a.policy && !(a.policy->spec() == b.policy->spec())) return false;
  if (!(a.outcome_params == b.outcome_params) || !(a.confidence_options == b.confidence_options))
    return false;
  if (a.successes.size() != b.successes.size()) return false;
  for (size_t i = 0; i < a.successes.size(); ++i) {
    const StoredOutcome &x = a.successes[i], &y = b.successes[i];
    if (x.grasp_id != y.grasp_id || x.seed != y.seed || !(x.outcome == y.outcome)) return false;
  }
  if (a.ranked_grasps.size() != b.ranked_grasps.size()) return false;
  for (size_t i = 0; i < a.ranked_grasps.size(); ++i) {
    const ExperiencedGrasp &x = a.ranked_grasps[i], &y = b.ranked_grasps[i];
    if (x.id != y.id || !same_pose(x.X_RG, y.X_RG) || x.confidence != y.confidence ||
        x.success != y.success)
      return false;
  }
  if (!same_pose(a.training_region.X_OB, b.training_region.X_OB) ||
      a.training_region.half_size != b.training_region.half_size)
    return false;
  if (!(a.threshold == b.threshold)) return false;
  if (!FieldsEqual(a.camera, b.camera)) return false;
  if (a.training_object.name != b.training_object.name ||
      a.training_object.file != b.training_object.file)
    return false;
  if (a.replays.size() != b.replays.size()) return false;
  for (size_t i = 0; i < a.replays.size(); ++i) {
    const ReplaySummary &x = a.replays[i], &y = b.replays[i];
    if (x.grasp_id != y.grasp_id || x.seed != y.seed || x.success != y.success ||
        x.confidence != y.confidence || x.status != y.status)
      return false;
  }
  const Provenance &p = a.provenance, &q = b.provenance;
  return p.demo_file == q.demo_file && p.demo_checksum == q.demo_checksum && p.seeds == q.seeds &&
         p.generator == q.generator && p.notes == q.notes;
}

const TaskAffordance& Library::task(const std::string& name) const {
  const auto it = tasks.find(name);
  if (it != tasks.end()) return it->second;
  std::string names;
  for (const auto& [key, entry] : tasks) names += (names.empty() ? "" : ", ") + key;
  ThrowInputError(
      file, "tasks." + name,
      "the library has no task '" + name + "' (it has: " + (names.empty() ? "none" : names) + ")");
}

std::string LibraryToJson(const Library& library) {
  json tasks = json::object();
  for (const auto& [key, entry] : library.tasks) {
    const std::string field = "tasks." + key;
    if (entry.task != key)
      ThrowInputError(library.file, field + ".task",
                      "is '" + entry.task + "' under the key '" + key + "'");
    tasks[key] = TaskJson(entry, field);
  }
  const json content{{"tasks", tasks}};
  // keys come out sorted: checksum, content, format
  json root = json::object();
  root["format"] = kLibraryFormat;
  root["checksum"] = Checksum(content);
  root["content"] = content;
  return root.dump(1) + "\n";
}

Library LibraryFromJson(const std::string& text, const std::string& file) {
  const Reader in(file);
  const json root = ::sagat::internal::ParseJson(text, file);
  if (!root.is_object()) in.Fail("", "expected a JSON object");
  in.RejectUnknown(root, "", {"format", "checksum", "content"});
  // the format first, so that other files get a clear message
  const std::string format = in.String(root, "", "format");
  if (format != kLibraryFormat) {
    in.Fail("format", "expected '" + std::string(kLibraryFormat) + "', got '" + format +
                          "' (a library of another version or not a library)");
  }
  const std::string checksum = in.String(root, "", "checksum");
  const json& content = in.Object(root, "", "content");
  const std::string actual = Checksum(content);
  if (checksum != actual) {
    in.Fail("checksum", "does not match the content (the file was edited or damaged): file says " +
                            checksum + ", content gives " + actual);
  }
  Library library;
  library.file = file;
  in.RejectUnknown(content, "content", {"tasks"});
  const json& tasks = in.Object(content, "content", "tasks");
  for (const auto& [key, value] : tasks.items()) {
    const std::string field = "content.tasks." + key;
    if (!value.is_object()) in.Fail(field, "expected an object");
    library.tasks.emplace(key, ReadTask(in, value, field, key));
  }
  return library;
}

void SaveLibrary(const std::string& path, const Library& library) {
  std::string text;
  try {
    text = LibraryToJson(library);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  WriteFileAtomically(path, text);
}

Library LoadLibrary(const std::string& path) {
  return LibraryFromJson(ReadWholeFile(path, "the library file"), path);
}

Library LoadCatalogueLibrary(const std::string& name_or_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return LoadLibrary(name_or_path);
  const std::string dir = scenarios::ScenariosDir() + "/libraries";
  const fs::path shipped = fs::path(dir) / (name_or_path + ".json");
  if (fs::is_regular_file(shipped, ec)) return LoadLibrary(shipped.string());
  ThrowInputError("", "library",
                  "'" + name_or_path + "' is neither a library file nor a library of " + dir);
}

}  // namespace sagat::assessment
