#pragma once
/// @file
/// How much liquid a rollout carries: one rule for every command that fills an object.
///
/// The task's fill is the training object's (`liquid.particles` of the task file, taught on
/// `policy.object`). Another object gets it carried over by cavity capacity, the particles the
/// spawn lattice fits below the rim:
///
///     pour, handover:  N = min(N_task, round(N_task · cap / cap_training))
///     shake:           N = the particles below the same fraction of the cavity's depth as the
///                      task's fill in the training object (at least kMinShakeParticles, at
///                      most N_task), so a shallow container gets a shallow fill
///
/// unless the user asks for a count (`--particles`) or a fraction of the capacity (`--fill`).
/// A request the cavity cannot hold is an InputError naming the object file.

#include <string>

#include "sagat/scenarios/object.h"
#include "sagat/scenarios/task.h"

namespace sagat::scenarios {

/// The fewest particles a shake carries (the criterion judges fractions of them).
inline constexpr int kMinShakeParticles = 4;

/// The particles of the task's liquid radius the spawn lattice (physics::kSpawnGap,
/// physics::kSpawnJitter) fits in the object's cavity below its rim (0 for a solid object): the
/// one definition of a cavity's capacity. The lattice does not depend on the seed.
int CalcParticleCapacity(const ObjectModel& object, const TaskSpec& task);

/// What a user asked for; negative or 0 means "not given".
struct FillRequest {
  int particles = -1;  ///< an explicit count
  double fill = 0;     ///< a fraction of the capacity, in (0, 1]
};

/// The fill chosen for one object and task, and why.
struct FillChoice {
  int particles = 0;
  int capacity = 0;           ///< of this object
  int training_capacity = 0;  ///< of the training object (0 if the task names none)
  std::string rule;           ///< "particles", "fill", "capacity", "depth" or "task"
};

/// Throws unless `fill` is a fraction of the capacity in (0, 1].
/// @throws InputError naming "fill" and the value.
void CheckFillFraction(double fill);

/// Chooses the fill by the rule above. The training object's capacity is computed once per
/// file and radius in a process (thread-safe).
/// @throws InputError naming the object file if the object holds no particle but the task or
///   the request wants liquid, or if the requested count does not fit; naming "fill" for a
///   fraction outside (0, 1].
FillChoice ChooseFill(const ObjectModel& object, const TaskSpec& task,
                      const FillRequest& request = {});

/// The task with its particle count set by ChooseFill.
TaskSpec WithFill(const ObjectModel& object, const TaskSpec& task, const FillRequest& request = {});

}  // namespace sagat::scenarios
