#include "sagat/scenarios/rollout.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/trajectory.h"
#include "sagat/scenarios/demonstration.h"
#include "sagat/scenarios/record_file.h"
#include "sagat/scenarios/scene_cache.h"
#include "sagat/scenarios/success.h"
#include "sagat/scenarios/task.h"

namespace sagat::scenarios {
namespace {

const std::string kScenarios = std::string(SAGAT_SOURCE_DIR) + "/scenarios/";

struct Fixture {
  std::shared_ptr<const ObjectModel> mug = LoadObject(kScenarios + "objects/blue_mug.yaml");
  TaskSpec task = DefaultPourTask();
  GraspCandidate handle = LoadGraspFile(kScenarios + "grasps/blue_mug_handle.yaml");
  GraspCandidate flipped = LoadGraspFile(kScenarios + "grasps/blue_mug_handle_flipped.yaml");
  PoseTrajectory pour = ReadTrajectoryCsv(kScenarios + "demos/pour.csv");
};

const Fixture& Shared() {
  static const Fixture* fixture = new Fixture();
  return *fixture;
}

TEST(Rollout, HandleGraspPoursIntoTheTarget) {
  const Fixture& s = Shared();
  const RolloutRecord r = RunRollout(*s.mug, s.task, s.handle, s.pour, TrajectoryFrame::kWorld, 1);
  EXPECT_EQ(r.status, RolloutStatus::kOk) << r.message;
  const RolloutFrame& f = r.final_frame();
  EXPECT_GE(physics::AtFate(f.fates, physics::ParticleFate::kInTarget), 0.8 * r.num_particles);
  EXPECT_LE(physics::AtFate(f.fates, physics::ParticleFate::kSpilledTable) +
                physics::AtFate(f.fates, physics::ParticleFate::kSpilledFloor),
            0.1 * r.num_particles);
  EXPECT_LT(f.in_hand_angle, 5 * M_PI / 180);
  // fates sum to N at every frame
  for (const RolloutFrame& frame : r.frames) {
    int sum = 0;
    for (int c : frame.fates) sum += c;
    ASSERT_EQ(sum, r.num_particles) << "at t = " << frame.t;
  }
}

TEST(Rollout, FlippedGraspSpillsBeforeThePour) {
  const Fixture& s = Shared();
  const RolloutRecord r = RunRollout(*s.mug, s.task, s.flipped, s.pour, TrajectoryFrame::kWorld, 1);
  ASSERT_NE(r.status, RolloutStatus::kSimUnstable) << r.message;
  // the demonstration starts tilting 1.6 s into the task; by then most liquid is out
  const double tilt_start = r.task_start_time + 1.6;
  const RolloutFrame* before = nullptr;
  for (const RolloutFrame& f : r.frames) {
    if (f.t <= tilt_start) before = &f;
  }
  ASSERT_NE(before, nullptr);
  EXPECT_LT(physics::AtFate(before->fates, physics::ParticleFate::kInSource),
            0.3 * r.num_particles);
  EXPECT_LT(physics::AtFate(r.final_frame().fates, physics::ParticleFate::kInTarget),
            0.1 * r.num_particles);
}

TEST(Rollout, WeakGripDropsOrTurnsAndTheRecordSaysSo) {
  const Fixture& s = Shared();
  TaskSpec task = s.task;
  task.gripper.grip_force = 2;
  task.gripper.friction = 0.3;
  const RolloutRecord r = RunRollout(*s.mug, task, s.handle, s.pour, TrajectoryFrame::kWorld, 1);
  EXPECT_EQ(r.status, RolloutStatus::kObjectDropped) << r.message;
  EXPECT_GT(r.drop_time, r.task_start_time);
}

TEST(Rollout, MissedGraspIsAStatus) {
  const Fixture& s = Shared();
  GraspCandidate air = s.handle;
  air.X_OG.translation() += Eigen::Vector3d(0.3, 0, 0.2);  // nothing between the pads
  TaskSpec task = s.task;
  task.particles = 20;
  const RolloutRecord r = RunRollout(*s.mug, task, air, s.pour, TrajectoryFrame::kWorld, 1);
  EXPECT_EQ(r.status, RolloutStatus::kGraspMissed);
}

TEST(Rollout, SameInputsAndSeedGiveABitIdenticalRecord) {
  const Fixture& s = Shared();
  TaskSpec task = s.task;
  task.particles = 120;
  const RolloutRecord a = RunRollout(*s.mug, task, s.handle, s.pour, TrajectoryFrame::kWorld, 7);
  const RolloutRecord b = RunRollout(*s.mug, task, s.handle, s.pour, TrajectoryFrame::kWorld, 7);
  EXPECT_EQ(RecordToJson(a, false), RecordToJson(b, false));
  const RolloutRecord c = RunRollout(*s.mug, task, s.handle, s.pour, TrajectoryFrame::kWorld, 8);
  EXPECT_NE(RecordToJson(a, false), RecordToJson(c, false));
}

TEST(Rollout, MeshMugHoldsItsLiquidAtRestFor10Seconds) {
  const auto mug = LoadObject(kScenarios + "objects/mujoco_mug.yaml");
  TaskSpec task = Shared().task;
  task.has_target = false;
  task.particles = 240;  // its cavity is shorter than the blue mug's
  task.settle_time = 10.0;
  task.close_time = 0.01;
  task.hold_time = 0;
  // a grasp far from the mug: the gripper never touches it
  GraspCandidate away;
  away.X_OG.translation() = Eigen::Vector3d(0.5, 0.5, 0.3);
  const PoseTrajectory still({0.0, 0.01}, {Pose::Identity(), Pose::Identity()});
  const RolloutRecord r = RunRollout(*mug, task, away, still, TrajectoryFrame::kRelative, 2);
  for (const RolloutFrame& f : r.frames) {
    ASSERT_EQ(physics::AtFate(f.fates, physics::ParticleFate::kInSource), r.num_particles)
        << "at t = " << f.t;
  }
  EXPECT_EQ(r.num_particles, 240);
}

TEST(Rollout, StandardPourLeavesNoParticleBelowTheTableOrInAWall) {
  const Fixture& s = Shared();
  RolloutOptions options;
  options.record_particles = true;
  const RolloutRecord r =
      RunRollout(*s.mug, s.task, s.handle, s.pour, TrajectoryFrame::kWorld, 3, options);
  ASSERT_EQ(r.particle_positions.size(), r.frames.size());
  for (size_t i = 0; i < r.frames.size(); ++i) {
    const Pose X_OW = r.frames[i].X_WO.inverse();
    for (const Eigen::Vector3f& p : r.particle_positions[i]) {
      const Eigen::Vector3d q = p.cast<double>();
      if (q.z() > -0.5) {
        EXPECT_GT(q.z(), 0.0) << "below the table top at t = " << r.frames[i].t << ", at (" << q.x()
                              << ", " << q.y() << ", " << q.z() << "); status "
                              << StatusName(r.status) << ": " << r.message;
      }
      EXPECT_FALSE(s.mug->geometry.solid.Contains(X_OW * q))
          << "inside a wall at t = " << r.frames[i].t;
    }
  }
}

// A step too coarse for the liquid (20 ms, which the time step's bounds allow) lets particles
// pass into the table: their place says so, and the run is sim_unstable with the count, not a
// pour that spilled onto the floor.
TEST(Rollout, ParticlesThatPassIntoTheTableMakeTheRunUnstable) {
  const Fixture& s = Shared();
  TaskSpec coarse = s.task;
  coarse.physics.time_step = 0.02;
  const RolloutRecord r = RunRollout(*s.mug, coarse, s.handle, s.pour, TrajectoryFrame::kWorld, 1);
  EXPECT_EQ(r.status, RolloutStatus::kSimUnstable) << r.message;
  EXPECT_NE(r.message.find("particles inside the table or the target's solid, or under the table"),
            std::string::npos)
      << r.message;
}

// A target's base thinner than a particle (task files refuse it; set here in code) lets the
// pile push one through in some pours, where it stays wedged between the base and the table
// (seeds 5, 9 and 10 of 12 with this build). The run says so: sim_unstable, never a floor spill.
// The same pour with the 8 mm base of the shipped tasks keeps it.
TEST(Rollout, ParticleWedgedUnderAThinTargetBaseMakesTheRunUnstable) {
  const Fixture& s = Shared();
  TaskSpec thin = s.task;
  thin.target_shape.base = 0.006;
  int wedged_seed = 0;
  RolloutRecord r;
  for (int seed = 1; seed <= 12 && wedged_seed == 0; ++seed) {
    r = RunRollout(*s.mug, thin, s.handle, s.pour, TrajectoryFrame::kWorld, seed);
    if (r.status != RolloutStatus::kOk) wedged_seed = seed;
  }
  ASSERT_NE(wedged_seed, 0) << "no pour of 12 wedged a particle under the 6 mm base";
  EXPECT_EQ(r.status, RolloutStatus::kSimUnstable) << r.message;
  EXPECT_NE(r.message.find("or under the table, for 0.1 s"), std::string::npos) << r.message;
  const RolloutRecord thick =
      RunRollout(*s.mug, s.task, s.handle, s.pour, TrajectoryFrame::kWorld, wedged_seed);
  EXPECT_EQ(s.task.target_shape.base, 0.008);
  EXPECT_EQ(thick.status, RolloutStatus::kOk) << "seed " << wedged_seed << ": " << thick.message;
}

// The settle keeps to the rollout's deadline (--timeout): a deadline already passed stops it
// at its first recorded frame, and the rollout is timed out there.
TEST(Rollout, TheSettleStopsAtTheDeadline) {
  const Fixture& s = Shared();
  const auto scene = SettleScene(*s.mug, s.task, 1, std::chrono::steady_clock::now());
  EXPECT_EQ(scene->status, RolloutStatus::kTimedOut);
  EXPECT_NE(scene->message.find("the settle passed its deadline"), std::string::npos)
      << scene->message;
  EXPECT_EQ(scene->frames.size(), 2u);  // the start and the first frame stepped
  RolloutOptions options;
  options.deadline = std::chrono::steady_clock::now();
  const RolloutRecord r =
      RunRollout(*s.mug, s.task, s.handle, s.pour, TrajectoryFrame::kWorld, 1, options);
  EXPECT_EQ(r.status, RolloutStatus::kTimedOut);
  EXPECT_NE(r.message.find("the settle passed its deadline"), std::string::npos) << r.message;
  EXPECT_EQ(r.frames.size(), 2u);
}

// Liquid at rest in the target is frozen where it lies (PhysicsSettings::freeze_speed); the pour
// ends the same as with every particle simulated to the end.
TEST(Rollout, FreezingTheTargetPileKeepsThePourOutcome) {
  const Fixture& s = Shared();
  struct Pile {
    int frozen = 0;
    double mean_z = 0;
  };
  auto pour = [&](double freeze_speed, Pile* pile) {
    TaskSpec task = s.task;
    task.physics.freeze_speed = freeze_speed;
    RolloutOptions options;
    options.observer = [pile](const SceneState& state) {
      if (state.world == nullptr) return;  // a settle frame: no target pile yet
      pile->frozen = state.world->num_frozen_particles();
      double sum = 0;
      int count = 0;
      for (size_t i = 0; i < state.particles->size(); ++i) {
        if ((*state.fates)[i] != physics::ParticleFate::kInTarget) continue;
        sum += (*state.particles)[i].z();
        ++count;
      }
      pile->mean_z = count ? sum / count : 0;
    };
    return RunRollout(*s.mug, task, s.handle, s.pour, TrajectoryFrame::kWorld, 1, options);
  };
  Pile frozen, live;
  const RolloutRecord a = pour(s.task.physics.freeze_speed, &frozen);
  const RolloutRecord b = pour(0, &live);
  ASSERT_EQ(a.status, RolloutStatus::kOk) << a.message;
  ASSERT_EQ(b.status, RolloutStatus::kOk) << b.message;
  EXPECT_GE(frozen.frozen, 0.8 * a.num_particles);
  EXPECT_EQ(live.frozen, 0);
  const int in_target_a = physics::AtFate(a.final_frame().fates, physics::ParticleFate::kInTarget);
  const int in_target_b = physics::AtFate(b.final_frame().fates, physics::ParticleFate::kInTarget);
  EXPECT_GE(in_target_a, frozen.frozen);
  EXPECT_NEAR(in_target_a, in_target_b, 0.02 * a.num_particles);
  // the frozen pile packs a little looser (≈ 0.5 mm higher on average)
  EXPECT_NEAR(frozen.mean_z, live.mean_z, 1.5e-3);
}

TEST(Rollout, TooWideAGraspIsAnInvalidCandidateWithNothingSimulated) {
  const Fixture& s = Shared();
  GraspCandidate wide = s.handle;
  wide.width = 0.5;
  const RolloutRecord r = RunRollout(*s.mug, s.task, wide, s.pour, TrajectoryFrame::kWorld, 1);
  EXPECT_EQ(r.status, RolloutStatus::kInvalidCandidate);
  EXPECT_TRUE(IsFailure(r.status));
  EXPECT_TRUE(r.frames.empty());
  EXPECT_NE(r.message.find("opens 0.500000 m, more than the gripper's"), std::string::npos)
      << r.message;
}

}  // namespace
}  // namespace sagat::scenarios

