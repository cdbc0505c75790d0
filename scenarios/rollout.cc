#include "scenarios/rollout.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/rng.h"
#include "physics/liquid.h"
#include "scenarios/rollout_camera.h"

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

constexpr double kDropDistance = 0.02;       // m from the in-hand pose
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
  }
  return "unknown";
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
  }
  return "unknown";
}

InjectedFault ParseInjectedFault(const std::string& name) {
  for (InjectedFault f : {InjectedFault::kNone, InjectedFault::kUnstable,
                          InjectedFault::kIntegratorFailure, InjectedFault::kTimeout}) {
    if (name == InjectedFaultName(f)) return f;
  }
  ThrowInputError("", "fault",
                  "expected 'none', 'unstable', 'integrator' or 'timeout', got '" + name + "'");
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
  floor.half_extents = Eigen::Vector3d(2.5, 2.5, 0.05);
  world->AddStaticBox(floor, 0.8);
  physics::BoxPiece table;
  table.X_OB.translation() << task.table.center, -0.5 * task.table.thickness;
  table.half_extents << task.table.half_size, 0.5 * task.table.thickness;
  world->AddStaticBox(table, task.table.friction);
  physics::ObjectGeometry target;
  if (task.has_target) {
    target = physics::BuildCup(task.target_shape, task.file.empty() ? "target" : task.file);
    world->AddStaticBody(target.collision, task.X_WT, 0.5);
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
    freeze_ = task.has_target && task.physics.freeze_speed > 0;
    freeze_frames_ =
        std::max(1, static_cast<int>(std::lround(task.physics.freeze_time * task.frame_rate)));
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
        const bool resting = fates_[i] == physics::ParticleFate::kInTarget &&
                             velocities_[i].squaredNorm() < limit2;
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
  const std::vector<int>& resting_frames() const { return resting_frames_; }

 private:
  physics::FateCounts Classify(const Pose& X_WO) {
    regions_.X_WSource = X_WO;
    return physics::ClassifyParticles(positions_, regions_, &fates_);
  }

  const TaskSpec& task_;
  physics::FateRegions regions_;
  bool freeze_ = false;
  int freeze_frames_ = 1;
  std::vector<int> resting_frames_;
  std::vector<Eigen::Vector3d> positions_, velocities_;
  std::vector<physics::ParticleFate> fates_;
};

int StepsPerFrame(const TaskSpec& task) {
  return std::max(1, static_cast<int>(std::lround(1.0 / (task.frame_rate * task.physics.time_step))));
}

}  // namespace

std::string CalcSceneFingerprint(const ObjectModel& object, const TaskSpec& task) {
  std::ostringstream out;
  out.precision(17);
  const auto pose = [&](const Pose& X) {
    const Vector7d v = PoseToXyzQxyzw(X);
    for (int i = 0; i < 7; ++i) out << v[i] << ' ';
  };
  const physics::PhysicsSettings& ph = task.physics;
  const physics::LiquidParams& l = task.liquid;
  out << object.spec.name << '|' << object.spec.file << '|' << object.geometry.collision.size()
      << '|' << task.name << '|' << task.particles << '|' << l.radius << ' ' << l.density << ' '
      << l.friction << ' ' << l.restitution << ' ' << l.linear_damping << ' ' << l.angular_damping
      << ' ' << l.rolling_friction << '|' << ph.time_step << ' ' << ph.solver_iterations << ' '
      << ph.collision_margin << ' ' << ph.contact_breaking_threshold << ' ' << ph.particle_ccd
      << ' ' << ph.freeze_speed << ' ' << ph.freeze_time << ' ' << ph.gravity << ' '
      << ph.max_speed << '|' << task.settle_time << ' ' << task.frame_rate << '|';
  pose(task.X_WO);
  out << '|' << task.table.center.transpose() << ' ' << task.table.half_size.transpose() << ' '
      << task.table.thickness << ' ' << task.table.height << ' ' << task.table.friction << '|'
      << task.has_target << ' ';
  if (task.has_target) {
    pose(task.X_WT);
    const physics::CupParams& c = task.target_shape;
    out << c.bottom_radius << ' ' << c.top_radius << ' ' << c.height << ' ' << c.wall << ' '
        << c.base;
  }
  return out.str();
}

