#include "sagat/scenarios/rollout.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "sagat/common/error.h"
#include "sagat/common/fields.h"
#include "sagat/common/rng.h"
#include "sagat/physics/liquid.h"
#include "sagat/scenarios/rollout_camera.h"

namespace sagat::scenarios {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Minimum-jerk ramp 0 → 1 on [0, 1].
double MinimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

// The hand pose commanded at time t of the task. In the world frame the offset between the
// grasp pose and the trajectory's first pose, D = X(0)⁻¹ X_WG, is blended out along one fixed
// path (interpolating X_WG and X(t) directly would flip between the two arcs of a 180° turn).
Pose CommandedPose(const PoseTrajectory& trajectory, TrajectoryFrame frame, const Pose& X_WG,
                   double blend_time, double t) {
  const Pose X = trajectory.Sample(trajectory.start_time() + t);
  const Pose& X0 = trajectory.poses().front();
  if (frame == TrajectoryFrame::kWorld) {
    const double s = blend_time > 0 ? MinimumJerk(t / blend_time) : 1.0;
    if (s >= 1.0) return X;
    const Pose D = X0.inverse() * X_WG;
    return X * Interpolate(D, Pose::Identity(), s);
  }
  Pose out = Pose::Identity();
  out.translation() = X_WG.translation() + (X.translation() - X0.translation());
  out.linear() = X.linear() * X0.linear().transpose() * X_WG.linear();
  return out;
}

constexpr double kDropDistance = 0.02;  // m from the in-hand pose
// the random stream of a scene's seed that spawns its liquid ("scene" in ASCII)
constexpr uint64_t kSceneStream = 0x7363656e65;
constexpr double kDropNoContactTime = 0.15;  // s without pad contact

}  // namespace

const char* TrajectoryFrameName(TrajectoryFrame frame) {
  return frame == TrajectoryFrame::kWorld ? "world" : "relative";
}

TrajectoryFrame ParseTrajectoryFrame(const std::string& name) {
  if (name == "world") return TrajectoryFrame::kWorld;
  if (name == "relative") return TrajectoryFrame::kRelative;
  ThrowInputError("", "--trajectory-frame", "expected 'world' or 'relative', got '" + name + "'");
}

namespace {
constexpr RolloutStatus kStatuses[] = {RolloutStatus::kOk,
                                       RolloutStatus::kGraspMissed,
                                       RolloutStatus::kObjectDropped,
                                       RolloutStatus::kSimUnstable,
                                       RolloutStatus::kTimedOut,
                                       RolloutStatus::kUnreachable,
                                       RolloutStatus::kIntegratorFailed,
                                       RolloutStatus::kInvalidCandidate,
                                       RolloutStatus::kInvalidInput,
                                       RolloutStatus::kError};
constexpr InjectedFault kFaults[] = {InjectedFault::kNone, InjectedFault::kUnstable,
                                     InjectedFault::kIntegratorFailure, InjectedFault::kTimeout,
                                     InjectedFault::kException};
}  // namespace

const char* StatusName(RolloutStatus status) {
  switch (status) {
    case RolloutStatus::kOk:
      return "ok";
    case RolloutStatus::kGraspMissed:
      return "grasp_missed";
    case RolloutStatus::kObjectDropped:
      return "object_dropped";
    case RolloutStatus::kSimUnstable:
      return "sim_unstable";
    case RolloutStatus::kTimedOut:
      return "timed_out";
    case RolloutStatus::kUnreachable:
      return "unreachable";
    case RolloutStatus::kIntegratorFailed:
      return "integrator_failed";
    case RolloutStatus::kInvalidCandidate:
      return "invalid_candidate";
    case RolloutStatus::kInvalidInput:
      return "invalid_input";
    case RolloutStatus::kError:
      return "error";
  }
  return "unknown";
}

bool ParseStatus(const std::string& name, RolloutStatus* status) {
  SAGAT_DEMAND(status != nullptr);
  for (const RolloutStatus s : kStatuses) {
    if (name == StatusName(s)) {
      *status = s;
      return true;
    }
  }
  return false;
}