namespace sagat::scenarios {
namespace {

TEST(RolloutCamera, RecordsTheActionRegionAtEveryFrame) {
  const Fixture& s = Shared();
  rendering::CameraView view;
  RolloutOptions options;
  options.camera_view = &view;
  options.camera_outputs.video_path = ::testing::TempDir() + "pour.mp4";
  TaskSpec task = s.task;
  task.particles = 100;
  // the library logs nothing, and neither do Bullet, OSMesa and OpenCV's video writer under it:
  // whatever reaches the process's stderr (file descriptor 2) during a rollout is caught here
  ::testing::internal::CaptureStderr();
  const RolloutRecord a =
      RunRollout(*s.mug, task, s.handle, s.pour, TrajectoryFrame::kWorld, 4, options);
  const std::string emitted = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(emitted, "");
  ASSERT_TRUE(a.has_camera);
  ASSERT_EQ(a.action_region.size(), a.frames.size());
  // the upright mug's opening is in view at the start, and seen edge-on (smaller) mid-pour
  EXPECT_TRUE(a.action_region.front().visible);
  EXPECT_GT(a.action_region.front().area_px, 100);
  const rendering::VideoInfo video = rendering::ReadVideoInfo(options.camera_outputs.video_path);
  EXPECT_EQ(video.frame_count, static_cast<int>(a.frames.size()));
  EXPECT_EQ(video.width, 320);
  // the camera changes nothing in the physics, and its states repeat bit for bit
  options.camera_outputs = {};
  const RolloutRecord b =
      RunRollout(*s.mug, task, s.handle, s.pour, TrajectoryFrame::kWorld, 4, options);
  EXPECT_EQ(RecordToJson(a, false), RecordToJson(b, false));
  RolloutOptions no_camera;
  const RolloutRecord c =
      RunRollout(*s.mug, task, s.handle, s.pour, TrajectoryFrame::kWorld, 4, no_camera);
  ASSERT_EQ(c.frames.size(), a.frames.size());
  EXPECT_EQ(c.final_frame().fates, a.final_frame().fates);
  EXPECT_TRUE(c.final_frame().X_WO.isApprox(a.final_frame().X_WO, 0));
}

// The occupancy grid is each cell's share of mask pixels, for image sizes that the grid does
// not divide and for one smaller than the grid (empty cells are 0).
TEST(RolloutCamera, OccupancyIsEachCellsShareOfTheMask) {
  const Fixture& s = Shared();
  for (const auto& [width, height] : {std::pair{320, 240}, std::pair{101, 77}, std::pair{9, 7}}) {
    rendering::CameraView view;
    rendering::Camera camera = s.task.camera;
    const double scale = double(width) / camera.width;
    camera.width = width;
    camera.height = height;
    camera.fx *= scale;
    camera.fy *= scale;
    camera.cx = 0.5 * (width - 1);
    camera.cy = 0.5 * (height - 1);
    RolloutCamera rollout_camera(&view, camera, *s.mug, s.task, {});
    RolloutFrame frame;
    frame.X_WO = s.task.X_WO;
    SceneState state;
    state.frame = &frame;
    const std::vector<Eigen::Vector3d> no_particles;
    state.particles = &no_particles;
    rollout_camera.Observe(state);
    const rendering::MaskImage& mask = view.mask();
    std::vector<double> covered(kOccupancyRows * kOccupancyColumns, 0), pixels(covered.size(), 0);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        const int cell =
            v * kOccupancyRows / height * kOccupancyColumns + u * kOccupancyColumns / width;
        pixels[cell] += 1;
        covered[cell] += mask.data[static_cast<size_t>(v) * width + u] != 0;
      }
    }
    ASSERT_EQ(rollout_camera.occupancy().size(), 1u);
    const std::vector<float>& cells = rollout_camera.occupancy().front();
    ASSERT_EQ(cells.size(), covered.size());
    double any = 0;
    for (size_t c = 0; c < cells.size(); ++c) {
      EXPECT_FLOAT_EQ(cells[c], pixels[c] ? covered[c] / pixels[c] : 0.0) << width << " cell " << c;
      any += cells[c];
    }
    if (width > 16) {
      EXPECT_GT(any, 0) << "the opening is in view at " << width << " px";
    }
  }
}

