#pragma once
/// @file
/// The rollout: one grasp candidate executing a task trajectory in a fresh physics world.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/common/trajectory.h"
#include "sagat/physics/liquid.h"
#include "sagat/physics/world.h"
#include "sagat/rendering/camera.h"
#include "sagat/rendering/camera_view.h"
#include "sagat/rendering/segmentation.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/rollout_camera.h"
#include "sagat/scenarios/task.h"

namespace sagat::scenarios {

/// How a trajectory file's poses drive the hand.
enum class TrajectoryFrame {
  /// X_WE(t) as written, blended in from the grasp pose over the task's blend time (the
  /// hand goes where the demonstration's hand went, whatever the grasp).
  kWorld,
  /// The displacement of the trajectory applied to the grasp pose: p = p_WG + (p(t) − p(0)),
  /// R = R(t) R(0)ᵀ R_WG (world-frame rotation about the hand).
  kRelative,
};
const char* TrajectoryFrameName(TrajectoryFrame frame);
/// @throws InputError for a name other than "world" or "relative".
TrajectoryFrame ParseTrajectoryFrame(const std::string& name);

/// How one candidate's evaluation ended: the one status of every record, report and result
/// line (ceres' `termination_type`; the message beside it says why). Failures of one candidate
/// are statuses, never exceptions.
enum class RolloutStatus {
  kOk,                ///< ran to the end with the object in the hand
  kGraspMissed,       ///< the pads closed on nothing
  kObjectDropped,     ///< the object left the hand
  kSimUnstable,       ///< a non-finite or exploding state; the rollout stopped there
  kTimedOut,          ///< the wall-clock deadline passed; the rollout stopped there
  kUnreachable,       ///< the task's arm cannot follow the hand path; nothing was simulated
  kIntegratorFailed,  ///< the policy's integration (CVODE) failed; nothing was simulated
  /// the candidate itself cannot run (wider than the gripper opens, a malformed entry of a
  /// candidates file); nothing was simulated
  kInvalidCandidate,
  /// the candidate's inputs cannot be simulated (an InputError: e.g. no cavity for the liquid,
  /// a swept value out of range); nothing was simulated
  kInvalidInput,
  kError,  ///< its evaluation threw a runtime error (a batch records it and goes on)
};
/// The status's name in files: "ok", "grasp_missed", "object_dropped", "sim_unstable",
/// "timed_out", "unreachable", "integrator_failed", "invalid_candidate", "invalid_input", "error".
const char* StatusName(RolloutStatus status);
/// The status of a name StatusName() gives; false (status untouched) for any other.
bool ParseStatus(const std::string& name, RolloutStatus* status);
/// Whether the rollout failed as a simulation (sim_unstable, timed_out, integrator_failed,
/// invalid_candidate, invalid_input, error), as opposed to a task outcome (ok, grasp_missed,
/// object_dropped, unreachable).
bool IsFailure(RolloutStatus status);

enum class Phase : uint8_t { kSettle, kClose, kTask, kHold };
const char* PhaseName(Phase phase);

/// One recorded frame (at the task's frame rate).
struct RolloutFrame {
  double t = 0;  ///< s since the world was built
  Phase phase = Phase::kSettle;
  Pose X_WO = Pose::Identity();
  Pose X_WE = Pose::Identity();  ///< identity before the gripper exists
  double grip_force = 0;         ///< pads' normal force (N)
  double opening = 0;            ///< distance between the pad faces (m)
  double slip_distance = 0;      ///< accumulated slip (m)
  double slip_angle = 0;         ///< accumulated slip (rad)
  double in_hand_offset = 0;     ///< object displacement in the hand since the grasp closed (m)
  double in_hand_angle = 0;      ///< object rotation in the hand since the grasp closed (rad)
  physics::FateCounts fates{};
};

/// What an observer sees at each recorded frame (e.g. a camera).
struct SceneState {
  const RolloutFrame* frame = nullptr;
  bool has_gripper = false;
  physics::GripperGeometry gripper;
  const std::vector<Eigen::Vector3d>* particles = nullptr;  ///< world positions
  const std::vector<physics::ParticleFate>* fates = nullptr;
  /// Read-only, for diagnostics; null at the settle's frames, which replay the settled scene.
  const physics::World* world = nullptr;
};
using FrameObserver = std::function<void(const SceneState&)>;

/// Faults injected on purpose, to test that a batch records them and goes on. Each one
/// drives the real failure path: the stability check, CVODE's step limit, the deadline, an
/// exception out of the rollout.
enum class InjectedFault {
  kNone,
  kUnstable,           ///< the object is thrown at 1000× the speed limit at the first task step
  kIntegratorFailure,  ///< the policy is integrated with a CVODE step limit of 1 (RunTask)
  kTimeout,            ///< the deadline is the start time
  kException,          ///< RunRollout throws std::runtime_error("injected exception")
};
/// "none", "unstable", "integrator", "timeout" or "exception".
const char* InjectedFaultName(InjectedFault fault);
/// @throws InputError naming `file` (may be empty) and `field` for any other name.
InjectedFault ParseInjectedFault(const std::string& name, const std::string& file = "",
                                 const std::string& field = "fault");

/// The liquid settled in the object at rest on the table, before any gripper: the start that
/// every candidate of one scene (object, task, seed) shares. Made by SettleScene(); immutable,
/// so one scene can serve rollouts in any number of threads.
struct SettledScene {
  uint64_t seed = 0;
  std::string object_name;
  std::string task_name;
  std::string fingerprint;  ///< CalcSceneFingerprint() of the object and task it was made for
  int num_particles = 0;
  RolloutStatus status = RolloutStatus::kOk;  ///< kOk, or kSimUnstable with a message
  std::string message;
  Pose X_WO = Pose::Identity();      ///< the object at the end of the settle
  physics::WorldState state;         ///< the object and the liquid at the end of the settle
  std::vector<int> resting_frames;   ///< per particle: consecutive frames at rest in the target
  std::vector<RolloutFrame> frames;  ///< the settle's recorded frames
  std::vector<std::vector<Eigen::Vector3d>> particle_positions;  ///< per frame, world
  std::vector<std::vector<physics::ParticleFate>> fates;         ///< per frame
  double build_seconds = 0, settle_seconds = 0;  ///< wall clock; not part of the result
};

/// What a settled scene depends on besides the seed: the object and every task setting the
/// settle reads (liquid, physics, timing, table, target, the object's pose). Two scenes with the
/// same fingerprint and seed are identical.
std::string CalcSceneFingerprint(const ObjectModel& object, const TaskSpec& task);

/// Builds the scene (floor, table, target, the object at rest, particles spawned in its cavity
/// from the seed's own stream) and lets the liquid settle for the task's settle time. A settle
/// that goes unstable, or passes `deadline` (checked once per recorded frame), is a scene with
/// that status (kSimUnstable, kTimedOut): its rollouts stop there.
/// @throws InputError as RunRollout for a scene that cannot be simulated at all.
std::shared_ptr<const SettledScene> SettleScene(
    const ObjectModel& object, const TaskSpec& task, uint64_t seed,
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max());

struct RolloutOptions {
  bool record_particles = false;  ///< keep every particle's position at every frame
  FrameObserver observer;         ///< Nullable: called at every recorded frame
  /// The worker thread's camera view; when set, every recorded frame is rendered and its
  /// action-region state recorded. Nullable (no camera).
  rendering::CameraView* camera_view = nullptr;
  rendering::Camera camera;                             ///< the robot's head camera
  CameraOutputs camera_outputs;                         ///< pictures and video, on request
  CameraRegion camera_region = CameraRegion::kOpening;  ///< what the camera segments
  bool camera_depth_gap = false;  ///< measure the 3-D gap to the gripper too (gripper_gap_m)
  /// The rollout stops as kTimedOut at the first frame after this time (checked once per
  /// recorded frame), in the settle too when the rollout settles its own scene. The default
  /// never expires.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  InjectedFault fault = InjectedFault::kNone;  ///< for fault-isolation tests only
};

/// Wall-clock time spent per phase (s). Not part of the reproducible result.
struct RolloutTiming {
  double build = 0, settle = 0, close = 0, task = 0, hold = 0, observer = 0, total = 0;
  bool settle_shared = false;  ///< the settle came from RolloutOptions::scene (settle = 0)
  int steps = 0;
  int task_steps = 0;
};

/// Everything a rollout produced. Value type.
struct RolloutRecord {
  RolloutStatus status = RolloutStatus::kOk;
  std::string message;
  uint64_t seed = 0;
  std::string object_name, object_file;
  TaskSpec task;
  GraspCandidate grasp;
  TrajectoryFrame trajectory_frame = TrajectoryFrame::kWorld;
  double trajectory_duration = 0;
  double task_start_time = 0;  ///< s, when the trajectory began
  double drop_time = -1;       ///< s, when the object left the hand (−1: never)
  int num_particles = 0;
  std::vector<RolloutFrame> frames;
  std::vector<std::vector<Eigen::Vector3f>> particle_positions;  ///< per frame, on request
  bool has_camera = false;
  rendering::Camera camera;
  CameraRegion camera_region = CameraRegion::kOpening;  ///< what the camera segmented
  /// The action region's state in the camera image, one per frame (when has_camera).
  std::vector<rendering::ActionRegionState> action_region;
  /// Per frame, the action region's coverage of each cell of a kOccupancyRows ×
  /// kOccupancyColumns grid over the image (row-major, top first), in [0, 1].
  std::vector<std::vector<float>> action_region_occupancy;
  RolloutTiming timing;