bool IsFailure(RolloutStatus status) {
  switch (status) {
    case RolloutStatus::kOk:
    case RolloutStatus::kGraspMissed:
    case RolloutStatus::kObjectDropped:
    case RolloutStatus::kUnreachable:
      return false;
    case RolloutStatus::kSimUnstable:
    case RolloutStatus::kTimedOut:
    case RolloutStatus::kIntegratorFailed:
    case RolloutStatus::kInvalidCandidate:
    case RolloutStatus::kInvalidInput:
    case RolloutStatus::kError:
      return true;
  }
  return true;
}

const char* InjectedFaultName(InjectedFault fault) {
  switch (fault) {
    case InjectedFault::kNone:
      return "none";
    case InjectedFault::kUnstable:
      return "unstable";
    case InjectedFault::kIntegratorFailure:
      return "integrator";
    case InjectedFault::kTimeout:
      return "timeout";
    case InjectedFault::kException:
      return "exception";
  }
  return "unknown";
}

InjectedFault ParseInjectedFault(const std::string& name, const std::string& file,
                                 const std::string& field) {
  for (const InjectedFault f : kFaults) {
    if (name == InjectedFaultName(f)) return f;
  }
  ThrowInputError(
      file, field,
      "expected 'none', 'unstable', 'integrator', 'timeout' or 'exception', got '" + name + "'");
}

const char* PhaseName(Phase phase) {
  switch (phase) {
    case Phase::kSettle:
      return "settle";
    case Phase::kClose:
      return "close";
    case Phase::kTask:
      return "task";
    case Phase::kHold:
      return "hold";
  }
  return "unknown";
}

namespace {

// The scene without its liquid and gripper, in canonical order: floor, table, target, object.
// Returns the target's geometry (empty without a target).
physics::ObjectGeometry AddStaticScene(const TaskSpec& task, physics::World* world) {
  physics::BoxPiece floor;
  floor.X_OB.translation() = Eigen::Vector3d(0, 0, -task.table.height - 0.05);
  floor.half_extents =
      Eigen::Vector3d(task.table.floor_half_size, task.table.floor_half_size, 0.05);
  world->AddStaticBox(floor, task.table.floor_friction);
  physics::BoxPiece table;
  table.X_OB.translation() << task.table.center, -0.5 * task.table.thickness;
  table.half_extents << task.table.half_size, 0.5 * task.table.thickness;
  world->AddStaticBox(table, task.table.friction);
  physics::ObjectGeometry target;
  if (task.has_target) {
    target = physics::BuildCup(task.target_shape, task.file.empty() ? "target" : task.file);
    world->AddStaticBody(target.collision, task.X_WT, task.target_friction);
  }
  return target;
}

// The per-frame bookkeeping of the liquid shared by the settle and the rollout: particles on the
// floor are retired, every particle's fate is classified, and liquid resting in the target is
// frozen after freeze_time.
class LiquidTracker {
 public:
  LiquidTracker(const ObjectModel& object, const TaskSpec& task,
                const physics::ObjectGeometry& target, std::vector<int> resting_frames)
      : task_(task), resting_frames_(std::move(resting_frames)) {
    regions_.source = &object.geometry.cavity;
    regions_.target = task.has_target ? &target.cavity : nullptr;
    regions_.X_WTarget = task.X_WT;
    regions_.table_top_z = 0;
    regions_.table_xy = Eigen::AlignedBox2d(task.table.center - task.table.half_size,
                                            task.table.center + task.table.half_size);
    regions_.table_thickness = task.table.thickness;
    regions_.floor_z = -task.table.height;
    regions_.target_solid = task.has_target ? &target.collision : nullptr;
    regions_.particle_radius = task.liquid.radius;
    freeze_ = task.has_target && task.physics.freeze_speed > 0;
    freeze_frames_ =
        std::max(1, static_cast<int>(std::lround(task.physics.freeze_time * task.frame_rate)));
    stuck_frames_ =
        std::max(2, static_cast<int>(std::ceil(kStuckInSolidSeconds * task.frame_rate)));
  }