// CameraRegion::kTaskPart marks the handover's receiver part (the mug's handle) instead of the
// opening, and the gap to the gripper tells a hand clear of the handle from one on it.
TEST(RolloutCamera, TheTaskPartMarksTheHandleAndItsGapToTheGripper) {
  const Fixture& s = Shared();
  const TaskSpec task = LoadTaskSpec(kScenarios + "tasks/handover.yaml");
  const GraspCandidate body_top = LoadGraspFile(kScenarios + "grasps/blue_mug_body_top.yaml");
  const ObjectPart handle = CalcReceiverPart(*s.mug);
  ASSERT_EQ(handle.name, "handle");
  const Eigen::Vector2d handle_px = task.camera.Project(task.X_WO * handle.X_OP.translation());
  const Eigen::Vector2d opening_px =
      task.camera.Project(task.X_WO * s.mug->spec.FindPart("opening")->X_OP.translation());
  // the open hand at a grasp, over the mug at rest
  const auto observe = [&](CameraRegion region, const GraspCandidate& grasp) {
    rendering::CameraView view;
    RolloutCamera camera(&view, task.camera, *s.mug, task, {}, region, /*depth_gap=*/true);
    RolloutFrame frame;
    frame.X_WO = task.X_WO;
    frame.X_WE = task.X_WO * grasp.X_OG;
    SceneState state;
    state.frame = &frame;
    state.has_gripper = true;
    state.gripper = physics::CalcGripperGeometry(task.gripper, frame.X_WE, grasp.width);
    const std::vector<Eigen::Vector3d> no_particles;
    state.particles = &no_particles;
    camera.Observe(state);
    return camera.states().front();
  };
  const rendering::ActionRegionState opening = observe(CameraRegion::kOpening, body_top);
  const rendering::ActionRegionState clear = observe(CameraRegion::kTaskPart, body_top);
  const rendering::ActionRegionState on_handle = observe(CameraRegion::kTaskPart, s.handle);
  ASSERT_TRUE(opening.visible && clear.visible && on_handle.visible);
  EXPECT_LT((opening.centroid_px - opening_px).norm(), 5) << opening.centroid_px.transpose();
  EXPECT_LT((clear.centroid_px - handle_px).norm(), 5) << clear.centroid_px.transpose();
  // the body-top grasp keeps its pads 4 cm from the handle; the handle pinch is on it
  EXPECT_GT(clear.gripper_gap_px, 5);
  EXPECT_EQ(on_handle.gripper_gap_px, 1);
  // the depth camera measures it in metres
  EXPECT_LT(on_handle.gripper_gap_m, 0.02) << on_handle.gripper_gap_m;
  EXPECT_GT(clear.gripper_gap_m, 0.03) << clear.gripper_gap_m;
  EXPECT_THROW(ParseCameraRegion("handle", "--region"), InputError);
}

