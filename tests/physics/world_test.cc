#include "sagat/physics/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <thread>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/rng.h"
#include "sagat/physics/liquid.h"
#include "sagat/physics/shapes.h"

namespace sagat::physics {
namespace {

BoxPiece Table() {
  BoxPiece table;
  table.X_OB.translation() = Eigen::Vector3d(0.1, 0, -0.02);
  table.half_extents = Eigen::Vector3d(0.6, 0.45, 0.02);
  return table;
}

RigidBodyDesc Mug(ObjectGeometry* geometry) {
  CupParams cup;
  cup.has_handle = true;
  *geometry = BuildCup(cup);
  RigidBodyDesc d;
  d.collision = geometry->collision;
  d.mass = CalcMassProperties(geometry->solid, 2000, 1e-3);
  return d;
}

TEST(World, FreeFallMatchesTheAnalyticSolution) {
  PhysicsSettings settings;
  World world(settings, 1);
  RigidBodyDesc box;
  box.collision.push_back({Pose::Identity(), Eigen::Vector3d(0.01, 0.01, 0.01)});
  box.mass.mass = 0.1;
  box.mass.inertia_O = 0.1 * 0.0002 / 6 * Eigen::Matrix3d::Identity();
  world.AddObject(box, MakePose(Eigen::Vector3d(0, 0, 2.0), Eigen::Quaterniond::Identity()));
  const int n = 240;
  for (int i = 0; i < n; ++i) world.Step();
  const double t = n * settings.time_step;
  const double h = settings.time_step;
  const double z = world.object_pose().translation().z();
  // semi-implicit Euler falls g t h / 2 further than the continuous solution
  const double analytic = 2.0 - 0.5 * settings.gravity * t * t;
  EXPECT_NEAR(z, analytic - 0.5 * settings.gravity * t * h, 1e-4);
  EXPECT_NEAR(z, analytic, 0.5 * settings.gravity * t * h + 1e-4);
  EXPECT_NEAR(world.object_linear_velocity().z(), -settings.gravity * t, 1e-4);
}

// The mug on the table with `particles` particles spawned in its cavity (seed 3); returns them.
std::vector<Eigen::Vector3d> AddFilledMug(World* world, ObjectGeometry* mug, int particles) {
  world->AddStaticBox(Table(), 0.8);
  const Pose X_WO = MakePose(Eigen::Vector3d(0, 0, 0.0005), Eigen::Quaterniond::Identity());
  world->AddObject(Mug(mug), X_WO);
  std::mt19937_64 rng = MakeGenerator(3);
  auto p = SpawnInCavity(mug->cavity, particles, 0.004, kSpawnGap, kSpawnJitter, &rng);
  for (auto& q : p) q = X_WO * q;
  world->AddParticles(p, LiquidParams{});
  return p;
}

TEST(World, FilledMugAtRestKeepsEveryParticleFor10Seconds) {
  ObjectGeometry mug;
  World world(PhysicsSettings{}, 3);
  auto p = AddFilledMug(&world, &mug, 300);
  FateRegions regions;
  regions.source = &mug.cavity;
  regions.table_xy = Eigen::AlignedBox2d(Eigen::Vector2d(-0.5, -0.45), Eigen::Vector2d(0.7, 0.45));
  std::vector<ParticleFate> fates;
  for (int i = 1; i <= 2400; ++i) {
    world.Step();
    if (i % 240 != 0) continue;
    world.GetParticlePositions(&p);
    regions.X_WSource = world.object_pose();
    const FateCounts counts = ClassifyParticles(p, regions, &fates);
    ASSERT_EQ(AtFate(counts, ParticleFate::kInSource), 300) << "at t = " << world.time();
    // none inside a wall or below the table
    for (const auto& q : p) {
      EXPECT_FALSE(mug.solid.Contains(world.object_pose().inverse() * q));
      EXPECT_GT(q.z(), 0);
    }
  }
  EXPECT_TRUE(world.CheckStable(nullptr));
}

// Lifts the mug by its handle 15 cm, then tilts it 110° about the approach axis.
struct CarryResult {
  bool contact;
  double lift;      // m the mug rose
  double rotation;  // rad the mug turned in the hand
};
CarryResult CarryByHandle(double grip_force, double friction) {
  ObjectGeometry mug;
  World world(PhysicsSettings{}, 5);
  world.AddStaticBox(Table(), 0.8);
  world.AddObject(Mug(&mug),
                  MakePose(Eigen::Vector3d(0, 0, 0.0005), Eigen::Quaterniond::Identity()));
  for (int i = 0; i < 60; ++i) world.Step();
  Pose X_OE = Pose::Identity();
  X_OE.linear() << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  X_OE.translation() = Eigen::Vector3d(0.07, 0, 0.0475);
  const Pose X_WE0 = world.object_pose() * X_OE;
  GripperParams gripper;
  gripper.grip_force = grip_force;
  gripper.friction = friction;
  world.AddGripper(gripper, X_WE0, 0.03);
  Pose X_EO_held = Pose::Identity();
  for (int i = 0; i < 960; ++i) {
    const double t = i / 240.0;
    auto ramp = [](double s) {
      s = std::clamp(s, 0.0, 1.0);
      return s * s * s * (10 - 15 * s + 6 * s * s);
    };
    Pose X = X_WE0;
    X.translation().z() += 0.15 * ramp((t - 0.3) / 1.0);
    X.linear() =
        Eigen::AngleAxisd(-110 * M_PI / 180 * ramp((t - 1.5) / 1.5), Eigen::Vector3d::UnitX())
            .toRotationMatrix() *
        X_WE0.linear();
    world.SetGripperTarget(X);
    world.Step();
    if (i == 60) X_EO_held = world.gripper_pose().inverse() * world.object_pose();
  }
  const Pose X_EO = world.gripper_pose().inverse() * world.object_pose();
  return {world.grasp_state().in_contact, world.object_pose().translation().z(),
          Eigen::AngleAxisd(X_EO_held.linear().transpose() * X_EO.linear()).angle()};
}

TEST(Grasp, FirmHandleGraspCarriesTheMug) {
  const CarryResult r = CarryByHandle(60, 0.8);
  EXPECT_TRUE(r.contact);
  EXPECT_GT(r.lift, 0.14);
  EXPECT_LT(r.rotation, 2 * M_PI / 180);
}

TEST(Grasp, WeakGripDropsTheMug) {
  const CarryResult r = CarryByHandle(3, 0.5);  // 2 μ F = 3 N < weight 2.5 N · margin
  EXPECT_LT(r.lift, 0.06);
}

TEST(Grasp, LowFrictionTurnsTheMugInTheFingers) {
  const CarryResult r = CarryByHandle(10, 0.3);
  EXPECT_GT(r.rotation, 30 * M_PI / 180);
}

// A frozen particle keeps its place, leaves the solver and still carries the liquid that
// lands on it; the others are simulated as before.
TEST(World, FrozenParticleStaysAndCarriesAParticleDroppedOnIt) {
  World world(PhysicsSettings{}, 13);
  world.AddStaticBox(Table(), 0.8);
  const double r = LiquidParams{}.radius;
  world.AddParticles({Eigen::Vector3d(0, 0, r), Eigen::Vector3d(0.05, 0, r)}, LiquidParams{});
  for (int i = 0; i < 60; ++i) world.Step();
  std::vector<Eigen::Vector3d> p;
  world.GetParticlePositions(&p);
  const Eigen::Vector3d resting = p[0];
  world.FreezeParticle(0);
  world.FreezeParticle(0);  // a no-op
  EXPECT_EQ(world.num_frozen_particles(), 1);
  EXPECT_EQ(world.num_active_particles(), 1);
  // a third particle dropped 5 cm onto the frozen one, slightly off its top
  world.AddParticles({resting + Eigen::Vector3d(0.5 * r, 0, 0.05)}, LiquidParams{});
  for (int i = 0; i < 240; ++i) world.Step();
  world.GetParticlePositions(&p);
  std::vector<Eigen::Vector3d> v;
  world.GetParticleVelocities(&v);
  EXPECT_EQ(p[0], resting);
  EXPECT_EQ(v[0], Eigen::Vector3d::Zero());
  // the dropped particle hit the frozen one (it did not pass through) and rolled off onto
  // the table beside it, pushing nothing
  EXPECT_GT((p[2] - p[0]).norm(), 2 * r - 1e-4);
  EXPECT_NEAR(p[2].z(), r, 1e-3);
  EXPECT_GT(p[2].x(), p[0].x() + r);
  EXPECT_TRUE(world.CheckStable(nullptr));
}

TEST(World, SameSeedGivesBitIdenticalStates) {
  auto run = [] {
    ObjectGeometry mug;
    World world(PhysicsSettings{}, 11);
    world.AddStaticBox(Table(), 0.8);
    world.AddObject(Mug(&mug),
                    MakePose(Eigen::Vector3d(0, 0, 0.0005), Eigen::Quaterniond::Identity()));
    std::mt19937_64 rng = MakeGenerator(11);
    auto p = SpawnInCavity(mug.cavity, 100, 0.004, kSpawnGap, kSpawnJitter, &rng);
    world.AddParticles(p, LiquidParams{});
    for (int i = 0; i < 240; ++i) world.Step();
    world.GetParticlePositions(&p);
    return p;
  };
  const auto a = run();
  const auto b = run();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
}

// A world restored from a captured state starts exactly there, runs bit-identically to any
// other world restored from it, and continues the physics of the captured world closely (only
// the contact caches start empty).
TEST(World, RestoredStateContinuesTheCapturedWorld) {
  ObjectGeometry mug;
  const RigidBodyDesc desc = Mug(&mug);
  const Pose X_WO = MakePose(Eigen::Vector3d(0, 0, 0.0005), Eigen::Quaterniond::Identity());
  auto build = [&](const Pose& X, const std::vector<Eigen::Vector3d>& p_W) {
    auto world = std::make_unique<World>(PhysicsSettings{}, 5);
    world->AddStaticBox(Table(), 0.8);
    world->AddObject(desc, X);
    world->AddParticles(p_W, LiquidParams{});
    return world;
  };
  std::mt19937_64 rng = MakeGenerator(5);
  std::vector<Eigen::Vector3d> spawn =
      SpawnInCavity(mug.cavity, 200, 0.004, kSpawnGap, kSpawnJitter, &rng);
  for (auto& q : spawn) q = X_WO * q;
  spawn.emplace_back(0.4, 0.3, 0.004);  // one on the table, away from the mug, to freeze
  auto original = build(X_WO, spawn);
  for (int i = 0; i < 60; ++i) original->Step();  // still settling: the particles move
  original->FreezeParticle(200);                  // a frozen one is carried over too
  const WorldState captured = original->CaptureState();
  ASSERT_EQ(captured.particles.size(), 201u);
  EXPECT_EQ(captured.steps, 60);
  EXPECT_TRUE(captured.frozen[200]);

  auto restore = [&] {
    auto world = build(original->object_pose(), captured.particle_positions());
    world->RestoreState(captured);
    return world;
  };
  auto a = restore();
  auto b = restore();
  // exactly the captured state
  const WorldState again = a->CaptureState();
  EXPECT_EQ(again.steps, captured.steps);
  EXPECT_DOUBLE_EQ(a->time(), original->time());
  EXPECT_EQ(again.object.R_WB, captured.object.R_WB);
  EXPECT_EQ(again.object.p_WB, captured.object.p_WB);
  EXPECT_EQ(again.object.v_W, captured.object.v_W);
  EXPECT_EQ(again.object.w_W, captured.object.w_W);
  EXPECT_EQ(again.object.activation_state, captured.object.activation_state);
  EXPECT_EQ(again.frozen, captured.frozen);
  EXPECT_EQ(a->num_frozen_particles(), 1);
  for (size_t i = 0; i < captured.particles.size(); ++i) {
    EXPECT_EQ(again.particles[i].p_WB, captured.particles[i].p_WB);
    EXPECT_EQ(again.particles[i].v_W, captured.particles[i].v_W);
    EXPECT_EQ(again.particles[i].w_W, captured.particles[i].w_W);
    EXPECT_EQ(again.particles[i].activation_state, captured.particles[i].activation_state);
    EXPECT_EQ(again.particles[i].deactivation_time, captured.particles[i].deactivation_time);
  }
  std::vector<Eigen::Vector3d> pa, pb, po;
  for (int i = 0; i < 48; ++i) {
    original->Step();
    a->Step();
    b->Step();
  }
  original->GetParticlePositions(&po);
  a->GetParticlePositions(&pa);
  b->GetParticlePositions(&pb);
  double largest = 0, moved = 0;
  EXPECT_EQ(pa[200], captured.particles[200].p_WB);  // frozen where it was
  for (size_t i = 0; i < 200; ++i) {
    EXPECT_EQ(pa[i], pb[i]) << "particle " << i;
    largest = std::max(largest, (pa[i] - po[i]).norm());
    moved = std::max(moved, (po[i] - captured.particles[i].p_WB).norm());
  }
  EXPECT_GT(moved, 1e-3);  // the liquid was in motion across the restore
  std::printf("restore: liquid moved up to %.3f mm, restored world off by up to %.3f mm\n",
              1e3 * moved, 1e3 * largest);
  EXPECT_LT(largest, 0.5 * moved) << "the restored world drifted from the captured one";
  EXPECT_NEAR((a->object_pose().translation() - original->object_pose().translation()).norm(), 0,
              1e-4);
}

TEST(Liquid, FatesSumToTheParticleCount) {
  ObjectGeometry mug;
  Mug(&mug);
  std::mt19937_64 rng = MakeGenerator(2);
  std::vector<Eigen::Vector3d> p =
      SpawnInCavity(mug.cavity, 50, 0.004, kSpawnGap, kSpawnJitter, &rng);
  p.emplace_back(0.3, 0.0, 0.002);  // on the table
  p.emplace_back(0.3, 0.0, -0.7);   // on the floor
  p.emplace_back(0.3, 0.0, 0.3);    // in the air
  FateRegions regions;
  regions.source = &mug.cavity;
  regions.table_xy = Eigen::AlignedBox2d(Eigen::Vector2d(-0.5, -0.45), Eigen::Vector2d(0.7, 0.45));
  std::vector<ParticleFate> fates;
  const FateCounts c = ClassifyParticles(p, regions, &fates);
  EXPECT_EQ(AtFate(c, ParticleFate::kInSource), 50);
  EXPECT_EQ(AtFate(c, ParticleFate::kSpilledTable), 1);
  EXPECT_EQ(AtFate(c, ParticleFate::kSpilledFloor), 1);
  EXPECT_EQ(AtFate(c, ParticleFate::kInFlight), 1);
  EXPECT_EQ(std::accumulate(c.begin(), c.end(), 0), static_cast<int>(p.size()));
}

// A particle's fate comes from its place: with its centre under the table's top or inside the
// target's base it has passed into a solid (a contact that deep is never a loaded one), which
// in_solid reports (a rollout where it stays there is sim_unstable).
TEST(Liquid, ParticlesInsideTheTableOrTheTargetAreCountedAsTunnelled) {
  ObjectGeometry mug;
  Mug(&mug);
  FateRegions regions;
  regions.source = &mug.cavity;
  regions.X_WTarget.translation() = Eigen::Vector3d(0.3, 0, 0);
  BoxPiece base;  // a target's 2 cm base on the table
  base.X_OB.translation() = Eigen::Vector3d(0, 0, 0.01);
  base.half_extents = Eigen::Vector3d(0.05, 0.05, 0.01);
  const std::vector<BoxPiece> target_solid = {base};
  regions.target_solid = &target_solid;
  regions.table_xy = Eigen::AlignedBox2d(Eigen::Vector2d(-0.5, -0.45), Eigen::Vector2d(0.7, 0.45));
  regions.table_thickness = 0.04;
  regions.particle_radius = 0.004;
  const std::vector<Eigen::Vector3d> p = {
      {-0.2, 0.0, 0.004},    // resting on the table
      {-0.2, 0.0, -0.02},    // inside the table's slab
      {0.69, 0.0, 0.001},    // pressed into the table, less than its radius
      {0.1, 0.2, -0.002},    // its centre under the table's top: wedged under a thin base
      {0.8, 0.0, -0.3},      // past the table's edge, falling
      {0.698, 0.0, -0.002},  // sliding down the table's side
      {0.3, 0.0, 0.01},      // inside the target's base
      {0.3, 0.0, 0.022},     // pressed into the base, less than its radius
      {0.2, 0.1, -0.4},      // under the table, above the floor: through the table
      {0.2, 0.1, -0.745},    // on the floor under the table
  };
  std::vector<ParticleFate> fates;
  std::vector<bool> in_solid;
  const FateCounts c = ClassifyParticles(p, regions, &fates, &in_solid);
  ASSERT_EQ(in_solid.size(), p.size());
  // no floor given: the slab (twice) and the target
  EXPECT_EQ(in_solid,
            (std::vector<bool>{false, true, false, true, false, false, true, false, false, false}));
  regions.floor_z = -0.75;
  ClassifyParticles(p, regions, &fates, &in_solid);
  EXPECT_EQ(in_solid, (std::vector<bool>{false, true, false, true, false, false, true, false, true,
                                         false}));  // and under the table
  EXPECT_EQ(fates[9], ParticleFate::kSpilledFloor);
  EXPECT_EQ(fates[0], ParticleFate::kSpilledTable);
  EXPECT_EQ(fates[1], ParticleFate::kSpilledFloor);
  EXPECT_EQ(fates[3], ParticleFate::kSpilledFloor);
  EXPECT_EQ(std::accumulate(c.begin(), c.end(), 0), static_cast<int>(p.size()));
  // without a slab or a target solid nothing is checked
  regions.table_thickness = 0;
  regions.target_solid = nullptr;
  ClassifyParticles(p, regions, &fates, &in_solid);
  EXPECT_EQ(std::count(in_solid.begin(), in_solid.end(), true), 0);
}

TEST(Liquid, OverfillIsRejected) {
  ObjectGeometry mug;
  Mug(&mug);
  std::mt19937_64 rng = MakeGenerator(2);
  EXPECT_THROW(SpawnInCavity(mug.cavity, 5000, 0.004, kSpawnGap, kSpawnJitter, &rng), InputError);
}

// Particle positions after 0.5 s of liquid settling in the mug, in a world of its own.
std::vector<Eigen::Vector3d> SettleWithThreshold(double threshold) {
  PhysicsSettings settings;
  settings.contact_breaking_threshold = threshold;
  ObjectGeometry mug;
  World world(settings, 3);
  auto p = AddFilledMug(&world, &mug, 150);
  for (int i = 0; i < 120; ++i) world.Step();
  world.GetParticlePositions(&p);
  return p;
}

TEST(World, ContactThresholdIsPerWorldSoWorldsOfDifferentThresholdsRunSideBySide) {
  const auto a = SettleWithThreshold(1e-3);
  const auto b = SettleWithThreshold(4e-3);
  EXPECT_NE(a, b);  // the threshold matters
  // again, after a world of another threshold, and both at once on two threads
  EXPECT_EQ(SettleWithThreshold(1e-3), a);
  std::vector<Eigen::Vector3d> a2, b2;
  std::thread ta([&] { a2 = SettleWithThreshold(1e-3); });
  std::thread tb([&] { b2 = SettleWithThreshold(4e-3); });
  ta.join();
  tb.join();
  EXPECT_EQ(a2, a);
  EXPECT_EQ(b2, b);
}

}  // namespace
}  // namespace sagat::physics