  // Updates the world and fills positions and fates for a frame with the object at X_WO.
  physics::FateCounts Update(const Pose& X_WO, physics::World* world) {
    world->RetireParticlesBelow(-task_.table.height + 2 * task_.liquid.radius);
    world->GetParticlePositions(&positions_);
    if (resting_frames_.size() != positions_.size()) resting_frames_.assign(positions_.size(), 0);
    const physics::FateCounts counts = Classify(X_WO);
    if (freeze_) {
      world->GetParticleVelocities(&velocities_);
      const double limit2 = task_.physics.freeze_speed * task_.physics.freeze_speed;
      for (size_t i = 0; i < positions_.size(); ++i) {
        const bool resting =
            fates_[i] == physics::ParticleFate::kInTarget && velocities_[i].squaredNorm() < limit2;
        resting_frames_[i] = resting ? resting_frames_[i] + 1 : 0;
        if (resting_frames_[i] == freeze_frames_) world->FreezeParticle(static_cast<int>(i));
      }
    }
    return counts;
  }

  // Positions and fates of a recorded frame, without a world.
  void Replay(const std::vector<Eigen::Vector3d>& positions,
              const std::vector<physics::ParticleFate>& fates) {
    positions_ = positions;
    fates_ = fates;
  }

  std::vector<Eigen::Vector3d>& positions() { return positions_; }
  const std::vector<physics::ParticleFate>& fates() const { return fates_; }
  /// Why the last update makes the run unstable ("" when it does not).
  std::string TunnelledReason(double t) const {
    if (tunnelled_ == 0) return "";
    return std::to_string(tunnelled_) +
           " particles inside the table or the target's solid, or under the table, for 0.1 s "
           "at t = " +
           std::to_string(t) +
           " s (they passed through it: a time step or solver iterations too coarse for the "
           "liquid)";
  }
  const std::vector<int>& resting_frames() const { return resting_frames_; }

 private:
  physics::FateCounts Classify(const Pose& X_WO) {
    regions_.X_WSource = X_WO;
    const physics::FateCounts counts =
        physics::ClassifyParticles(positions_, regions_, &fates_, &in_solid_);
    if (solid_frames_.size() != positions_.size()) solid_frames_.assign(positions_.size(), 0);
    tunnelled_ = 0;
    for (size_t i = 0; i < positions_.size(); ++i) {
      solid_frames_[i] = in_solid_[i] ? solid_frames_[i] + 1 : 0;
      if (solid_frames_[i] >= stuck_frames_) ++tunnelled_;
    }
    return counts;
  }

  // An impact can put a particle's centre inside a solid for a step or two; one still there
  // after this long has passed through it.
  static constexpr double kStuckInSolidSeconds = 0.1;

  const TaskSpec& task_;
  physics::FateRegions regions_;
  bool freeze_ = false;
  int freeze_frames_ = 1;
  std::vector<int> resting_frames_;
  int stuck_frames_ = 2;
  std::vector<int> solid_frames_;  // consecutive frames each particle's centre was in a solid
  std::vector<bool> in_solid_;
  int tunnelled_ = 0;
  std::vector<Eigen::Vector3d> positions_, velocities_;
  std::vector<physics::ParticleFate> fates_;
};

int StepsPerFrame(const TaskSpec& task) {
  return std::max(1,
                  static_cast<int>(std::lround(1.0 / (task.frame_rate * task.physics.time_step))));
}

// One rollout continuing a settled scene in a fresh world, one method per stage; RunRollout
// reads as their list. Not copyable (the liquid tracker points into the target's geometry).
class RolloutRun {
 public:
  RolloutRun(const ObjectModel& object, const TaskSpec& task, const GraspCandidate& grasp,
             const PoseTrajectory& trajectory, TrajectoryFrame frame, const SettledScene& scene,
             const RolloutOptions& options, RolloutRecord* record)
      : task_(task),
        grasp_(grasp),
        trajectory_(trajectory),
        frame_(frame),
        options_(options),
        record_(*record),
        build_start_(Clock::now()),
        world_(task.physics, scene.seed),
        target_(AddStaticScene(task, &world_)),
        liquid_(object, task, target_, scene.resting_frames),
        h_(task.physics.time_step),
        steps_per_frame_(StepsPerFrame(task)),
        deadline_(options.fault == InjectedFault::kTimeout ? Clock::now() : options.deadline) {
    // built in the settle's order, then restored to its state
    world_.AddObject(object.BodyDesc(), scene.X_WO);
    world_.AddParticles(scene.state.particle_positions(), task.liquid);
    world_.RestoreState(scene.state);
    record_.timing.build = Seconds(build_start_);
    if (options.camera_view) {
      camera_ = std::make_unique<RolloutCamera>(options.camera_view, options.camera, object, task,
                                                options.camera_outputs, options.camera_region,
                                                options.camera_depth_gap);
      record_.has_camera = true;
      record_.camera = options.camera;
      record_.camera_region = options.camera_region;
    }
  }
  RolloutRun(const RolloutRun&) = delete;
  RolloutRun& operator=(const RolloutRun&) = delete;