  const RolloutFrame& final_frame() const { return frames.back(); }
};

/// Runs one rollout from a settled scene, with the scene's seed: starts a fresh world from the
/// settled state, places the gripper at X_WG = X_WO X_OG and closes it, drives
/// the hand along the trajectory, then holds still. The settle's frames open the record and are
/// shown to the observer and the camera like the others. Deterministic: the same inputs and
/// seed give a bit-identical record (timing aside), whatever else runs in other threads, and
/// whether the scene was settled here or shared.
/// A grasp wider than the gripper opens (FitsGripper) is a record with status kInvalidCandidate
/// and no frames.
/// @throws InputError for a scene that cannot be simulated at all (no cavity for the liquid);
///   expected failures are statuses in the record.
/// @throws std::runtime_error for options.fault kException, or a failing renderer.
/// @throws std::logic_error if the scene was settled for another object or task (its
///   fingerprint).
RolloutRecord RunRollout(const SettledScene& scene, const ObjectModel& object, const TaskSpec& task,
                         const GraspCandidate& grasp, const PoseTrajectory& trajectory,
                         TrajectoryFrame frame, const RolloutOptions& options = {});

/// As above from a scene settled here with `seed` (SettleScene()); the record is bit-identical
/// to the one from a shared scene of the same seed, which pays the settle's cost once for every
/// candidate that shares it.
RolloutRecord RunRollout(const ObjectModel& object, const TaskSpec& task,
                         const GraspCandidate& grasp, const PoseTrajectory& trajectory,
                         TrajectoryFrame frame, uint64_t seed, const RolloutOptions& options = {});

}  // namespace sagat::scenarios
