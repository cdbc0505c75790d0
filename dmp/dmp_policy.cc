#include "sagat/dmp/dmp_policy.h"

#include <cmath>
#include <sstream>

#include "sagat/common/error.h"
#include "sagat/common/fields.h"
#include "sagat/dmp/internal/basis.h"

namespace sagat::dmp {
namespace {

void CheckGains(const DmpGains& gains) {
  std::string error;
  if (!gains.IsValid(&error)) ThrowInputError("", "parameters", error);
}

void CheckUnit(const Eigen::Quaterniond& q, const std::string& field) {
  // throws InputError naming the field if not finite or not unit within the tolerance
  CheckedUnitQuaternion(q, field);
}

}  // namespace

const char* DmpKindName(DmpKind kind) {
  return kind == DmpKind::kDiscrete ? "discrete" : "rhythmic";
}

bool DmpGains::IsValid(std::string* error) const {
  std::ostringstream why;
  auto positive = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0)) why << name << " = " << v << " must be finite and > 0; ";
  };
  positive(alpha_z, "alpha_z");
  positive(beta_z, "beta_z");
  positive(alpha_g, "alpha_g");
  positive(alpha_x, "alpha_x");
  if (why.str().empty()) return true;
  if (error != nullptr) *error = why.str().substr(0, why.str().size() - 2);
  return false;
}

bool operator==(const DemoProvenance& a, const DemoProvenance& b) { return FieldsEqual(a, b); }

bool operator==(const DmpPolicySpec& a, const DmpPolicySpec& b) { return FieldsEqual(a, b); }

DmpPolicy::DmpPolicy(DmpPolicySpec spec) : spec_(std::move(spec)) {
  CheckGains(spec_.gains);
  auto require = [](bool ok, const char* field, const auto& value, const char* what) {
    if (ok) return;
    std::ostringstream detail;
    detail << value << " " << what;
    ThrowInputError("", field, detail.str());
  };
  require(std::isfinite(spec_.tau) && spec_.tau > 0, "parameters.tau", spec_.tau,
          "must be finite and > 0");
  require(std::isfinite(spec_.start_rest) && spec_.start_rest >= 0 && spec_.start_rest < spec_.tau,
          "parameters.start_rest", spec_.start_rest, "must be finite, >= 0 and < tau");
  require(spec_.kind == DmpKind::kDiscrete || spec_.start_rest == 0, "parameters.start_rest",
          spec_.start_rest, "must be 0 for a rhythmic policy");
  require(std::isfinite(spec_.basis_width) && spec_.basis_width > 0, "parameters.basis_width",
          spec_.basis_width, "must be finite and > 0");
  require(spec_.weights.rows() == 6 && spec_.weights.cols() >= 2, "weights",
          std::to_string(spec_.weights.rows()) + " x " + std::to_string(spec_.weights.cols()),
          "weights; expected 6 x N with N >= 2");
  require(spec_.weights.allFinite(), "weights", "a weight", "is not finite");
  require(spec_.amplitude.allFinite() && (spec_.amplitude.array() > 0).all(), "amplitude",
          spec_.amplitude.transpose(), "must be finite and > 0");
  require(spec_.p_start.allFinite(), "start.position", spec_.p_start.transpose(), "is not finite");
  require(spec_.p_goal.allFinite(), "goal.position", spec_.p_goal.transpose(), "is not finite");
  CheckUnit(spec_.q_start, "start.orientation");
  CheckUnit(spec_.q_goal, "goal.orientation");
}

double DmpPolicy::demo_time_scale() const {
  return spec_.kind == DmpKind::kDiscrete ? spec_.tau : 2.0 * M_PI * spec_.tau;
}

Eigen::Matrix<double, 6, 1> DmpPolicy::CalcForcing(double phase) const {
  const Eigen::MatrixXd& w = spec_.weights;
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
  const double factor =
      internal::VisitBasis(spec_.kind, num_basis(), spec_.basis_width, spec_.gains.alpha_x, phase,
                           [&](int i, double psi) { sum += psi * w.col(i); });
  return factor * spec_.amplitude.cwiseProduct(sum);
}

Pose DefaultGoal(const DmpPolicy& policy, const Pose& X_WE_start) {
  const DmpPolicySpec& s = policy.spec();
  const Eigen::Quaterniond q_start(X_WE_start.rotation());
  const Eigen::Quaterniond q_rel = s.q_goal * s.q_start.conjugate();
  return MakePose(X_WE_start.translation() + (s.p_goal - s.p_start), q_rel * q_start);
}

Pose ApplyOffset(const Pose& X_WG, const Pose& X_offset) {
  const Eigen::Quaterniond q(X_WG.rotation());
  const Eigen::Quaterniond dq(X_offset.rotation());
  return MakePose(X_WG.translation() + X_offset.translation(), dq * q);
}

}  // namespace sagat::dmp