  // The settle's frames, as recorded, shown to the observers.
  void ReplaySettle(const SettledScene& scene) {
    for (size_t k = 0; k < scene.frames.size(); ++k) {
      record_.frames.push_back(scene.frames[k]);
      liquid_.Replay(scene.particle_positions[k], scene.fates[k]);
      Observe(nullptr);
    }
  }

  // Places the gripper at the candidate, open by `opening`, and closes it; a close without
  // contact is recorded as grasp_missed.
  void Close(double opening) {
    const auto start = Clock::now();
    X_WG_ = world_.object_pose() * grasp_.X_OG;
    world_.AddGripper(task_.gripper, X_WG_, opening);
    const int close_steps = static_cast<int>(std::lround(task_.close_time / h_));
    for (int i = 0; i < close_steps && stable_; ++i) {
      world_.SetGripperTarget(X_WG_);
      stable_ = Step();
      if (stable_ && OnFrame()) RecordFrame(Phase::kClose);
    }
    if (stable_) {
      if (world_.grasp_state().in_contact) {
        grasped_ = true;
        X_EO_grasped_ = world_.gripper_pose().inverse() * world_.object_pose();
      } else {
        record_.status = RolloutStatus::kGraspMissed;
        record_.message = "the pads closed to " + std::to_string(world_.grasp_state().opening) +
                          " m without touching the object";
      }
    }
    record_.timing.close = Seconds(start);
  }

  // Drives the hand along the trajectory (no step once the world went unstable).
  void FollowTrajectory() {
    const auto start = Clock::now();
    record_.task_start_time = world_.time();
    X_last_ = X_WG_;
    const int task_steps = static_cast<int>(std::ceil(trajectory_.duration() / h_ - 1e-9));
    for (int i = 1; i <= task_steps && stable_; ++i) {
      X_last_ = CommandedPose(trajectory_, frame_, X_WG_, task_.blend_time,
                              std::min(i * h_, trajectory_.duration()));
      world_.SetGripperTarget(X_last_);
      if (i == 1 && options_.fault == InjectedFault::kUnstable) {
        world_.SetObjectLinearVelocity(Eigen::Vector3d(0, 0, 1e3 * task_.physics.max_speed));
      }
      stable_ = Step();
      WatchGrasp();
      if (stable_ && OnFrame()) RecordFrame(Phase::kTask);
    }
    record_.timing.task = Seconds(start);
    record_.timing.task_steps = task_steps;
  }

  // Holds the hand still at the trajectory's last pose; a stable rollout always ends with a
  // recorded frame.
  void Hold() {
    const auto start = Clock::now();
    const int hold_steps = static_cast<int>(std::lround(task_.hold_time / h_));
    for (int i = 0; i < hold_steps && stable_; ++i) {
      world_.SetGripperTarget(X_last_);
      stable_ = Step();
      WatchGrasp();
      if (stable_ && OnFrame()) RecordFrame(Phase::kHold);
    }
    if (stable_ && !OnFrame()) RecordFrame(Phase::kHold);
    record_.timing.hold = Seconds(start);
  }

