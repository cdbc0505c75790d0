#pragma once
// The physical check that an object holds liquid: filled and left on the table for 10 s (RunRollout
// with the gripper far away and no target), it keeps every particle in its cavity and stays put.
// Small cavities get fewer particles (what fits in about a third of their volume on the spawn
// lattice, and at most half their capacity below the rim), at most 200 to keep the suite near a
// minute.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "sagat/common/trajectory.h"
#include "sagat/physics/liquid.h"
#include "sagat/scenarios/fill.h"
#include "sagat/scenarios/rollout.h"

namespace sagat::test {

inline void ExpectHoldsLiquidAtRestFor10Seconds(const scenarios::ObjectModel& model) {
  using namespace scenarios;  // NOLINT: the rollout vocabulary
  TaskSpec task = DefaultPourTask();
  task.has_target = false;
  const double cell = std::pow(2 * task.liquid.radius + physics::kSpawnGap, 3);
  // shallow vessels (plates) fit fewer on the lattice below their rim: half of what fits
  const int half_capacity = std::max(1, CalcParticleCapacity(model, task) / 2);
  task.particles = std::min(
      half_capacity,
      std::clamp(static_cast<int>(0.35 * model.geometry.cavity.CalcVolume() / cell), 6, 200));
  task.settle_time = 10.0;
  task.close_time = 0.01;
  task.hold_time = 0;
  GraspCandidate away;
  away.X_OG.translation() = Eigen::Vector3d(0.5, 0.5, 0.3);
  const PoseTrajectory still({0.0, 0.01}, {Pose::Identity(), Pose::Identity()});
  const RolloutRecord r = RunRollout(model, task, away, still, TrajectoryFrame::kRelative, 2);
  EXPECT_EQ(r.num_particles, task.particles);
  for (const RolloutFrame& f : r.frames) {
    ASSERT_EQ(physics::AtFate(f.fates, physics::ParticleFate::kInSource), r.num_particles)
        << "at t = " << f.t;
  }
  // the object itself stays put
  EXPECT_LT((r.final_frame().X_WO.translation() - task.X_WO.translation()).norm(), 2e-3);
}

}  // namespace sagat::test
