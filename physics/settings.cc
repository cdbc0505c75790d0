#include "sagat/physics/settings.h"

#include <cmath>
#include <mutex>
#include <sstream>

#include <BulletDynamics/Dynamics/btRigidBody.h>

#include "sagat/common/error.h"

namespace sagat::physics {

bool PhysicsSettings::IsValid(std::string* error) const {
  std::ostringstream s;
  if (!(time_step >= kMinTimeStep && time_step <= 0.02))
    s << "time_step must be in [" << kMinTimeStep << ", 0.02] s, got " << time_step;
  else if (solver_iterations < 1 || solver_iterations > 1000)
    s << "solver_iterations must be in [1, 1000], got " << solver_iterations;
  else if (!(gravity >= 0 && std::isfinite(gravity)))
    s << "gravity must be ≥ 0, got " << gravity;
  else if (!(collision_margin > 0 && collision_margin < 0.01))
    s << "collision_margin must be in (0, 0.01) m, got " << collision_margin;
  else if (!(contact_breaking_threshold > 0 && contact_breaking_threshold < 0.05))
    s << "contact_breaking_threshold must be in (0, 0.05) m, got " << contact_breaking_threshold;
  else if (!(broadphase_margin >= 0 && broadphase_margin < 0.05))
    s << "broadphase_margin must be in [0, 0.05) m, got " << broadphase_margin;
  else if (!(max_speed > 0))
    s << "max_speed must be positive, got " << max_speed;
  else if (!(world_half_extent > 1))
    s << "world_half_extent must exceed 1 m, got " << world_half_extent;
  else if (!(freeze_speed >= 0 && freeze_speed < 1) || !(freeze_time >= 0))
    s << "freeze_speed must be in [0, 1) m/s and freeze_time ≥ 0, got " << freeze_speed << ", "
      << freeze_time;
  if (error) *error = s.str();
  return s.str().empty();
}

namespace {
std::once_flag g_once;
}  // namespace

void InitializeBulletGlobals() {
  std::call_once(g_once, [] {
    // settled particles may sleep after 0.5 s below the sleeping thresholds
    gDeactivationTime = btScalar(0.5);
  });
}

const char* BulletPrecision() { return sizeof(btScalar) == sizeof(double) ? "double" : "float"; }

BulletGlobals ReadBulletGlobals() { return {gDeactivationTime}; }

}  // namespace sagat::physics