  // The camera's states into the record, and the totals.
  void Finish() {
    if (camera_) {
      camera_->Finish();
      record_.action_region = camera_->states();
      record_.action_region_occupancy = camera_->occupancy();
    }
    record_.timing.steps = world_.num_steps();
    record_.timing.observer = observer_seconds_;
  }

 private:
  bool OnFrame() const { return world_.num_steps() % steps_per_frame_ == 0; }

  // Steps once; false if the world went unstable or the deadline passed (the record says why).
  bool Step() {
    world_.Step();
    if (!OnFrame()) return true;
    std::string reason;
    if (!world_.CheckStable(&reason)) {
      record_.status = RolloutStatus::kSimUnstable;
      record_.message = reason;
      return false;
    }
    if (Clock::now() >= deadline_) {
      record_.status = RolloutStatus::kTimedOut;
      record_.message = "the rollout passed its deadline at t = " + std::to_string(world_.time()) +
                        " s of simulated time";
      return false;
    }
    return true;
  }

  // Records a drop: no pad contact for kDropNoContactTime with the object moved kDropDistance.
  void WatchGrasp() {
    if (!grasped_ || record_.status != RolloutStatus::kOk) return;
    no_contact_time_ = world_.grasp_state().in_contact ? 0 : no_contact_time_ + h_;
    const Pose X_EO = world_.gripper_pose().inverse() * world_.object_pose();
    const double offset = (X_EO.translation() - X_EO_grasped_.translation()).norm();
    if (no_contact_time_ >= kDropNoContactTime && offset > kDropDistance) {
      record_.status = RolloutStatus::kObjectDropped;
      record_.drop_time = world_.time() - no_contact_time_;
      record_.message =
          "the object left the hand at t = " + std::to_string(record_.drop_time) + " s";
    }
  }

  // Records a frame of this world and shows it to the observers.
  void RecordFrame(Phase phase) {
    RolloutFrame f;
    f.t = world_.time();
    f.phase = phase;
    f.X_WO = world_.object_pose();
    if (world_.has_gripper()) {
      f.X_WE = world_.gripper_pose();
      const physics::GraspState g = world_.grasp_state();
      f.grip_force = g.normal_force;
      f.opening = g.opening;
      f.slip_distance = g.slip_distance;
      f.slip_angle = g.slip_angle;
      if (grasped_) {
        const Pose X_EO = f.X_WE.inverse() * f.X_WO;
        f.in_hand_offset = (X_EO.translation() - X_EO_grasped_.translation()).norm();
        f.in_hand_angle =
            Eigen::AngleAxisd(X_EO_grasped_.linear().transpose() * X_EO.linear()).angle();
      }
    }
    f.fates = liquid_.Update(f.X_WO, &world_);
    if (const std::string tunnel = liquid_.TunnelledReason(f.t);
        !tunnel.empty() && !scenarios::IsFailure(record_.status)) {
      record_.status = RolloutStatus::kSimUnstable;
      record_.message = tunnel;
    }
    record_.frames.push_back(f);
    Observe(&world_);
  }

  // Shows the latest frame (and the liquid in liquid_) to the camera and the observer.
  // Nullable: observed_world (a replayed settle frame has none).
  void Observe(const physics::World* observed_world) {
    if (options_.record_particles) {
      const std::vector<Eigen::Vector3d>& particles = liquid_.positions();
      std::vector<Eigen::Vector3f> positions(particles.size());
      for (size_t i = 0; i < particles.size(); ++i) positions[i] = particles[i].cast<float>();
      record_.particle_positions.push_back(std::move(positions));
    }
    if (!options_.observer && !camera_) return;
    const auto start = Clock::now();
    SceneState state;
    state.frame = &record_.frames.back();
    state.has_gripper = observed_world != nullptr && observed_world->has_gripper();
    if (state.has_gripper) state.gripper = observed_world->gripper_geometry();
    state.particles = &liquid_.positions();
    state.fates = &liquid_.fates();
    state.world = observed_world;
    if (camera_) camera_->Observe(state);
    if (options_.observer) options_.observer(state);
    observer_seconds_ += Seconds(start);
  }

