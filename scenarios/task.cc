#include "sagat/scenarios/task.h"

#include <filesystem>

#include "sagat/common/error.h"
#include "sagat/common/internal/yaml_fields.h"
#include "sagat/scenarios/camera_file.h"
#include "sagat/scenarios/object.h"

namespace sagat::scenarios {

using ::sagat::internal::YamlFields;
namespace {

constexpr double kDegree = M_PI / 180;

// `value` relative to the folder of `file`, unless absolute.
std::string Resolve(const std::string& file, const std::string& value) {
  std::filesystem::path p(value);
  if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
  return p.lexically_normal().string();
}

// A file path field: resolved against the task file and required to exist.
std::string ReadPath(const YamlFields& f, const std::string& key) {
  const std::string path = Resolve(f.file(), f.String(key));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) f.Fail(key, "no such file '" + path + "'");
  return path;
}

// A fraction in [0, 1].
double Fraction(const YamlFields& f, const std::string& key, double fallback) {
  const double v = f.Double(key, fallback);
  if (!(v >= 0 && v <= 1)) f.Fail(key, "must be a fraction in [0, 1], got " + std::to_string(v));
  return v;
}

// An angle written in degrees, returned in radians.
double Degrees(const YamlFields& f, const std::string& key, double fallback_rad) {
  const double v = f.Double(key, fallback_rad / kDegree);
  if (!(v >= 0 && v <= 180)) f.Fail(key, "must be in [0, 180] degrees, got " + std::to_string(v));
  return v * kDegree;
}

void ReadSuccess(const YamlFields& s, TaskSpec* task) {
  switch (task->kind) {
    case TaskKind::kPour: {
      s.RejectUnknown({"min_in_target", "max_spilled"});
      task->pour.min_in_target = Fraction(s, "min_in_target", task->pour.min_in_target);
      task->pour.max_spilled = Fraction(s, "max_spilled", task->pour.max_spilled);
      break;
    }
    case TaskKind::kShake: {
      ShakeCriteria& c = task->shake;
      s.RejectUnknown({"max_left_source", "max_in_hand_offset", "max_in_hand_angle_deg", "axis",
                       "demo_amplitude", "min_amplitude_ratio", "window"});
      c.max_left_source = Fraction(s, "max_left_source", c.max_left_source);
      c.max_in_hand_offset = s.Positive("max_in_hand_offset", c.max_in_hand_offset);
      c.max_in_hand_angle = Degrees(s, "max_in_hand_angle_deg", c.max_in_hand_angle);
      if (s.Has("axis")) {
        const Eigen::Vector3d axis = s.Vector3("axis");
        if (!(axis.norm() > 1e-9)) s.Fail("axis", "must not be zero");
        c.axis = axis.normalized();
      }
      c.demo_amplitude = s.Positive("demo_amplitude", c.demo_amplitude);
      c.min_amplitude_ratio = s.Positive("min_amplitude_ratio", c.min_amplitude_ratio);
      if (s.Has("window")) {
        const YamlFields w = s.Child("window");
        w.RejectUnknown({"start", "end"});
        c.window_start = w.Double("start", c.window_start);
        c.window_end = w.Double("end", c.window_end);
        if (!(c.window_start >= 0 && c.window_end > c.window_start)) {
          w.Fail("", "need 0 ≤ start < end, got [" + std::to_string(c.window_start) + ", " +
                         std::to_string(c.window_end) + "]");
        }
      }
      break;
    }
    case TaskKind::kHandover: {
      HandoverCriteria& c = task->handover;
      s.RejectUnknown({"object_position", "max_position_error", "max_tilt_deg", "stable_window",
                       "max_window_offset", "max_window_angle_deg", "min_clearance",
                       "max_left_source"});
      c.p_WO_goal = s.Vector3("object_position", c.p_WO_goal);
      c.max_position_error = s.Positive("max_position_error", c.max_position_error);
      c.max_tilt = Degrees(s, "max_tilt_deg", c.max_tilt);
      c.stable_window = s.Positive("stable_window", c.stable_window);
      c.max_window_offset = s.Positive("max_window_offset", c.max_window_offset);
      c.max_window_angle = Degrees(s, "max_window_angle_deg", c.max_window_angle);
      c.min_clearance = s.Double("min_clearance", c.min_clearance);
      c.max_left_source = Fraction(s, "max_left_source", c.max_left_source);
      break;
    }
  }
}

void ReadPolicy(const YamlFields& p, TaskSpec* task) {
  TaskPolicySpec& policy = task->policy;
  p.RejectUnknown(
      {"demo", "grasp", "object", "kind", "basis", "frame", "goal", "duration", "scale_pour_time"});
  // resolved only: the demonstration may not be made yet (sagat demo reads this file)
  if (p.Has("demo")) policy.demo = Resolve(p.file(), p.String("demo"));
  if (p.Has("grasp")) policy.grasp = Resolve(p.file(), p.String("grasp"));
  if (p.Has("object")) {
    policy.object = Resolve(p.file(), p.String("object"));
    // the training object's opening, the reference of a pour's timing
    const ObjectSpec training = LoadObjectSpec(policy.object);
    if (const ObjectPart* opening = training.FindPart("opening")) {
      policy.training_opening_radius = opening->half_size.x();
    }
  }
  const std::string kind = p.String("kind", dmp::DmpKindName(policy.kind));
  if (kind == "discrete") {
    policy.kind = dmp::DmpKind::kDiscrete;
  } else if (kind == "rhythmic") {
    policy.kind = dmp::DmpKind::kRhythmic;
  } else {
    p.Fail("kind", "expected 'discrete' or 'rhythmic', got '" + kind + "'");
  }
  policy.num_basis = p.Int("basis", policy.num_basis);
  if (policy.num_basis < 2 || policy.num_basis > 1000) {
    p.Fail("basis", "must be in [2, 1000], got " + std::to_string(policy.num_basis));
  }
  const std::string policy_frame = p.String("frame", PolicyFrameName(policy.frame));
  if (policy_frame == "object") {
    policy.frame = PolicyFrame::kObject;
  } else if (policy_frame == "hand") {
    policy.frame = PolicyFrame::kHand;
  } else {
    p.Fail("frame", "expected 'object' or 'hand', got '" + policy_frame + "'");
  }
  policy.scale_pour_time = p.Bool("scale_pour_time", policy.scale_pour_time);
  if (p.Has("goal")) {
    const YamlFields g = p.Child("goal");
    g.RejectUnknown({"frame", "position", "orientation"});
    const std::string frame = g.String("frame", GoalFrameName(policy.goal_frame));
    if (frame == "world") {
      policy.goal_frame = GoalFrame::kWorld;
    } else if (frame == "target") {
      policy.goal_frame = GoalFrame::kTarget;
    } else if (frame == "start") {
      policy.goal_frame = GoalFrame::kStart;
    } else {
      g.Fail("frame", "expected 'world', 'target' or 'start', got '" + frame + "'");
    }
    policy.goal = g.AsPose();
  }
  policy.duration = p.Double("duration", policy.duration);
  if (policy.duration < 0) p.Fail("duration", "must be ≥ 0 (0: the demonstration's)");
}

// An IsValid message that begins with a field's name ("grip_force must be positive, got -1")
// fails that field; any other fails the block.
template <typename T>
[[noreturn]] void FailInvalid(const YamlFields& f, const std::string& error) {
  for (const std::string& name : FieldNames<T>()) {
    if (error.rfind(name + " ", 0) == 0) f.Fail(name, error.substr(name.size() + 1));
  }
  f.Fail("", error);
}

}  // namespace

