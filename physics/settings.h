#pragma once
/// @file
/// Physics settings that change outcomes: every record stores the ones it ran with.

#include <string>

namespace sagat::physics {

/// Bullet settings for a rollout. Changing any of them changes pour outcomes, so they are
/// pinned here and recorded with every result. Defaults are the measured ones of the README's
/// physical model.
/// The shortest time step a world takes (s): 10 kHz; shorter ones run for hours.
inline constexpr double kMinTimeStep = 1e-4;

struct PhysicsSettings {
  double time_step = 1.0 / 240.0;            ///< fixed step h (s); 240 Hz keeps v·h below r
  int solver_iterations = 10;                ///< sequential-impulse iterations per step
  double gravity = 9.81;                     ///< m/s², along −z
  double collision_margin = 1e-3;            ///< margin of every collision shape (m)
  double contact_breaking_threshold = 1e-3;  ///< absolute, per world (m)
  /// Bullet's DBVT margin (m): recorded, but the sweep-and-prune broadphase of every world
  /// does not use it
  double broadphase_margin = 1e-3;
  bool particle_ccd = true;  ///< continuous collision for liquid particles
  /// A body faster than this (m/s) is unstable. Nothing in a table-top task moves faster than
  /// a drop from the table to the floor (≈ 4.5 m/s) or the hand (≈ 2 m/s).
  double max_speed = 10.0;
  double world_half_extent = 3.0;  ///< broadphase bounds, ±(m) around the origin
  /// Liquid that has come to rest in the static target (slower than freeze_speed at every
  /// recorded frame for freeze_time) is made static where it lies: it still carries the liquid
  /// that lands on it, but stops costing solver time. Its fate stays "in target". 0 disables.
  double freeze_speed = 0.02;  ///< m/s
  double freeze_time = 0.1;    ///< s

  /// The field list (common/fields.h): records, fingerprints and task files use it.
  template <typename Self, typename Visitor>
  static void VisitFields(Self& self, Visitor&& visit) {
    visit("time_step", self.time_step);
    visit("solver_iterations", self.solver_iterations);
    visit("gravity", self.gravity);
    visit("collision_margin", self.collision_margin);
    visit("contact_breaking_threshold", self.contact_breaking_threshold);
    visit("broadphase_margin", self.broadphase_margin);
    visit("particle_ccd", self.particle_ccd);
    visit("max_speed", self.max_speed);
    visit("world_half_extent", self.world_half_extent);
    visit("freeze_speed", self.freeze_speed);
    visit("freeze_time", self.freeze_time);
  }

  /// @return false and an explanation if a value is out of range.
  bool IsValid(std::string* error) const;
};

/// Sets the one Bullet global sagat changes (the deactivation time, the same for every world),
/// once per process, before any world exists. Thread-safe. The contact breaking threshold is
/// the world's own (World applies it to its manifolds and bounding boxes); Bullet's DBVT
/// margin global is not used by the sweep-and-prune broadphase every world builds.
void InitializeBulletGlobals();

/// "float" or "double": the precision of the Bullet build in use, for records.
const char* BulletPrecision();

/// The current values of the Bullet globals sagat sets, for tests and records.
struct BulletGlobals {
  double deactivation_time;
};
BulletGlobals ReadBulletGlobals();

}  // namespace sagat::physics