  const TaskSpec& task_;
  const GraspCandidate& grasp_;
  const PoseTrajectory& trajectory_;
  const TrajectoryFrame frame_;
  const RolloutOptions& options_;
  RolloutRecord& record_;
  const Clock::time_point build_start_;
  physics::World world_;
  const physics::ObjectGeometry target_;
  LiquidTracker liquid_;
  std::unique_ptr<RolloutCamera> camera_;
  const double h_;
  const int steps_per_frame_;
  const Clock::time_point deadline_;
  Pose X_WG_ = Pose::Identity();          // the hand at the candidate
  Pose X_last_ = Pose::Identity();        // the last commanded hand pose
  Pose X_EO_grasped_ = Pose::Identity();  // the object in the hand when the pads closed
  bool stable_ = true;                    // false once a step went unstable or passed the deadline
  bool grasped_ = false;
  double no_contact_time_ = 0;
  double observer_seconds_ = 0;
};

}  // namespace

std::string CalcSceneFingerprint(const ObjectModel& object, const TaskSpec& task) {
  // every listed field of the settings the settle reads, so none can be missed
  std::ostringstream out;
  out.precision(17);
  const auto pose = [&](const Pose& X) {
    const Vector7d v = PoseToXyzQxyzw(X);
    for (int i = 0; i < 7; ++i) out << v[i] << ' ';
  };
  out << object.spec.name << '|' << object.spec.file << '|' << object.geometry.collision.size()
      << '|' << task.name << '|' << task.particles << '|';
  AppendFieldsText(task.liquid, out);
  AppendFieldsText(task.physics, out);
  AppendFieldsText(task.table, out);
  out << '|' << task.settle_time << ' ' << task.frame_rate << '|';
  pose(task.X_WO);
  out << '|' << task.has_target << ' ';
  if (task.has_target) {
    pose(task.X_WT);
    AppendFieldsText(task.target_shape, out);
    out << task.target_friction;
  }
  return out.str();
}

std::shared_ptr<const SettledScene> SettleScene(const ObjectModel& object, const TaskSpec& task,
                                                uint64_t seed, Clock::time_point deadline) {
  const auto start = Clock::now();
  auto scene = std::make_shared<SettledScene>();
  scene->seed = seed;
  scene->object_name = object.spec.name;
  scene->task_name = task.name;
  scene->fingerprint = CalcSceneFingerprint(object, task);
  physics::World world(task.physics, seed);
  const physics::ObjectGeometry target = AddStaticScene(task, &world);
  Pose X_WO = task.X_WO;
  X_WO.translation().z() += 0.5e-3;  // start just above the table
  world.AddObject(object.BodyDesc(), X_WO);
  // the scene's own stream: the same seed also drives e.g. the candidate sampler
  std::mt19937_64 rng = MakeGenerator(DeriveSeed(seed, kSceneStream), 1);
  std::vector<Eigen::Vector3d> particles =
      physics::SpawnInCavity(object.geometry.cavity, task.particles, task.liquid.radius,
                             physics::kSpawnGap, physics::kSpawnJitter, &rng);
  for (auto& p : particles) p = X_WO * p;
  world.AddParticles(particles, task.liquid);
  scene->num_particles = static_cast<int>(particles.size());
  scene->build_seconds = Seconds(start);

  LiquidTracker liquid(object, task, target, {});
  auto record_frame = [&] {
    RolloutFrame f;
    f.t = world.time();
    f.phase = Phase::kSettle;
    f.X_WO = world.object_pose();
    f.fates = liquid.Update(f.X_WO, &world);
    scene->frames.push_back(f);
    scene->particle_positions.push_back(liquid.positions());
    scene->fates.push_back(liquid.fates());
  };
  const int steps_per_frame = StepsPerFrame(task);
  const int settle_steps = static_cast<int>(std::lround(task.settle_time / task.physics.time_step));
  record_frame();
  for (int i = 0; i < settle_steps; ++i) {
    world.Step();
    if (world.num_steps() % steps_per_frame != 0) continue;
    std::string reason;
    if (!world.CheckStable(&reason)) {
      scene->status = RolloutStatus::kSimUnstable;
      scene->message = reason;
      break;
    }
    record_frame();
    if (const std::string tunnel = liquid.TunnelledReason(world.time()); !tunnel.empty()) {
      scene->status = RolloutStatus::kSimUnstable;
      scene->message = tunnel;
      break;
    }
    if (Clock::now() >= deadline) {
      scene->status = RolloutStatus::kTimedOut;
      scene->message = "the settle passed its deadline at t = " + std::to_string(world.time()) +
                       " s of " + std::to_string(task.settle_time) + " s";
      break;
    }
  }
  scene->X_WO = world.object_pose();
  scene->state = world.CaptureState();
  scene->resting_frames = liquid.resting_frames();
  scene->settle_seconds = Seconds(start) - scene->build_seconds;
  return scene;
}

