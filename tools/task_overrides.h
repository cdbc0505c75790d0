#pragma once
// The task overrides `sagat rollout` and `sagat task run` share: the liquid's particle count,
// the grip force and the pads' friction, each used only when given.

#include <CLI/CLI.hpp>

#include "sagat/scenarios/task.h"
#include "sagat/tools/option_checks.h"

namespace sagat::tools {

struct TaskOverrides {
  int particles = -1;     ///< −1: the task's fill rule
  double grip_force = 0;  ///< N per pad; 0: the task's
  double friction = -1;   ///< −1: the task's
};

inline void AddTaskOverrideOptions(CLI::App* cmd, TaskOverrides* o) {
  cmd->add_option("--particles", o->particles, "number of liquid particles (overrides the task)")
      ->check(kNonNegative);
  cmd->add_option("--grip-force", o->grip_force, "grip force per pad (N, overrides the task)")
      ->check(kPositive);
  cmd->add_option("--friction", o->friction, "pad friction coefficient (overrides the task)")
      ->check(kNonNegative);
}

// The grip force and friction given (the particles go through scenarios::WithFill).
inline void ApplyGripOverrides(const TaskOverrides& o, scenarios::TaskSpec* task) {
  if (o.grip_force > 0) task->gripper.grip_force = o.grip_force;
  if (o.friction >= 0) task->gripper.friction = o.friction;
}

}  // namespace sagat::tools
