#include "scenarios/task.h"

#include "common/error.h"
#include "scenarios/internal/yaml_fields.h"
#include "scenarios/object.h"

namespace sagat::scenarios {

TaskSpec DefaultPourTask() {
  TaskSpec task;
  // the mug's handle points at the robot (−x)
  task.X_WO = MakePose(Eigen::Vector3d(0, 0, 0), Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ())));
  task.target_shape.bottom_radius = 0.065;
  task.target_shape.top_radius = 0.08;
  task.target_shape.height = 0.06;
  task.target_shape.wall = 0.004;
  task.target_shape.base = 0.006;
  task.X_WT = MakePose(Eigen::Vector3d(0.0, 0.26, 0), Eigen::Quaterniond::Identity());
  return task;
}

TaskSpec LoadTaskSpec(const std::string& path) {
  const internal::Fields f = internal::Fields::Load(path);
  f.RejectUnknown({"task", "object_pose", "table", "target", "liquid", "gripper", "physics",
                   "timing"});
  TaskSpec task = DefaultPourTask();
  task.file = path;
  task.name = f.String("task", task.name);
  task.X_WO = f.ReadPose("object_pose", task.X_WO);
  if (f.Has("table")) {
    const internal::Fields t = f.Child("table");
    t.RejectUnknown({"center", "half_size", "thickness", "height", "friction"});
    if (t.Has("center")) {
      const Eigen::Vector3d c = t.Vector3("center");
      task.table.center = c.head<2>();
    }
    if (t.Has("half_size")) task.table.half_size = t.Vector3("half_size").head<2>();
    task.table.thickness = t.Positive("thickness", task.table.thickness);
    task.table.height = t.Positive("height", task.table.height);
    task.table.friction = t.Double("friction", task.table.friction);
  }
  if (f.Has("target")) {
    const internal::Fields t = f.Child("target");
    t.RejectUnknown({"enabled", "pose", "shape", "color"});
    task.has_target = t.Bool("enabled", true);
    task.X_WT = t.ReadPose("pose", task.X_WT);
    if (t.Has("shape")) task.target_shape = internal::ReadCupParams(t.Child("shape"));
    task.target_color = t.Vector3("color", task.target_color);
  }
  if (f.Has("liquid")) {
    const internal::Fields l = f.Child("liquid");
    l.RejectUnknown({"particles", "radius", "density", "friction", "restitution",
                     "linear_damping", "angular_damping"});
    task.particles = l.Int("particles", task.particles);
    if (task.particles < 0 || task.particles > 20000) l.Fail("particles", "must be in [0, 20000], got " + std::to_string(task.particles));
    task.liquid.radius = l.Positive("radius", task.liquid.radius);
    task.liquid.density = l.Positive("density", task.liquid.density);
    task.liquid.friction = l.Double("friction", task.liquid.friction);
    task.liquid.restitution = l.Double("restitution", task.liquid.restitution);
    task.liquid.linear_damping = l.Double("linear_damping", task.liquid.linear_damping);
    task.liquid.angular_damping = l.Double("angular_damping", task.liquid.angular_damping);
    std::string error;
    if (!task.liquid.IsValid(&error)) l.Fail("", error);
  }
  if (f.Has("gripper")) {
    const internal::Fields g = f.Child("gripper");
    g.RejectUnknown({"grip_force", "friction", "max_opening", "close_speed", "pad_mass",
                     "torsion_radius"});
    task.gripper.grip_force = g.Positive("grip_force", task.gripper.grip_force);
    task.gripper.friction = g.Double("friction", task.gripper.friction);
    task.gripper.max_opening = g.Positive("max_opening", task.gripper.max_opening);
    task.gripper.close_speed = g.Positive("close_speed", task.gripper.close_speed);
    task.gripper.pad_mass = g.Positive("pad_mass", task.gripper.pad_mass);
    task.gripper.torsion_radius = g.Double("torsion_radius", task.gripper.torsion_radius);
    std::string error;
    if (!task.gripper.IsValid(&error)) g.Fail("", error);
  }
  if (f.Has("physics")) {
    const internal::Fields p = f.Child("physics");
    p.RejectUnknown({"time_step", "solver_iterations", "particle_ccd", "contact_breaking_threshold"});
    task.physics.time_step = p.Positive("time_step", task.physics.time_step);
    task.physics.solver_iterations = p.Int("solver_iterations", task.physics.solver_iterations);
    task.physics.particle_ccd = p.Bool("particle_ccd", task.physics.particle_ccd);
    task.physics.contact_breaking_threshold =
        p.Positive("contact_breaking_threshold", task.physics.contact_breaking_threshold);
    task.physics.broadphase_margin = task.physics.contact_breaking_threshold;
    std::string error;
    if (!task.physics.IsValid(&error)) p.Fail("", error);
  }
  if (f.Has("timing")) {
    const internal::Fields t = f.Child("timing");
    t.RejectUnknown({"settle", "close", "hold", "blend", "frame_rate"});
    task.settle_time = t.Double("settle", task.settle_time);
    task.close_time = t.Positive("close", task.close_time);
    task.hold_time = t.Double("hold", task.hold_time);
    task.blend_time = t.Double("blend", task.blend_time);
    task.frame_rate = t.Positive("frame_rate", task.frame_rate);
    if (task.settle_time < 0 || task.hold_time < 0 || task.blend_time < 0) t.Fail("", "times must be ≥ 0");
  }
  return task;
}

}  // namespace sagat::scenarios