namespace {

// The rollout from `scene` (null: settled here with `seed`).
RolloutRecord RunRolloutFrom(const SettledScene* shared_scene, const ObjectModel& object,
                             const TaskSpec& task, const GraspCandidate& grasp,
                             const PoseTrajectory& trajectory, TrajectoryFrame frame, uint64_t seed,
                             const RolloutOptions& options) {
  const auto start = Clock::now();
  RolloutRecord record;
  record.seed = seed;
  record.object_name = object.spec.name;
  record.object_file = object.spec.file;
  record.task = task;
  record.grasp = grasp;
  record.trajectory_frame = frame;
  record.trajectory_duration = trajectory.duration();
  if (options.fault == InjectedFault::kException) throw std::runtime_error("injected exception");
  // a candidate the gripper cannot take is its status; nothing is simulated
  if (!FitsGripper(grasp.width, task.gripper)) {
    record.status = RolloutStatus::kInvalidCandidate;
    record.message = FormatInputError(
        "", "width",
        "grasp " + grasp.id + " opens " + std::to_string(CalcOpening(grasp.width, task.gripper)) +
            " m, more than the gripper's " + std::to_string(task.gripper.max_opening) + " m");
    record.timing.total = Seconds(start);
    return record;
  }

  // the settled scene: shared, or settled here
  std::shared_ptr<const SettledScene> own_scene;
  if (shared_scene == nullptr) {
    own_scene = SettleScene(object, task, seed, options.deadline);
    record.timing.settle = own_scene->build_seconds + own_scene->settle_seconds;
  } else {
    record.timing.settle_shared = true;
  }
  const SettledScene& scene = shared_scene ? *shared_scene : *own_scene;
  if (scene.fingerprint != CalcSceneFingerprint(object, task)) {
    throw std::logic_error(
        "RunRollout: the scene given was settled for another object or task "
        "(scene of '" +
        scene.object_name + "' and '" + scene.task_name + "')");
  }
  record.num_particles = scene.num_particles;
  if (scene.status != RolloutStatus::kOk) {
    // the settle went unstable or ran out of time: its frames are the record (no world from a
    // broken or unfinished state)
    record.status = scene.status;
    record.message = scene.message;
    record.frames = scene.frames;
    record.timing.total = Seconds(start);
    return record;
  }
  // a fresh world continues from the settled state; the stages step while it stays stable
  RolloutRun run(object, task, grasp, trajectory, frame, scene, options, &record);
  run.ReplaySettle(scene);
  run.Close(CalcOpening(grasp.width, task.gripper));
  run.FollowTrajectory();
  run.Hold();
  run.Finish();
  record.timing.total = Seconds(start);
  return record;
}

}  // namespace

RolloutRecord RunRollout(const SettledScene& scene, const ObjectModel& object, const TaskSpec& task,
                         const GraspCandidate& grasp, const PoseTrajectory& trajectory,
                         TrajectoryFrame frame, const RolloutOptions& options) {
  return RunRolloutFrom(&scene, object, task, grasp, trajectory, frame, scene.seed, options);
}

RolloutRecord RunRollout(const ObjectModel& object, const TaskSpec& task,
                         const GraspCandidate& grasp, const PoseTrajectory& trajectory,
                         TrajectoryFrame frame, uint64_t seed, const RolloutOptions& options) {
  return RunRolloutFrom(nullptr, object, task, grasp, trajectory, frame, seed, options);
}

}  // namespace sagat::scenarios
