#pragma once
/// @file
/// Task set-ups (YAML): the scene around the object, the liquid, the gripper and the timing of
/// a rollout; which task it is (pour, shake, handover), its ground-truth success thresholds
/// (scenarios/success.h evaluates them), its camera, and how its DMP policy is fitted and
/// where its goal lies in the scene.

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/dmp/dmp_policy.h"
#include "sagat/physics/settings.h"
#include "sagat/physics/shapes.h"
#include "sagat/physics/world.h"
#include "sagat/rendering/camera.h"

namespace sagat::scenarios {

/// The table: a static slab whose top is the plane z = 0 of the world.
struct TableSpec {
  Eigen::Vector2d center{0.1, 0.0};      ///< x, y of the centre (m)
  Eigen::Vector2d half_size{0.6, 0.45};  ///< half extents in x, y (m)
  double thickness = 0.04;
  double height = 0.75;  ///< floor at z = −height
  double friction = 0.8;
  double floor_half_size = 2.5;  ///< the floor's half extent in x and y (m), about the origin
  double floor_friction = 0.8;

  /// The field list (common/fields.h); the task file writes center and half_size as 3-vectors.
  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("center", self.center);
    visit("half_size", self.half_size);
    visit("thickness", self.thickness);
    visit("height", self.height);
    visit("friction", self.friction);
    visit("floor_half_size", self.floor_half_size);
    visit("floor_friction", self.floor_friction);
  }
};

/// The three tasks of the paper.
enum class TaskKind { kPour, kShake, kHandover };
/// "pour", "shake" or "handover".
const char* TaskKindName(TaskKind kind);
/// @throws InputError naming `file` and field 'task' for any other name.
TaskKind ParseTaskKind(const std::string& name, const std::string& file = "");

/// Pour ground truth, on the final frame: most liquid in the target, little spilled, the
/// object still in the hand (status ok).
struct PourCriteria {
  double min_in_target = 0.70;  ///< fraction of the particles in the target, at least
  double max_spilled = 0.10;    ///< fraction on the table or the floor, at most
};

/// Shake ground truth: the object stays in the hand with bounded slip, (almost) no liquid
/// leaves the source, and the object oscillates with the demonstrated amplitude.
/// The amplitude is half the peak-to-peak range of the object origin's position along `axis`
/// over the window [window_start, window_end] (s from the trajectory's start).
struct ShakeCriteria {
  double max_left_source = 0.05;                    ///< fraction not in the source at the end
  double max_in_hand_offset = 0.010;                ///< m, the largest over the task and hold
  double max_in_hand_angle = 10 * M_PI / 180;       ///< rad, the largest over the task and hold
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();  ///< shake direction in W (unit)
  double demo_amplitude = 0.05;      ///< m, the demonstration's amplitude along the axis
  double min_amplitude_ratio = 0.8;  ///< measured / demonstrated, at least
  double window_start = 1.25;        ///< s from the trajectory's start
  double window_end = 3.5;           ///< s from the trajectory's start
};

/// Handover ground truth: the object arrives upright near the handover position, is still in
/// the hand over the last `stable_window` seconds, the part a receiver takes (the handle, or the
/// lower body when there is none) is clear of the gripper's boxes by `min_clearance`, and
/// nothing is spilled.
struct HandoverCriteria {
  Eigen::Vector3d p_WO_goal{-0.20, 0.0, 0.30};  ///< where the object's base should arrive (m)
  double max_position_error = 0.05;             ///< m, final object origin to p_WO_goal
  double max_tilt = 15 * M_PI / 180;            ///< rad, the object's z axis from vertical
  double stable_window = 0.5;                   ///< s at the end of the record
  double max_window_offset = 0.002;             ///< m, in-hand motion over the window
  double max_window_angle = 2 * M_PI / 180;     ///< rad, in-hand rotation over the window
  double min_clearance = 0.01;                  ///< m, gripper boxes to the receiver's part
  double max_left_source = 0.0;                 ///< fraction not in the source at the end
};

/// Where a task policy's goal is given.
enum class GoalFrame {
  kWorld,   ///< the goal is X_WE_goal itself
  kTarget,  ///< relative to the target receptacle: X_WE_goal = X_WT · goal
  kStart,   ///< relative to the start: position added in W, rotation premultiplied in W
};
const char* GoalFrameName(GoalFrame frame);

