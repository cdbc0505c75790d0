#include "sagat/dmp/policy_io.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "sagat/common/atomic_file.h"
#include "sagat/common/error.h"
#include "sagat/common/internal/json_reader.h"
#include "sagat/common/read_file.h"

namespace sagat::dmp {
namespace {

using nlohmann::json;

const char* const kFormat = "sagat-dmp-policy";
const char* const kWeightRows[] = {"x", "y", "z", "rx", "ry", "rz"};

json PoseJson(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return json{{"position", {p.x(), p.y(), p.z()}}, {"orientation", {q.x(), q.y(), q.z(), q.w()}}};
}

// Reads fields with errors that name the file and the dotted field path.
// the generic field reading is shared (common/internal/json_reader.h); poses are this
// format's own
class Reader : public ::sagat::internal::JsonReader {
 public:
  using JsonReader::JsonReader;

  void ReadPose(const json& root, const std::string& key, Eigen::Vector3d* p,
                Eigen::Quaterniond* q) const {
    const json& pose = Field(root, "", key);
    *p = Vector(pose, key, "position", 3);
    const Eigen::VectorXd c = Vector(pose, key, "orientation", 4);
    Eigen::Quaterniond raw = QuaternionFromXyzw(c[0], c[1], c[2], c[3]);
    // keep the bits of a quaternion that is already unit, so that files round-trip exactly
    if (std::abs(raw.norm() - 1.0) > 1e-15) {
      try {
        raw = CheckedUnitQuaternion(raw, "");
      } catch (const InputError& e) {
        Fail(key + ".orientation", e.what());
      }
    }
    *q = raw;
  }
};

}  // namespace

std::string PolicyToJson(const DmpPolicy& policy) {
  const DmpPolicySpec& s = policy.spec();
  json weights = json::object();
  for (int r = 0; r < 6; ++r) {
    json row = json::array();
    for (int c = 0; c < s.weights.cols(); ++c) row.push_back(s.weights(r, c));
    weights[kWeightRows[r]] = row;
  }
  json amplitude = json::array();
  for (int r = 0; r < 6; ++r) amplitude.push_back(s.amplitude[r]);
  const json j = {
      {"format", kFormat},
      {"version", kPolicyFormatVersion},
      {"type", DmpKindName(s.kind)},
      {"parameters",
       {{"alpha_z", s.gains.alpha_z},
        {"beta_z", s.gains.beta_z},
        {"alpha_g", s.gains.alpha_g},
        {"alpha_x", s.gains.alpha_x},
        {"tau", s.tau},
        {"start_rest", s.start_rest},
        {"basis_width", s.basis_width},
        {"num_basis", policy.num_basis()}}},
      {"start", PoseJson(s.p_start, s.q_start)},
      {"goal", PoseJson(s.p_goal, s.q_goal)},
      {"amplitude", amplitude},
      {"weights", weights},
      {"demo",
       {{"path", s.demo.path},
        {"checksum", s.demo.checksum},
        {"num_samples", s.demo.num_samples},
        {"duration", s.demo.duration}}},
      {"fit",
       {{"ridge", s.ridge},
        {"smoothing_half_window", s.smoothing_half_window},
        {"smoothing_degree", s.smoothing_degree}}},
  };
  return j.dump(2) + "\n";
}

DmpPolicy PolicyFromJson(const std::string& text, const std::string& file) {
  const Reader in(file);
  const json root = ::sagat::internal::ParseJson(text, file);
  if (!root.is_object()) in.Fail("", "expected a JSON object");
  // format and version first, so that other files get a clear message
  const std::string format = in.String(root, "", "format");
  if (format != kFormat)
    in.Fail("format", "expected '" + std::string(kFormat) + "', got '" + format + "'");
  const int version = in.Integer(root, "", "version");
  if (version != kPolicyFormatVersion) {
    in.Fail("version", "unsupported version " + std::to_string(version) + " (this build reads " +
                           std::to_string(kPolicyFormatVersion) + ")");
  }
  in.RejectUnknown(root, "",
                   {"format", "version", "type", "parameters", "start", "goal", "amplitude",
                    "weights", "demo", "fit"});
  DmpPolicySpec s;
  const std::string type = in.String(root, "", "type");
  if (type == "discrete") {
    s.kind = DmpKind::kDiscrete;
  } else if (type == "rhythmic") {
    s.kind = DmpKind::kRhythmic;
  } else {
    in.Fail("type", "expected 'discrete' or 'rhythmic', got '" + type + "'");
  }
  const json& p = in.Field(root, "", "parameters");
  in.RejectUnknown(
      p, "parameters",
      {"alpha_z", "beta_z", "alpha_g", "alpha_x", "tau", "start_rest", "basis_width", "num_basis"});
  for (const char* pose : {"start", "goal"}) {
    if (root.contains(pose)) in.RejectUnknown(root[pose], pose, {"position", "orientation"});
  }
  s.gains.alpha_z = in.Number(p, "parameters", "alpha_z");
  s.gains.beta_z = in.Number(p, "parameters", "beta_z");
  s.gains.alpha_g = in.Number(p, "parameters", "alpha_g");
  s.gains.alpha_x = in.Number(p, "parameters", "alpha_x");
  s.tau = in.Number(p, "parameters", "tau");
  // written since the DMP learnt to wait through a demonstrated rest; older files have none
  s.start_rest = p.contains("start_rest") ? in.Number(p, "parameters", "start_rest") : 0.0;
  s.basis_width = in.Number(p, "parameters", "basis_width");
  const int num_basis = in.Integer(p, "parameters", "num_basis");
  if (num_basis < 2 || num_basis > 1000) {
    in.Fail("parameters.num_basis", std::to_string(num_basis) + " is not in [2, 1000]");
  }
  in.ReadPose(root, "start", &s.p_start, &s.q_start);
  in.ReadPose(root, "goal", &s.p_goal, &s.q_goal);
  s.amplitude = in.Vector(root, "", "amplitude", 6);
  const json& w = in.Field(root, "", "weights");
  in.RejectUnknown(w, "weights", std::vector<std::string>(kWeightRows, kWeightRows + 6));
  s.weights.resize(6, num_basis);
  for (int r = 0; r < 6; ++r) s.weights.row(r) = in.Vector(w, "weights", kWeightRows[r], num_basis);
  const json& demo = in.Field(root, "", "demo");
  in.RejectUnknown(demo, "demo", {"path", "checksum", "num_samples", "duration"});
  s.demo.path = in.String(demo, "demo", "path");
  s.demo.checksum = in.String(demo, "demo", "checksum");
  s.demo.num_samples = in.Integer(demo, "demo", "num_samples");
  s.demo.duration = in.Number(demo, "demo", "duration");
  const json& fit = in.Field(root, "", "fit");
  in.RejectUnknown(fit, "fit", {"ridge", "smoothing_half_window", "smoothing_degree"});
  s.ridge = in.Number(fit, "fit", "ridge");
  s.smoothing_half_window = in.Integer(fit, "fit", "smoothing_half_window");
  s.smoothing_degree = in.Integer(fit, "fit", "smoothing_degree");
  // the remaining checks (positive gains, amplitudes, ...) are the policy's own
  try {
    return DmpPolicy(std::move(s));
  } catch (const InputError& e) {
    in.Fail("", e.what());
  }
}

void SavePolicy(const std::string& path, const DmpPolicy& policy) {
  WriteFileAtomically(path, PolicyToJson(policy));
}

DmpPolicy LoadPolicy(const std::string& path) {
  return PolicyFromJson(ReadWholeFile(path, "policy file"), path);
}

}  // namespace sagat::dmp
