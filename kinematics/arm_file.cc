#include "sagat/kinematics/arm_file.h"

#include <sstream>
#include <string>
#include <utility>

#include "sagat/common/error.h"
#include "sagat/common/internal/yaml_fields.h"

namespace sagat::kinematics {
namespace {

using ::sagat::internal::YamlFields;

ArmJoint ReadJoint(const YamlFields& node) {
  node.RejectUnknown({"name", "a", "d", "alpha", "lower", "upper"});
  ArmJoint j;
  j.name = node.String("name");
  j.a = node.Double("a");
  j.d = node.Double("d");
  j.alpha = node.Double("alpha");
  j.lower = node.Double("lower");
  j.upper = node.Double("upper");
  if (!(j.lower < j.upper)) {
    std::ostringstream s;
    s << "must exceed lower (" << j.lower << "), got " << j.upper;
    node.Fail("upper", s.str());
  }
  return j;
}

// {position: [x, y, z], orientation: [qx, qy, qz, qw]} (orientation optional: identity), and
// nothing else.
Pose ReadArmPose(const YamlFields& parent, const std::string& key) {
  const YamlFields pose = parent.Child(key);
  pose.RejectUnknown({"position", "orientation"});
  return pose.AsPose();
}

}  // namespace

ArmModel LoadArmModel(const std::string& path) {
  const YamlFields top = YamlFields::Load(path);
  top.RejectUnknown({"name", "convention", "joints", "flange", "hand", "base", "home"});

  // the kinematics, in the one convention supported
  ArmParameters p;
  p.name = top.String("name");
  const std::string convention = top.String("convention");
  if (convention != "modified_dh") {
    top.Fail("convention", "expected 'modified_dh', got '" + convention + "'");
  }
  for (const YamlFields& joint : top.Child("joints").Elements()) {
    p.joints.push_back(ReadJoint(joint));
  }
  if (p.joints.empty()) top.Fail("joints", "an arm needs at least one joint");
  const YamlFields flange = top.Child("flange");
  flange.RejectUnknown({"d"});
  p.flange_d = flange.Double("d");

  // the hand on the flange, the base in the world, the comfortable posture
  p.X_FE = ReadArmPose(top, "hand");
  p.X_WB = ReadArmPose(top, "base");
  p.q_home = top.Numbers("home", static_cast<int>(p.joints.size()));
  try {
    return ArmModel(std::move(p));
  } catch (const InputError& e) {
    ThrowInputError(path, "", e.what());
  }
}

}  // namespace sagat::kinematics