const char* PolicyFrameName(PolicyFrame frame) {
  return frame == PolicyFrame::kObject ? "object" : "hand";
}

const char* TaskKindName(TaskKind kind) {
  switch (kind) {
    case TaskKind::kPour:
      return "pour";
    case TaskKind::kShake:
      return "shake";
    case TaskKind::kHandover:
      return "handover";
  }
  return "unknown";
}

TaskKind ParseTaskKind(const std::string& name, const std::string& file) {
  if (name == "pour") return TaskKind::kPour;
  if (name == "shake") return TaskKind::kShake;
  if (name == "handover") return TaskKind::kHandover;
  ThrowInputError(file, "task", "expected 'pour', 'shake' or 'handover', got '" + name + "'");
}

const char* GoalFrameName(GoalFrame frame) {
  switch (frame) {
    case GoalFrame::kWorld:
      return "world";
    case GoalFrame::kTarget:
      return "target";
    case GoalFrame::kStart:
      return "start";
  }
  return "unknown";
}

Pose DefaultPourGoal() {
  // the handle pinch X_WE0 = X_WO X_OG at (−0.07, 0, 0.0475), lifted 14 cm and moved 14 cm
  // towards the target at (0, 0.26, 0): the demonstration's end pose, in the target frame
  return MakePose(Eigen::Vector3d(-0.07, -0.12, 0.1875),
                  QuaternionFromXyzw(M_SQRT1_2, 0.0, M_SQRT1_2, 0.0));
}

