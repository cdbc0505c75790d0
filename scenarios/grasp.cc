#include "sagat/scenarios/grasp.h"

#include "sagat/common/error.h"
#include "sagat/common/internal/yaml_fields.h"

namespace sagat::scenarios {

using ::sagat::internal::YamlFields;

double CalcOpening(double width, const physics::GripperParams& gripper) {
  return width > 0 ? width : gripper.max_opening;
}

bool FitsGripper(double width, const physics::GripperParams& gripper) {
  return CalcOpening(width, gripper) <= gripper.max_opening + 1e-9;
}

GraspCandidate LoadGraspFile(const std::string& path) {
  const YamlFields f = YamlFields::Load(path);
  f.RejectUnknown({"id", "position", "orientation", "width", "score"});
  GraspCandidate g;
  g.id = f.String("id", g.id);
  g.X_OG = f.AsPose();
  g.width = f.Double("width", 0.0);
  if (g.width < 0) f.Fail("width", "must be ≥ 0");
  g.score = f.Double("score", 0.0);
  return g;
}

}  // namespace sagat::scenarios
