#pragma once
/// @file
/// Liquid bookkeeping: where particles start and where each one is at every frame.

#include <array>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sagat/common/pose.h"
#include "sagat/physics/geometry.h"

namespace sagat::physics {

/// The spawn lattice's spacing terms (m), the one definition of them: the gap kept to the walls
/// and the seeded jitter, so that neighbours stand 2 · radius + 2 · kSpawnGap apart. Every
/// rollout spawns with them, and a cavity's capacity (scenarios/fill.h) counts with them.
inline constexpr double kSpawnGap = 0.6e-3;
inline constexpr double kSpawnJitter = 0.3e-3;

/// Lattice points for `count` particles of `radius` inside a cavity, filled from the floor
/// up, each at least radius + gap from the cavity's boundary; jittered by up to `jitter` (m)
/// from `rng`. Positions are in the object frame.
/// @throws InputError if the cavity is empty or cannot hold `count` particles below its rim.
std::vector<Eigen::Vector3d> SpawnInCavity(const Cavity& cavity, int count, double radius,
                                           double gap, double jitter, std::mt19937_64* rng);

/// How many particles SpawnInCavity can place with their tops at or below `max_z` (object
/// frame; the rim when higher): the lattice does not depend on the jitter's draws.
int CountSpawnSites(const Cavity& cavity, double radius, double gap, double jitter, double max_z);

/// Where a particle is.
enum class ParticleFate : uint8_t {
  kInSource = 0,      ///< in the held container's cavity
  kInTarget = 1,      ///< in the target receptacle's cavity
  kSpilledTable = 2,  ///< on the table (resting low, outside both)
  kSpilledFloor = 3,  ///< below the table top: falling beside it, on the floor (or tunnelled)
  kInFlight = 4,      ///< anywhere else: falling, or resting on the gripper or a rim
};
inline constexpr int kNumParticleFates = 5;
const char* FateName(ParticleFate fate);

using FateCounts = std::array<int, kNumParticleFates>;

/// The entry of `fate` in a per-fate array (FateCounts, or fractions): fates are read by name,
/// never by a raw index.
template <typename T>
constexpr const T& AtFate(const std::array<T, kNumParticleFates>& per_fate, ParticleFate fate) {
  return per_fate[static_cast<size_t>(fate)];
}

/// What was spilled: on the table plus on the floor.
template <typename T>
constexpr T Spilled(const std::array<T, kNumParticleFates>& per_fate) {
  return AtFate(per_fate, ParticleFate::kSpilledTable) +
         AtFate(per_fate, ParticleFate::kSpilledFloor);
}

/// The scene regions that decide fates.
struct FateRegions {
  const Cavity* source = nullptr;  ///< in the source object's frame
  Pose X_WSource = Pose::Identity();
  const Cavity* target = nullptr;  ///< Nullable: no target
  Pose X_WTarget = Pose::Identity();
  double table_top_z = 0;         ///< world z of the table top (m)
  Eigen::AlignedBox2d table_xy;   ///< the table's extent in world x, y
  double resting_height = 0.012;  ///< above the table top, a particle counts as on it (m)
  double rim_tolerance = 0.004;   ///< a particle up to this far above a rim is still inside (m)
  /// The table's slab: from table_top_z down by this (m); 0: no slab to check.
  double table_thickness = 0;
  /// World z of the floor (m); −∞: no floor to check. Under the table's top and above the
  /// floor (by resting_height) no particle can be: it passed through the table.
  double floor_z = -std::numeric_limits<double>::infinity();
  /// Nullable: the target's solid pieces (walls, base) in its frame.
  const std::vector<BoxPiece>* target_solid = nullptr;
  /// The particles' radius (m). A centre inside a solid (the table's slab, under the table's
  /// top; a piece of the target) has the whole contact depth of a radius or more behind it,
  /// which no loaded contact reaches (those sink a particle a few mm): it passed into the solid.
  /// The table's footprint is taken this far in from its edge, so that a particle falling past
  /// the edge is not counted.
  double particle_radius = 0.004;
};

/// Classifies each particle by where it is; @param[out] fates resized to p_W.size(). Returns
/// the counts, which always sum to the number of particles. @param[out] in_solid Nullable,
/// resized to p_W.size(): whether each particle's centre is where no particle can stay, inside
/// the target's solid, or under the table's top (particle_radius in from its edge) and above the
/// floor by more than resting_height. A falling particle's impact can put its centre there for a
/// step or two; one that stays there has passed through (a step or a solver too coarse for the
/// liquid, a target's base thinner than a particle). A fate is still the one its place gives
/// (below the table top: kSpilledFloor).
FateCounts ClassifyParticles(const std::vector<Eigen::Vector3d>& p_W, const FateRegions& regions,
                             std::vector<ParticleFate>* fates,
                             std::vector<bool>* in_solid = nullptr);

}  // namespace sagat::physics