// One settled scene serves several candidates, in any order and from any thread, and each
// record is bit-identical (camera and particles included) to the rollout that settles afresh.
TEST(RolloutCamera, SharedSceneGivesTheRecordsOfFreshSettles) {
  const Fixture& s = Shared();
  TaskSpec task = s.task;
  task.particles = 100;
  const std::shared_ptr<const SettledScene> scene = SettleScene(*s.mug, task, 6);
  ASSERT_EQ(scene->status, RolloutStatus::kOk) << scene->message;
  EXPECT_EQ(scene->num_particles, 100);
  EXPECT_EQ(scene->frames.size(), scene->particle_positions.size());
  EXPECT_EQ(scene->state.steps,
            static_cast<int>(std::lround(task.settle_time / task.physics.time_step)));
  auto run = [&](const GraspCandidate& grasp, const SettledScene* shared) {
    rendering::CameraView view;
    RolloutOptions options;
    options.camera_view = &view;
    options.record_particles = true;
    return RecordToJson(
        shared ? RunRollout(*shared, *s.mug, task, grasp, s.pour, TrajectoryFrame::kWorld, options)
               : RunRollout(*s.mug, task, grasp, s.pour, TrajectoryFrame::kWorld, 6, options),
        false);
  };
  for (const GraspCandidate* grasp : {&s.flipped, &s.handle}) {
    // two threads read the one scene at once; the main thread settles its own
    std::string shared_a, shared_b;
    std::thread a([&] { shared_a = run(*grasp, scene.get()); });
    std::thread b([&] { shared_b = run(*grasp, scene.get()); });
    const std::string fresh = run(*grasp, nullptr);
    a.join();
    b.join();
    EXPECT_TRUE(fresh == shared_a) << grasp->id;  // (EXPECT_EQ would print megabytes)
    EXPECT_TRUE(fresh == shared_b) << grasp->id;
  }
  // a scene of other settings is refused, not silently used: a listed setting the settle reads
  // (here the particles' sleep threshold) is part of the scene's fingerprint
  TaskSpec other = task;
  other.particles = 60;
  EXPECT_THROW(RunRollout(*scene, *s.mug, other, s.handle, s.pour, TrajectoryFrame::kWorld),
               std::logic_error);
  TaskSpec sleepier = task;
  sleepier.liquid.linear_sleep_threshold = 0.03;
  EXPECT_THROW(RunRollout(*scene, *s.mug, sleepier, s.handle, s.pour, TrajectoryFrame::kWorld),
               std::logic_error);
}