/// What the task policy's DMP moves.
enum class PolicyFrame {
  /// The object's action-region frame A (scenarios/task_motion.h): the demonstrated motion of
  /// the object, retargeted to the candidate's object and executed through its grasp,
  /// X_WE(t) = X_WA(t) · X_AE. Whatever the grasp, the object follows the demonstrated task.
  kObject,
  /// The hand: the demonstrated hand path from the candidate's hand pose to the hand goal
  /// (`goal`). The object turns with any difference between the grasp and the taught one.
  kHand,
};
const char* PolicyFrameName(PolicyFrame frame);

/// The task's policy: the demonstration it is fitted to and where its goal lies.
struct TaskPolicySpec {
  std::string demo;    ///< demonstration CSV, resolved against the task file ("" none)
  std::string grasp;   ///< the grasp the demonstration was taught from (resolved; "" none)
  std::string object;  ///< the training object file (resolved; "" none)
  dmp::DmpKind kind = dmp::DmpKind::kDiscrete;
  int num_basis = 30;  ///< basis functions per dimension
  PolicyFrame frame = PolicyFrame::kObject;
  /// Where the goal lies. Object frame: the frame the DMP is fitted and run in (target: the
  /// target's frame T, the goal the demonstrated one relative to the target; start: the goal
  /// is the start moved by the demonstrated displacement; world: the demonstrated goal).
  GoalFrame goal_frame = GoalFrame::kTarget;
  Pose goal = Pose::Identity();  ///< the hand's goal in goal_frame (hand frame only)
  /// Object frame, goals relative to the target: the policy frame in the target's frame,
  /// F = X_WT · X_TF (identity: the target itself; a target moved while the pour keeps its aim
  /// changes it).
  Pose X_TF = Pose::Identity();
  double duration = 0;  ///< τ (s); 0 means the demonstration's
  /// Pour, object frame: hold the demonstrated full tilt longer when the object's opening
  /// passes its fill more slowly than the training object's (CalcPourHoldExtension).
  bool scale_pour_time = true;
  /// The training object's opening radius (m), read from `object` when the task is loaded
  /// (0: unknown, no pour scaling).
  double training_opening_radius = 0;
};

/// The longest a stage of a task may last (settle, close, hold, blend), in simulated seconds: a
/// bound on the work one file can ask for (at the smallest time step, 600 000 steps).
inline constexpr double kMaxStageSeconds = 60.0;
/// The highest frame rate (Hz): every recorded frame is rendered.
inline constexpr double kMaxFrameRate = 1000.0;

/// A task set-up. Value type; immutable once loaded.
struct TaskSpec {
  std::string name = "pour";
  TaskKind kind = TaskKind::kPour;
  std::string file;
  Pose X_WO = Pose::Identity();  ///< where the object stands (base on the table top)
  TableSpec table;
  bool has_target = true;  ///< a receptacle to pour into
  physics::CupParams target_shape;
  Pose X_WT = Pose::Identity();
  Eigen::Vector3d target_color{0.85, 0.85, 0.8};
  double target_friction = 0.5;
  int particles = 300;
  physics::LiquidParams liquid;
  physics::GripperParams gripper;
  physics::PhysicsSettings physics;
  double settle_time = 0.5;   ///< s of liquid settling before the gripper arrives
  double close_time = 0.3;    ///< s for the fingers to close
  double hold_time = 0.5;     ///< s after the trajectory, hand still
  double blend_time = 1.0;    ///< s to blend from the grasp pose into a world-frame trajectory
  double frame_rate = 30.0;   ///< Hz of recorded frames (the camera rate)
  PourCriteria pour;          ///< used when kind is kPour
  ShakeCriteria shake;        ///< used when kind is kShake
  HandoverCriteria handover;  ///< used when kind is kHandover
  rendering::Camera camera;   ///< the robot's head camera for this task
  std::string camera_file;    ///< where the camera was read from ("" built in)
  TaskPolicySpec policy;
  /// The arm that executes the task (kinematics/arm.h file, resolved; "" none: a floating
  /// hand). Its reach and joint limits decide whether a hand path can be executed at all.
  std::string arm_file;
};

/// The built-in pour set-up (what tasks/pour.yaml writes out, file paths aside).
TaskSpec DefaultPourTask();

/// The pour policy's goal: the hand 12 cm before and 18.75 cm above the target's base centre
/// (the demonstration's end pose, from the training mug's handle pinch).
Pose DefaultPourGoal();

/// Reads a task file; missing fields keep the defaults of DefaultPourTask() (the success block
/// is read for the file's task kind; other kinds keep their defaults). File paths (camera,
/// demonstration, grasp, object) are relative to the task file.
/// @throws InputError naming the file, the field and the value.
TaskSpec LoadTaskSpec(const std::string& path);

}  // namespace sagat::scenarios
