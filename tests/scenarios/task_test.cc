#include "sagat/scenarios/task.h"

#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/trajectory.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/policy_rollout.h"
#include "tests/test_util.h"

namespace sagat::scenarios {
namespace {

const std::string kTasks = std::string(SAGAT_SOURCE_DIR) + "/scenarios/tasks/";

using test::ErrorOf;
using test::Write;

TEST(Task, ShippedFilesHaveTheirKindCameraAndDemonstration) {
  for (const auto& [name, kind] : {std::pair{"pour", TaskKind::kPour},
                                   {"shake", TaskKind::kShake},
                                   {"handover", TaskKind::kHandover}}) {
    const TaskSpec task = LoadTaskSpec(kTasks + name + ".yaml");
    EXPECT_EQ(task.kind, kind) << name;
    EXPECT_EQ(task.name, name);
    EXPECT_NE(task.camera_file.find(std::string("cameras/") + name + ".yaml"), std::string::npos);
    EXPECT_NE(task.policy.demo.find(std::string("demos/") + name + ".csv"), std::string::npos);
    EXPECT_NO_THROW(LoadGraspFile(task.policy.grasp)) << name;
    EXPECT_NE(task.policy.object.find("blue_mug.yaml"), std::string::npos);
  }
}

TEST(Task, ShippedPourFileKeepsTheBuiltInGoalCameraAndThresholds) {
  const TaskSpec file = LoadTaskSpec(kTasks + "pour.yaml");
  const TaskSpec builtin = DefaultPourTask();
  EXPECT_EQ(file.policy.goal_frame, builtin.policy.goal_frame);
  EXPECT_TRUE(file.policy.goal.isApprox(builtin.policy.goal, 1e-12));
  EXPECT_TRUE(file.camera.X_WC.isApprox(builtin.camera.X_WC, 1e-12));
  EXPECT_DOUBLE_EQ(file.camera.fx, builtin.camera.fx);
  EXPECT_DOUBLE_EQ(file.pour.min_in_target, builtin.pour.min_in_target);
  EXPECT_DOUBLE_EQ(file.pour.max_spilled, builtin.pour.max_spilled);
}

// The policy's goal for the demonstrated grasp is where the demonstration ends, and its start
// is where the demonstration starts: the DMP then reproduces the demonstration.
TEST(Task, GoalOfTheDemonstratedGraspIsTheDemonstrationsEndPose) {
  for (const char* name : {"pour", "shake", "handover"}) {
    const TaskSpec task = LoadTaskSpec(kTasks + name + ".yaml");
    const PoseTrajectory demo = ReadTrajectoryCsv(task.policy.demo);
    const Pose start = CalcTaskStart(task, LoadGraspFile(task.policy.grasp));
    const Pose goal = CalcTaskGoal(task, start);
    EXPECT_TRUE(start.isApprox(demo.poses().front(), 1e-9)) << name;
    EXPECT_LT((goal.translation() - demo.poses().back().translation()).norm(), 1e-9) << name;
    EXPECT_LT(Eigen::AngleAxisd(goal.linear().transpose() * demo.poses().back().linear()).angle(),
              1e-8)
        << name;
  }
}

// The head camera sees the whole training mug at every sample of each demonstration.
TEST(Task, CameraSeesTheMugThroughoutTheDemonstration) {
  for (const char* name : {"pour", "shake", "handover"}) {
    const TaskSpec task = LoadTaskSpec(kTasks + name + ".yaml");
    const PoseTrajectory demo = ReadTrajectoryCsv(task.policy.demo);
    const Pose X_GO = LoadGraspFile(task.policy.grasp).X_OG.inverse();
    for (size_t i = 0; i < demo.size(); i += 10) {
      const Pose X_WO = demo.poses()[i] * X_GO;
      // the mug's bounding box, handle included
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner(k & 1 ? 0.075 : -0.04, k & 2 ? 0.04 : -0.04,
                                     k & 4 ? 0.095 : 0.0);
        const Eigen::Vector2d uv = task.camera.Project(X_WO * corner);
        ASSERT_TRUE(uv.allFinite()) << name << " at t = " << demo.times()[i];
        EXPECT_GE(uv.x(), 0) << name << " at t = " << demo.times()[i];
        EXPECT_LE(uv.x(), task.camera.width - 1) << name << " at t = " << demo.times()[i];
        EXPECT_GE(uv.y(), 0) << name << " at t = " << demo.times()[i];
        EXPECT_LE(uv.y(), task.camera.height - 1) << name << " at t = " << demo.times()[i];
      }
    }
  }
}

TEST(Task, ThresholdsAreReadForTheFilesKind) {
  const std::string path =
      Write("shake_t.yaml",
            "task: shake\nsuccess: {max_left_source: 0.02, max_in_hand_angle_deg: 5,"
            " axis: [0, 0, 2], window: {start: 1, end: 2}}\n");
  const TaskSpec task = LoadTaskSpec(path);
  EXPECT_EQ(task.kind, TaskKind::kShake);
  EXPECT_DOUBLE_EQ(task.shake.max_left_source, 0.02);
  EXPECT_NEAR(task.shake.max_in_hand_angle, 5 * M_PI / 180, 1e-15);
  EXPECT_TRUE(task.shake.axis.isApprox(Eigen::Vector3d::UnitZ(), 1e-15));
  EXPECT_DOUBLE_EQ(task.shake.window_end, 2.0);
}

TEST(Task, BadThresholdNamesTheFileFieldAndValue) {
  const std::string path = Write("bad_pour.yaml", "task: pour\nsuccess: {max_spilled: 1.5}\n");
  const std::string e = ErrorOf([&] { LoadTaskSpec(path); });
  EXPECT_NE(e.find("bad_pour.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("success.max_spilled"), std::string::npos) << e;
  EXPECT_NE(e.find("1.5"), std::string::npos) << e;
}

TEST(Task, LiquidFreezingIsReadAndCheckedFromThePhysicsSection) {
  EXPECT_DOUBLE_EQ(LoadTaskSpec(kTasks + "pour.yaml").physics.freeze_speed, 0.02);
  const TaskSpec off = LoadTaskSpec(
      Write("pour_live.yaml", "task: pour\nphysics: {freeze_speed: 0, freeze_time: 0.3}\n"));
  EXPECT_EQ(off.physics.freeze_speed, 0.0);
  EXPECT_DOUBLE_EQ(off.physics.freeze_time, 0.3);
  const std::string path = Write("pour_freeze.yaml", "task: pour\nphysics: {freeze_speed: -1}\n");
  const std::string e = ErrorOf([&] { LoadTaskSpec(path); });
  EXPECT_NE(e.find("pour_freeze.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("freeze_speed"), std::string::npos) << e;
  EXPECT_NE(e.find("-1"), std::string::npos) << e;
}

// The stages' durations and the frame rate are bounded (scenarios/task.h), and a target's cup
// gives every dimension (a truncated shape must not become the default cup).
TEST(Task, StageDurationsFrameRateAndTargetShapeAreChecked) {
  const std::string settle =
      ErrorOf([&] { LoadTaskSpec(Write("long.yaml", "task: pour\ntiming: {settle: 1e6}\n")); });
  EXPECT_NE(settle.find("long.yaml: field 'timing.settle': 1000000.000000 s is more than the "
                        "limit of 60.000000 s"),
            std::string::npos)
      << settle;
  const std::string rate =
      ErrorOf([&] { LoadTaskSpec(Write("rate.yaml", "task: pour\ntiming: {frame_rate: 1e8}\n")); });
  EXPECT_NE(rate.find("field 'timing.frame_rate'"), std::string::npos) << rate;
  const std::string shape = ErrorOf([&] {
    LoadTaskSpec(Write("cut.yaml",
                       "task: pour\ntarget:\n  shape: {type: cup, radius: 0.07, height: 0.06}\n"));
  });
  EXPECT_NE(shape.find("cut.yaml: field 'target.shape.wall': missing"), std::string::npos) << shape;
}

// The static target stands on the static table, so a base thinner than a particle would let
// the pile wedge one under it (scenarios/rollout_test.cc): refused before any rollout.
TEST(Task, TargetBaseThinnerThanAParticleIsRefused) {
  const std::string cup =
      "task: pour\ntarget:\n  shape: {type: cup, bottom_radius: 0.065, top_radius: 0.08, "
      "height: 0.06, wall: 0.004, base: ";
  const std::string thin = ErrorOf([&] { LoadTaskSpec(Write("thin.yaml", cup + "0.006}\n")); });
  EXPECT_NE(thin.find("thin.yaml: field 'target.shape.base': 0.006000 m is thinner than a "
                      "particle (2 × liquid.radius = 0.008000 m)"),
            std::string::npos)
      << thin;
  EXPECT_EQ(LoadTaskSpec(Write("thick.yaml", cup + "0.008}\n")).target_shape.base, 0.008);
  // smaller particles fit a thinner base; no target or no liquid, no check
  EXPECT_NO_THROW(LoadTaskSpec(Write("small.yaml", cup + "0.006}\nliquid: {radius: 0.003}\n")));
  EXPECT_NO_THROW(LoadTaskSpec(Write("off.yaml", cup + "0.002}\n  enabled: false\n")));
}

TEST(Task, ThresholdOfAnotherTaskIsAnUnknownField) {
  const std::string path =
      Write("pour_shake.yaml", "task: pour\nsuccess: {demo_amplitude: 0.05}\n");
  const std::string e = ErrorOf([&] { LoadTaskSpec(path); });
  EXPECT_NE(e.find("demo_amplitude"), std::string::npos) << e;
}

TEST(Task, UnknownTaskKindIsRejected) {
  const std::string path = Write("stir.yaml", "task: stir\n");
  const std::string e = ErrorOf([&] { LoadTaskSpec(path); });
  EXPECT_NE(e.find("stir.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("'stir'"), std::string::npos) << e;
}

TEST(Task, BadGoalFrameAndMissingCameraAreRejected) {
  const std::string frame =
      Write("frame.yaml", "task: pour\npolicy: {goal: {frame: hand, position: [0, 0, 0]}}\n");
  EXPECT_NE(ErrorOf([&] { LoadTaskSpec(frame); }).find("policy.goal.frame"), std::string::npos);
  const std::string camera = Write("cam.yaml", "task: pour\ncamera: nowhere.yaml\n");
  const std::string e = ErrorOf([&] { LoadTaskSpec(camera); });
  EXPECT_NE(e.find("camera"), std::string::npos) << e;
  EXPECT_NE(e.find("nowhere.yaml"), std::string::npos) << e;
}

TEST(Task, GoalFramesPlaceTheGoal) {
  TaskSpec task = DefaultPourTask();
  const Pose start = MakePose(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Quaterniond::Identity());
  task.policy.goal = MakePose(Eigen::Vector3d(0, 0, 0.12), Eigen::Quaterniond::Identity());
  task.policy.goal_frame = GoalFrame::kStart;
  EXPECT_TRUE(
      CalcTaskGoal(task, start).translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.42), 1e-15));
  task.policy.goal_frame = GoalFrame::kTarget;
  EXPECT_TRUE(
      CalcTaskGoal(task, start).translation().isApprox(Eigen::Vector3d(0, 0.26, 0.12), 1e-15));
  task.policy.goal_frame = GoalFrame::kWorld;
  EXPECT_TRUE(CalcTaskGoal(task, start).translation().isApprox(Eigen::Vector3d(0, 0, 0.12), 1e-15));
}

}  // namespace
}  // namespace sagat::scenarios