TaskSpec DefaultPourTask() {
  TaskSpec task;
  // the mug's handle points at the robot (−x)
  task.X_WO = MakePose(Eigen::Vector3d(0, 0, 0),
                       Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ())));
  task.target_shape.bottom_radius = 0.065;
  task.target_shape.top_radius = 0.08;
  task.target_shape.height = 0.06;
  task.target_shape.wall = 0.004;
  task.target_shape.base = 0.008;  // at least a particle: see ReadTask
  task.X_WT = MakePose(Eigen::Vector3d(0.0, 0.26, 0), Eigen::Quaterniond::Identity());
  task.policy.goal_frame = GoalFrame::kTarget;
  task.policy.goal = DefaultPourGoal();
  return task;
}

TaskSpec LoadTaskSpec(const std::string& path) {
  const YamlFields f = YamlFields::Load(path);
  f.RejectUnknown({"task", "object_pose", "table", "target", "liquid", "gripper", "physics",
                   "timing", "success", "camera", "policy", "arm"});
  TaskSpec task = DefaultPourTask();
  task.file = path;
  task.name = f.String("task", task.name);
  task.kind = ParseTaskKind(task.name, path);
  task.X_WO = f.ReadPose("object_pose", task.X_WO);
  if (f.Has("table")) {
    const YamlFields t = f.Child("table");
    t.RejectUnknown({"center", "half_size", "thickness", "height", "friction", "floor_half_size",
                     "floor_friction"});
    if (t.Has("center")) {
      const Eigen::Vector3d c = t.Vector3("center");
      task.table.center = c.head<2>();
    }
    if (t.Has("half_size")) task.table.half_size = t.Vector3("half_size").head<2>();
    task.table.thickness = t.Positive("thickness", task.table.thickness);
    task.table.height = t.Positive("height", task.table.height);
    task.table.friction = t.Double("friction", task.table.friction);
    task.table.floor_half_size = t.Positive("floor_half_size", task.table.floor_half_size);
    task.table.floor_friction = t.Double("floor_friction", task.table.floor_friction);
    if (task.table.friction < 0 || task.table.floor_friction < 0)
      t.Fail("", "frictions must be ≥ 0");
  }
  if (f.Has("target")) {
    const YamlFields t = f.Child("target");
    t.RejectUnknown({"enabled", "pose", "shape", "color", "friction"});
    task.has_target = t.Bool("enabled", true);
    task.X_WT = t.ReadPose("pose", task.X_WT);
    if (t.Has("shape")) task.target_shape = internal::ReadCupParams(t.Child("shape"));
    task.target_color = t.Vector3("color", task.target_color);
    task.target_friction = t.Double("friction", task.target_friction);
    if (task.target_friction < 0) t.Fail("friction", "must be ≥ 0");
  }
  if (f.Has("liquid")) {
    const YamlFields l = f.Child("liquid");
    ReadFieldsYaml(l, &task.liquid, {"particles"});
    task.particles = l.Int("particles", task.particles);
    if (task.particles < 0 || task.particles > 20000)
      l.Fail("particles", "must be in [0, 20000], got " + std::to_string(task.particles));
    std::string error;
    if (!task.liquid.IsValid(&error)) FailInvalid<physics::LiquidParams>(l, error);
  }
  if (f.Has("gripper")) {
    const YamlFields g = f.Child("gripper");
    ReadFieldsYaml(g, &task.gripper);
    std::string error;
    if (!task.gripper.IsValid(&error)) FailInvalid<physics::GripperParams>(g, error);
  }
  if (f.Has("physics")) {
    const YamlFields p = f.Child("physics");
    ReadFieldsYaml(p, &task.physics);
    // the broadphase margin follows the contact threshold unless it is given
    if (!p.Has("broadphase_margin"))
      task.physics.broadphase_margin = task.physics.contact_breaking_threshold;
    std::string error;
    if (!task.physics.IsValid(&error)) FailInvalid<physics::PhysicsSettings>(p, error);
  }
  if (f.Has("timing")) {
    const YamlFields t = f.Child("timing");
    t.RejectUnknown({"settle", "close", "hold", "blend", "frame_rate"});
    task.settle_time = t.Double("settle", task.settle_time);
    task.close_time = t.Positive("close", task.close_time);
    task.hold_time = t.Double("hold", task.hold_time);
    task.blend_time = t.Double("blend", task.blend_time);
    task.frame_rate = t.Positive("frame_rate", task.frame_rate);
    if (task.settle_time < 0 || task.hold_time < 0 || task.blend_time < 0)
      t.Fail("", "times must be ≥ 0");
    const struct {
      const char* key;
      double seconds;
    } stages[] = {{"settle", task.settle_time},
                  {"close", task.close_time},
                  {"hold", task.hold_time},
                  {"blend", task.blend_time}};
    for (const auto& stage : stages) {
      if (stage.seconds > kMaxStageSeconds) {
        t.Fail(stage.key, std::to_string(stage.seconds) + " s is more than the limit of " +
                              std::to_string(kMaxStageSeconds) + " s");
      }
    }
    if (task.frame_rate > kMaxFrameRate) {
      t.Fail("frame_rate", std::to_string(task.frame_rate) + " Hz is more than the limit of " +
                               std::to_string(kMaxFrameRate) + " Hz");
    }
  }
  if (f.Has("success")) ReadSuccess(f.Child("success"), &task);
  if (f.Has("camera")) {
    task.camera_file = ReadPath(f, "camera");
    task.camera = ReadCameraFile(task.camera_file);
  }
  if (f.Has("policy")) ReadPolicy(f.Child("policy"), &task);
  if (f.Has("arm")) {
    const std::string arm = f.String("arm");
    task.arm_file = arm == "none" ? "" : Resolve(path, arm);
  }
  // The static target stands on the static table: a base thinner than a particle lets the
  // pile push one through, where it stays wedged under the base.
  if (task.has_target && task.particles > 0 &&
      task.target_shape.base < 2 * task.liquid.radius - 1e-12) {
    f.Child("target").Child("shape").Fail(
        "base", std::to_string(task.target_shape.base) +
                    " m is thinner than a particle (2 × liquid.radius = " +
                    std::to_string(2 * task.liquid.radius) + " m)");
  }
  return task;
}

}  // namespace sagat::scenarios