std::shared_ptr<const SettledScene> SettleScene(const ObjectModel& object, const TaskSpec& task,
                                                uint64_t seed) {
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
  std::vector<Eigen::Vector3d> particles = physics::SpawnInCavity(
      object.geometry.cavity, task.particles, task.liquid.radius, physics::kSpawnGap,
      physics::kSpawnJitter, &rng);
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
  }
  scene->X_WO = world.object_pose();
  scene->state = world.CaptureState();
  scene->resting_frames = liquid.resting_frames();
  scene->settle_seconds = Seconds(start) - scene->build_seconds;
  return scene;
}

RolloutRecord RunRollout(const ObjectModel& object, const TaskSpec& task,
                         const GraspCandidate& grasp, const PoseTrajectory& trajectory,
                         TrajectoryFrame frame, uint64_t seed, const RolloutOptions& options) {
  const auto start = Clock::now();
  RolloutRecord record;
  record.seed = seed;
  record.object_name = object.spec.name;
  record.object_file = object.spec.file;
  record.task = task;
  record.grasp = grasp;
  record.trajectory_frame = frame;
  record.trajectory_duration = trajectory.duration();
  const double opening = grasp.width > 0 ? grasp.width : task.gripper.max_opening;
  if (opening > task.gripper.max_opening + 1e-9) {
    ThrowInputError("", "width",
                    "grasp " + grasp.id + " opens " + std::to_string(opening) +
                        " m, more than the gripper's " + std::to_string(task.gripper.max_opening) +
                        " m");
  }

  // the settled scene: shared, or settled here
  std::shared_ptr<const SettledScene> own_scene;
  if (options.scene == nullptr) {
    own_scene = SettleScene(object, task, seed);
    record.timing.settle = own_scene->build_seconds + own_scene->settle_seconds;
  } else {
    record.timing.settle_shared = true;
  }
  const SettledScene& scene = options.scene ? *options.scene : *own_scene;
  if (scene.seed != seed || scene.fingerprint != CalcSceneFingerprint(object, task)) {
    throw std::logic_error("RunRollout: the scene given was settled for another object, task or "
                           "seed (scene of '" + scene.object_name + "', seed " +
                           std::to_string(scene.seed) + ")");
  }
  record.num_particles = scene.num_particles;
  if (scene.status != RolloutStatus::kOk) {
    // the settle went unstable: its frames are the record (no world from a broken state)
    record.status = scene.status;
    record.message = scene.message;
    record.frames = scene.frames;
    record.timing.total = Seconds(start);
    return record;
  }
  const auto build_start = Clock::now();

  // a fresh world continues from the settled state, built in the same order
  physics::World world(task.physics, seed);
  const physics::ObjectGeometry target = AddStaticScene(task, &world);
  world.AddObject(object.BodyDesc(), scene.X_WO);
  world.AddParticles(scene.state.particle_positions(), task.liquid);
  world.RestoreState(scene.state);
  record.timing.build = Seconds(build_start);

  LiquidTracker liquid(object, task, target, scene.resting_frames);
  std::unique_ptr<RolloutCamera> camera;
  if (options.camera_view) {
    camera = std::make_unique<RolloutCamera>(options.camera_view, options.camera, object, task,
                                             options.camera_outputs);
    record.has_camera = true;
    record.camera = options.camera;
  }

  const double h = task.physics.time_step;
  const int steps_per_frame = StepsPerFrame(task);
  const int close_steps = static_cast<int>(std::lround(task.close_time / h));
  const int task_steps = static_cast<int>(std::ceil(trajectory.duration() / h - 1e-9));
  const int hold_steps = static_cast<int>(std::lround(task.hold_time / h));
  Pose X_WG = Pose::Identity();
  Pose X_EO_grasped = Pose::Identity();
  bool grasped = false;
  double no_contact_time = 0;
  double observer_seconds = 0;

  // shows the latest frame (and the liquid in `liquid`) to the observers
  auto observe = [&](const physics::World* observed_world) {
    if (options.record_particles) {
      const std::vector<Eigen::Vector3d>& particles = liquid.positions();
      std::vector<Eigen::Vector3f> positions(particles.size());
      for (size_t i = 0; i < particles.size(); ++i) positions[i] = particles[i].cast<float>();
      record.particle_positions.push_back(std::move(positions));
    }
    if (!options.observer && !camera) return;
    const auto observer_start = Clock::now();
    SceneState state;
    state.frame = &record.frames.back();
    state.has_gripper = observed_world != nullptr && observed_world->has_gripper();
    if (state.has_gripper) state.gripper = observed_world->gripper_geometry();
    state.particles = &liquid.positions();
    state.fates = &liquid.fates();
    state.world = observed_world;
    if (camera) camera->Observe(state);
    if (options.observer) options.observer(state);
    observer_seconds += Seconds(observer_start);
  };
  // the settle's frames, as recorded
  for (size_t k = 0; k < scene.frames.size(); ++k) {
    record.frames.push_back(scene.frames[k]);
    liquid.Replay(scene.particle_positions[k], scene.fates[k]);
    observe(nullptr);
  }
  // records a frame of this world
  auto record_frame = [&](Phase phase) {
    RolloutFrame f;
    f.t = world.time();
    f.phase = phase;
    f.X_WO = world.object_pose();
    if (world.has_gripper()) {
      f.X_WE = world.gripper_pose();
      const physics::GraspState g = world.grasp_state();
      f.grip_force = g.normal_force;
      f.opening = g.opening;
      f.slip_distance = g.slip_distance;
      f.slip_angle = g.slip_angle;
      if (grasped) {
        const Pose X_EO = f.X_WE.inverse() * f.X_WO;
        f.in_hand_offset = (X_EO.translation() - X_EO_grasped.translation()).norm();
        f.in_hand_angle =
            Eigen::AngleAxisd(X_EO_grasped.linear().transpose() * X_EO.linear()).angle();
      }
    }
    f.fates = liquid.Update(f.X_WO, &world);
    record.frames.push_back(f);
    observe(&world);
  };
  // steps once; false if the world went unstable (the record says why)
  const auto deadline =
      options.fault == InjectedFault::kTimeout ? Clock::now() : options.deadline;
  auto step = [&]() {
    world.Step();
    if (world.num_steps() % steps_per_frame != 0) return true;
    std::string reason;
    if (!world.CheckStable(&reason)) {
      record.status = RolloutStatus::kSimUnstable;
      record.message = reason;
      return false;
    }
    if (Clock::now() >= deadline) {
      record.status = RolloutStatus::kTimedOut;
      record.message = "the rollout passed its deadline at t = " + std::to_string(world.time()) +
                       " s of simulated time";
      return false;
    }
    return true;
  };

  bool stable = true;

  // place the gripper at the candidate and close it
  auto phase_start = Clock::now();
  if (stable) {
    X_WG = world.object_pose() * grasp.X_OG;
    world.AddGripper(task.gripper, X_WG, opening);
    for (int i = 0; i < close_steps && stable; ++i) {
      world.SetGripperTarget(X_WG);
      stable = step();
      if (stable && world.num_steps() % steps_per_frame == 0) record_frame(Phase::kClose);
    }
    if (stable) {
      if (world.grasp_state().in_contact) {
        grasped = true;
        X_EO_grasped = world.gripper_pose().inverse() * world.object_pose();
      } else {
        record.status = RolloutStatus::kGraspMissed;
        record.message = "the pads closed to " + std::to_string(world.grasp_state().opening) +
                         " m without touching the object";
      }
    }
  }
  record.timing.close = Seconds(phase_start);

  // drive the hand along the trajectory, then hold it still
  phase_start = Clock::now();
  record.task_start_time = world.time();
  Pose X_last = X_WG;
  auto watch_grasp = [&]() {
    if (!grasped || record.status != RolloutStatus::kOk) return;
    no_contact_time = world.grasp_state().in_contact ? 0 : no_contact_time + h;
    const Pose X_EO = world.gripper_pose().inverse() * world.object_pose();
    const double offset = (X_EO.translation() - X_EO_grasped.translation()).norm();
    if (no_contact_time >= kDropNoContactTime && offset > kDropDistance) {
      record.status = RolloutStatus::kObjectDropped;
      record.drop_time = world.time() - no_contact_time;
      record.message = "the object left the hand at t = " + std::to_string(record.drop_time) + " s";
    }
  };
  for (int i = 1; i <= task_steps && stable; ++i) {
    X_last = CommandedPose(trajectory, frame, X_WG, task.blend_time,
                           std::min(i * h, trajectory.duration()));
    world.SetGripperTarget(X_last);
    if (i == 1 && options.fault == InjectedFault::kUnstable) {
      world.SetObjectLinearVelocity(Eigen::Vector3d(0, 0, 1e3 * task.physics.max_speed));
    }
    stable = step();
    watch_grasp();
    if (stable && world.num_steps() % steps_per_frame == 0) record_frame(Phase::kTask);
  }
  record.timing.task = Seconds(phase_start);
  record.timing.task_steps = task_steps;
  phase_start = Clock::now();
  for (int i = 0; i < hold_steps && stable; ++i) {
    world.SetGripperTarget(X_last);
    stable = step();
    watch_grasp();
    if (stable && world.num_steps() % steps_per_frame == 0) record_frame(Phase::kHold);
  }
  if (stable && world.num_steps() % steps_per_frame != 0) record_frame(Phase::kHold);
  record.timing.hold = Seconds(phase_start);
  if (camera) {
    camera->Finish();
    record.action_region = camera->states();
    record.action_region_occupancy = camera->occupancy();
  }
  record.timing.steps = world.num_steps();
  record.timing.observer = observer_seconds;
  record.timing.total = Seconds(start);
  return record;
}

