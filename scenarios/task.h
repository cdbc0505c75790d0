#pragma once
/// @file
/// Task set-ups (YAML): the scene around the object, the liquid, the gripper and the timing of
/// a rollout.

#include <string>

#include <Eigen/Core>

#include "common/pose.h"
#include "physics/shapes.h"
#include "physics/settings.h"
#include "physics/world.h"

namespace sagat::scenarios {

/// The table: a static slab whose top is the plane z = 0 of the world.
struct TableSpec {
  Eigen::Vector2d center{0.1, 0.0};       ///< x, y of the centre (m)
  Eigen::Vector2d half_size{0.6, 0.45};   ///< half extents in x, y (m)
  double thickness = 0.04;
  double height = 0.75;                   ///< floor at z = −height
  double friction = 0.8;
};

/// A task set-up. Value type; immutable once loaded.
struct TaskSpec {
  std::string name = "pour";
  std::string file;
  Pose X_WO = Pose::Identity();  ///< where the object stands (base on the table top)
  TableSpec table;
  bool has_target = true;        ///< a receptacle to pour into
  physics::CupParams target_shape;
  Pose X_WT = Pose::Identity();
  Eigen::Vector3d target_color{0.85, 0.85, 0.8};
  int particles = 300;
  physics::LiquidParams liquid;
  physics::GripperParams gripper;
  physics::PhysicsSettings physics;
  double settle_time = 0.5;   ///< s of liquid settling before the gripper arrives
  double close_time = 0.3;    ///< s for the fingers to close
  double hold_time = 0.5;     ///< s after the trajectory, hand still
  double blend_time = 1.0;    ///< s to blend from the grasp pose into a world-frame trajectory
  double frame_rate = 30.0;   ///< Hz of recorded frames (the camera rate)
};

/// The built-in pour set-up (what tasks/pour.yaml writes out).
TaskSpec DefaultPourTask();

/// Reads a task file; missing fields keep the defaults of DefaultPourTask().
/// @throws InputError naming the file, the field and the value.
TaskSpec LoadTaskSpec(const std::string& path);

}  // namespace sagat::scenarios