// Threads asking for one key get one scene, settled once; a settle that throws throws to every
// caller; a key reused for other settings is refused.
TEST(SceneCache, SettlesEachKeyOnceForEveryThread) {
  const Fixture& s = Shared();
  TaskSpec task = s.task;
  task.particles = 50;
  SceneCache cache(2);
  std::shared_ptr<const SettledScene> a, b;
  std::thread first([&] { a = cache.Get(0, *s.mug, task, 6); });
  std::thread second([&] { b = cache.Get(0, *s.mug, task, 6); });
  first.join();
  second.join();
  EXPECT_EQ(a, b);
  EXPECT_EQ(cache.num_settled(), 1);
  EXPECT_NE(cache.Get(0, *s.mug, task, 7), a);
  EXPECT_EQ(cache.num_settled(), 2);
  TaskSpec more = task;
  more.particles = 60;
  EXPECT_THROW(cache.Get(0, *s.mug, more, 6), std::logic_error);
  TaskSpec overfilled = task;
  overfilled.particles = 100000;
  int thrown = 0;
  std::mutex mutex;
  auto ask = [&] {
    try {
      cache.Get(1, *s.mug, overfilled, 6);
    } catch (const InputError&) {
      std::lock_guard<std::mutex> lock(mutex);
      ++thrown;
    }
  };
  std::thread x(ask), y(ask);
  x.join();
  y.join();
  EXPECT_EQ(thrown, 2);
}

// A settle that went unstable ends every rollout from it there, without a world built from
// its broken state.
TEST(SceneCache, UnstableSceneEndsTheRolloutAtItsLastFrame) {
  const Fixture& s = Shared();
  TaskSpec task = s.task;
  task.particles = 50;
  SettledScene broken = *SettleScene(*s.mug, task, 6);
  broken.status = RolloutStatus::kSimUnstable;
  broken.message = "body 3 has a non-finite state";
  broken.state.particles[3].p_WB.x() = std::numeric_limits<double>::quiet_NaN();
  const RolloutRecord r =
      RunRollout(broken, *s.mug, task, s.handle, s.pour, TrajectoryFrame::kWorld);
  EXPECT_EQ(r.status, RolloutStatus::kSimUnstable);
  EXPECT_EQ(r.message, broken.message);
  EXPECT_EQ(r.frames.size(), broken.frames.size());
}

}  // namespace
}  // namespace sagat::scenarios
