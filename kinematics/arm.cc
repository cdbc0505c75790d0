#include "sagat/kinematics/arm.h"

#include <cmath>
#include <set>
#include <sstream>
#include <utility>

#include "sagat/common/error.h"

namespace sagat::kinematics {
namespace {

bool IsFinitePose(const Pose& X) { return X.matrix().allFinite(); }

// Throws InputError for `field` of the arm named `arm`: "field 'F': arm 'A': detail".
[[noreturn]] void Refuse(const std::string& arm, const std::string& field,
                         const std::string& detail) {
  ThrowInputError("", field, "arm '" + arm + "': " + detail);
}

void CheckJointPositions(const ArmModel& arm, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != arm.num_joints()) {
    std::ostringstream s;
    s << "expected " << arm.num_joints() << " joint positions, got " << q.size();
    Refuse(arm.name(), "q", s.str());
  }
  if (!q.allFinite()) Refuse(arm.name(), "q", "joint positions must be finite");
}

}  // namespace

ArmModel::ArmModel(ArmParameters parameters) : parameters_(std::move(parameters)) {
  const ArmParameters& p = parameters_;
  const std::string& arm = p.name;
  // the joints: named once, finite, with a non-empty range
  if (p.joints.empty()) Refuse(arm, "joints", "an arm needs at least one joint");
  std::set<std::string> names;
  for (size_t i = 0; i < p.joints.size(); ++i) {
    const ArmJoint& j = p.joints[i];
    const std::string field = "joints[" + std::to_string(i) + "]";
    if (j.name.empty()) Refuse(arm, field + ".name", "a joint needs a name");
    if (!names.insert(j.name).second)
      Refuse(arm, field + ".name", "repeated name '" + j.name + "'");
    if (!std::isfinite(j.a) || !std::isfinite(j.d) || !std::isfinite(j.alpha)) {
      Refuse(arm, field, "joint '" + j.name + "': a, d and alpha must be finite");
    }
    if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || !(j.lower < j.upper)) {
      std::ostringstream s;
      s << "joint '" << j.name << "': limits must be finite with lower < upper, got [" << j.lower
        << ", " << j.upper << "]";
      Refuse(arm, field, s.str());
    }
  }
  // the flange, the hand and the base
  if (!std::isfinite(p.flange_d)) Refuse(arm, "flange.d", "must be finite");
  if (!IsFinitePose(p.X_FE)) Refuse(arm, "hand", "pose must be finite");
  if (!IsFinitePose(p.X_WB)) Refuse(arm, "base", "pose must be finite");
  // the home posture, within the limits
  if (p.q_home.size() != num_joints()) {
    std::ostringstream s;
    s << "expected " << num_joints() << " joint positions, got " << p.q_home.size();
    Refuse(arm, "home", s.str());
  }
  for (int i = 0; i < num_joints(); ++i) {
    const ArmJoint& j = p.joints[i];
    if (!(p.q_home[i] >= j.lower && p.q_home[i] <= j.upper)) {
      std::ostringstream s;
      s << j.name << " = " << p.q_home[i] << " rad is outside [" << j.lower << ", " << j.upper
        << "]";
      Refuse(arm, "home", s.str());
    }
  }
}

Eigen::VectorXd ArmModel::lower_limits() const {
  Eigen::VectorXd v(num_joints());
  for (int i = 0; i < num_joints(); ++i) v[i] = parameters_.joints[i].lower;
  return v;
}

Eigen::VectorXd ArmModel::upper_limits() const {
  Eigen::VectorXd v(num_joints());
  for (int i = 0; i < num_joints(); ++i) v[i] = parameters_.joints[i].upper;
  return v;
}

ArmModel ArmModel::WithBase(const Pose& X_WB) const {
  ArmParameters p = parameters_;
  p.X_WB = X_WB;
  return ArmModel(std::move(p));
}

std::vector<Pose> CalcArmFrames(const ArmModel& arm, const Eigen::Ref<const Eigen::VectorXd>& q) {
  CheckJointPositions(arm, q);
  std::vector<Pose> frames;
  frames.reserve(arm.num_joints() + 3);
  // the base, then each joint: RotX(α) · TransX(a) · RotZ(q) · TransZ(d)
  Pose X_WJ = arm.X_WB();
  frames.push_back(X_WJ);
  for (int i = 0; i < arm.num_joints(); ++i) {
    const ArmJoint& j = arm.joints()[i];
    Pose step = Pose::Identity();
    step.rotate(Eigen::AngleAxisd(j.alpha, Eigen::Vector3d::UnitX()));
    step.translate(Eigen::Vector3d(j.a, 0, 0));
    step.rotate(Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()));
    step.translate(Eigen::Vector3d(0, 0, j.d));
    X_WJ = X_WJ * step;
    frames.push_back(X_WJ);
  }
  // the flange along the last joint's z, then the hand
  const Pose X_WF = X_WJ * Eigen::Translation3d(0, 0, arm.flange_d());
  frames.push_back(X_WF);
  frames.push_back(X_WF * arm.X_FE());
  return frames;
}

Pose CalcForwardKinematics(const ArmModel& arm, const Eigen::Ref<const Eigen::VectorXd>& q) {
  return CalcArmFrames(arm, q).back();
}

}  // namespace sagat::kinematics
