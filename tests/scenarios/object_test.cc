#include "sagat/scenarios/object.h"

#include <fstream>
#include <functional>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/fields.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/task.h"
#include "tests/test_util.h"

namespace sagat::scenarios {
namespace {

using test::ErrorOf;
using test::Write;

const char* kMug = R"(name: mug
shape: {type: cup, radius: 0.04, height: 0.09, wall: 0.004, base: 0.006}
)";

TEST(Object, ShippedObjectsHavePositiveMassAndInertia) {
  for (const char* name : {"blue_mug", "mujoco_mug"}) {
    const auto model =
        LoadObject(std::string(SAGAT_SOURCE_DIR) + "/scenarios/objects/" + name + ".yaml");
    EXPECT_GT(model->mass.mass, 0.05) << name;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(model->mass.inertia_O);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0) << name;
    EXPECT_GT(model->geometry.cavity.CalcVolume(), 100e-6) << name;
  }
}

TEST(Object, MissingFieldNamesFileAndField) {
  const std::string path = Write("noname.yaml", "shape: {type: cup}\n");
  const std::string e = ErrorOf([&] { LoadObjectSpec(path); });
  EXPECT_NE(e.find("noname.yaml"), std::string::npos);
  EXPECT_NE(e.find("'name'"), std::string::npos);
}

TEST(Object, NanAndNegativeValuesAreRejected) {
  const std::string nan = Write("nan.yaml", std::string(kMug) + "density: .nan\n");
  EXPECT_NE(ErrorOf([&] { LoadObjectSpec(nan); }).find("density"), std::string::npos);
  const std::string negative = Write("neg.yaml", std::string(kMug) + "mass: -1\n");
  const std::string e = ErrorOf([&] { LoadObjectSpec(negative); });
  EXPECT_NE(e.find("mass"), std::string::npos);
  EXPECT_NE(e.find("-1"), std::string::npos);
}

TEST(Object, UnknownFieldIsRejected) {
  const std::string path = Write("typo.yaml", std::string(kMug) + "densty: 100\n");
  EXPECT_NE(ErrorOf([&] { LoadObjectSpec(path); }).find("densty"), std::string::npos);
}

TEST(Object, EmptyMeshIsRejected) {
  const std::string mesh = Write("empty.obj", "# no faces\nv 0 0 0\n");
  const std::string path = Write("meshobj.yaml", "name: m\nmesh: {file: " + mesh + "}\n");
  const std::string e = ErrorOf([&] { LoadObject(path); });
  EXPECT_NE(e.find("empty.obj"), std::string::npos);
  // assimp refuses a file this small; a larger one without faces has "no triangles"
  EXPECT_TRUE(e.find("no triangles") != std::string::npos ||
              e.find("cannot read the mesh") != std::string::npos)
      << e;
}

TEST(Grasp, QuaternionFarFromUnitIsRejected) {
  const std::string path = Write("g.yaml", "position: [0, 0, 0]\norientation: [0, 0, 0, 2]\n");
  const std::string e = ErrorOf([&] { LoadGraspFile(path); });
  EXPECT_NE(e.find("g.yaml"), std::string::npos);
  EXPECT_NE(e.find("orientation"), std::string::npos);
  EXPECT_NE(e.find("norm 2"), std::string::npos);
}

TEST(Task, BadGripperValueNamesTheField) {
  const std::string path = Write("t.yaml", "gripper: {grip_force: -3}\n");
  const std::string e = ErrorOf([&] { LoadTaskSpec(path); });
  EXPECT_NE(e.find("gripper.grip_force"), std::string::npos);
}

}  // namespace
}  // namespace sagat::scenarios

namespace sagat::scenarios {
namespace {

TEST(Task, ShippedPourFileEqualsTheBuiltInDefaults) {
  const TaskSpec file = LoadTaskSpec(std::string(SAGAT_SOURCE_DIR) + "/scenarios/tasks/pour.yaml");
  const TaskSpec builtin = DefaultPourTask();
  EXPECT_TRUE(file.X_WO.isApprox(builtin.X_WO, 1e-12));
  EXPECT_TRUE(file.X_WT.isApprox(builtin.X_WT, 1e-12));
  EXPECT_EQ(file.particles, builtin.particles);
  EXPECT_DOUBLE_EQ(file.gripper.grip_force, builtin.gripper.grip_force);
  EXPECT_DOUBLE_EQ(file.physics.time_step, builtin.physics.time_step);
  EXPECT_TRUE(FieldsEqual(file.target_shape, builtin.target_shape));  // the base among them
  EXPECT_DOUBLE_EQ(file.liquid.linear_damping, builtin.liquid.linear_damping);
}

}  // namespace
}  // namespace sagat::scenarios