namespace {

nlohmann::json PoseJson(const Pose& X) {
  const Vector7d v = PoseToXyzQxyzw(X);
  return nlohmann::json(std::vector<double>(v.data(), v.data() + 7));
}

}  // namespace

std::string RecordToJson(const RolloutRecord& r, bool include_timing) {
  using nlohmann::json;
  json j;
  j["format"] = "sagat.rollout/1";
  j["status"] = StatusName(r.status);
  j["message"] = r.message;
  j["seed"] = r.seed;
  j["object"] = {{"name", r.object_name}, {"file", r.object_file}};
  j["grasp"] = {{"id", r.grasp.id},
                {"pose", PoseJson(r.grasp.X_OG)},
                {"width", r.grasp.width},
                {"score", r.grasp.score}};
  j["trajectory"] = {{"frame", TrajectoryFrameName(r.trajectory_frame)},
                     {"duration", r.trajectory_duration},
                     {"start_time", r.task_start_time}};
  const TaskSpec& t = r.task;
  j["settings"] = {
      {"task", t.name},
      {"task_file", t.file},
      {"physics",
       {{"time_step", t.physics.time_step},
        {"solver_iterations", t.physics.solver_iterations},
        {"collision_margin", t.physics.collision_margin},
        {"contact_breaking_threshold", t.physics.contact_breaking_threshold},
        {"broadphase", "btAxisSweep3"},
        {"particle_ccd", t.physics.particle_ccd},
        {"freeze_speed", t.physics.freeze_speed},
        {"freeze_time", t.physics.freeze_time},
        {"precision", physics::BulletPrecision()}}},
      {"gripper",
       {{"grip_force", t.gripper.grip_force},
        {"friction", t.gripper.friction},
        {"max_opening", t.gripper.max_opening},
        {"torsion_radius", t.gripper.torsion_radius},
        {"pad_mass", t.gripper.pad_mass}}},
      {"liquid",
       {{"particles", r.num_particles},
        {"radius", t.liquid.radius},
        {"density", t.liquid.density},
        {"friction", t.liquid.friction},
        {"restitution", t.liquid.restitution}}},
      {"timing",
       {{"settle", t.settle_time},
        {"close", t.close_time},
        {"hold", t.hold_time},
        {"blend", t.blend_time},
        {"frame_rate", t.frame_rate}}},
      {"object_pose", PoseJson(t.X_WO)},
      {"target_pose", t.has_target ? PoseJson(t.X_WT) : json(nullptr)},
  };
  json frames;
  std::vector<double> times, force, opening_mm, slip_mm, slip_deg, offset_mm, angle_deg;
  std::vector<std::string> phases;
  json object_poses = json::array(), hand_poses = json::array();
  std::array<std::vector<int>, physics::kNumParticleFates> fate_series;
  for (const RolloutFrame& f : r.frames) {
    times.push_back(f.t);
    phases.push_back(PhaseName(f.phase));
    object_poses.push_back(PoseJson(f.X_WO));
    hand_poses.push_back(PoseJson(f.X_WE));
    force.push_back(f.grip_force);
    opening_mm.push_back(1e3 * f.opening);
    slip_mm.push_back(1e3 * f.slip_distance);
    slip_deg.push_back(f.slip_angle * 180 / M_PI);
    offset_mm.push_back(1e3 * f.in_hand_offset);
    angle_deg.push_back(f.in_hand_angle * 180 / M_PI);
    for (int k = 0; k < physics::kNumParticleFates; ++k) fate_series[k].push_back(f.fates[k]);
  }
  frames["t"] = times;
  frames["phase"] = phases;
  frames["object_pose"] = object_poses;
  frames["gripper_pose"] = hand_poses;
  frames["grip_force_N"] = force;
  frames["opening_mm"] = opening_mm;
  frames["slip_mm"] = slip_mm;
  frames["slip_deg"] = slip_deg;
  frames["in_hand_offset_mm"] = offset_mm;
  frames["in_hand_rotation_deg"] = angle_deg;
  for (int k = 0; k < physics::kNumParticleFates; ++k) {
    frames["fates"][physics::FateName(static_cast<physics::ParticleFate>(k))] = fate_series[k];
  }
  j["frames"] = frames;
  if (!r.particle_positions.empty()) {
    json all = json::array();
    for (const auto& frame : r.particle_positions) {
      json positions = json::array();
      for (const auto& p : frame) positions.push_back({p.x(), p.y(), p.z()});
      all.push_back(positions);
    }
    j["particles"] = all;
  }
  if (r.has_camera) {
    const rendering::Camera& c = r.camera;
    j["camera"] = {
        {"width", c.width}, {"height", c.height},      {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx},
        {"cy", c.cy},       {"pose", PoseJson(c.X_WC)}};
    std::vector<int> visible;
    std::vector<double> area, fraction, orientation;
    json centroid = json::array(), box = json::array();
    for (const rendering::ActionRegionState& a : r.action_region) {
      visible.push_back(a.visible ? 1 : 0);
      area.push_back(a.area_px);
      fraction.push_back(a.area_fraction);
      orientation.push_back(a.orientation_rad);
      centroid.push_back(a.visible ? json({a.centroid_px.x(), a.centroid_px.y()}) : json(nullptr));
      box.push_back(
          {a.bounding_box.x, a.bounding_box.y, a.bounding_box.width, a.bounding_box.height});
    }
    json occupancy = json::array();
    for (const auto& cells : r.action_region_occupancy) occupancy.push_back(cells);
    j["action_region"] = {{"occupancy_grid", {kOccupancyRows, kOccupancyColumns}},
                          {"occupancy", occupancy},
                          {"visible", visible},
                          {"area_px", area},
                          {"area_fraction", fraction},
                          {"centroid_px", centroid},
                          {"orientation_rad", orientation},
                          {"bounding_box", box}};
  }
  json final_state;
  if (!r.frames.empty()) {
    const RolloutFrame& f = r.final_frame();
    for (int k = 0; k < physics::kNumParticleFates; ++k) {
      const char* name = physics::FateName(static_cast<physics::ParticleFate>(k));
      final_state["fates"][name] = f.fates[k];
      final_state["fractions"][name] = r.num_particles ? double(f.fates[k]) / r.num_particles : 0.0;
    }
    final_state["in_hand_offset_mm"] = 1e3 * f.in_hand_offset;
    final_state["in_hand_rotation_deg"] = f.in_hand_angle * 180 / M_PI;
    final_state["slip_mm"] = 1e3 * f.slip_distance;
    final_state["slip_deg"] = f.slip_angle * 180 / M_PI;
    final_state["object_pose"] = PoseJson(f.X_WO);
  }
  final_state["drop_time"] = r.drop_time;
  j["final"] = final_state;
  if (include_timing) {
    const RolloutTiming& tm = r.timing;
    j["timing"] = {{"build_s", tm.build},
                   {"settle_s", tm.settle},
                   {"close_s", tm.close},
                   {"task_s", tm.task},
                   {"hold_s", tm.hold},
                   {"observer_s", tm.observer},
                   {"total_s", tm.total},
                   {"settle_shared", tm.settle_shared},
                   {"steps", tm.steps},
                   {"task_ms_per_step", tm.task_steps ? 1e3 * tm.task / tm.task_steps : 0.0}};
  }
  return j.dump(1);
}

void WriteRecord(const std::string& path, const RolloutRecord& record) {
  WriteFileAtomically(path, RecordToJson(record) + "\n");
}

}  // namespace sagat::scenarios
