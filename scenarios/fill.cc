#include "sagat/scenarios/fill.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <utility>

#include "sagat/common/error.h"
#include "sagat/physics/liquid.h"

namespace sagat::scenarios {
namespace {

int CountBelow(const physics::Cavity& cavity, const TaskSpec& task, double max_z) {
  return physics::CountSpawnSites(cavity, task.liquid.radius, physics::kSpawnGap,
                                  physics::kSpawnJitter, max_z);
}

// The training object, built once per file in a process.
std::shared_ptr<const ObjectModel> TrainingObject(const std::string& file) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const ObjectModel>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(file);
  if (it == cache.end()) it = cache.emplace(file, LoadObject(file)).first;
  return it->second;
}

// The fraction of the cavity's depth (floor to rim) below which the lattice holds n particles.
double DepthFractionOf(const physics::Cavity& cavity, const TaskSpec& task, int n) {
  const double floor = cavity.floor_z(), rim = cavity.rim_z();
  if (rim <= floor) return 1;
  double lo = floor, hi = rim;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (CountBelow(cavity, task, mid) >= n ? hi : lo) = mid;
  }
  return (hi - floor) / (rim - floor);
}

}  // namespace

int CalcParticleCapacity(const ObjectModel& object, const TaskSpec& task) {
  return CountBelow(object.geometry.cavity, task, object.geometry.cavity.rim_z());
}

void CheckFillFraction(double fill) {
  if (!(fill > 0 && fill <= 1)) {
    ThrowInputError("", "fill", "must be in (0, 1], got " + std::to_string(fill));
  }
}

FillChoice ChooseFill(const ObjectModel& object, const TaskSpec& task, const FillRequest& request) {
  FillChoice choice;
  choice.capacity = CalcParticleCapacity(object, task);
  const std::string& file = object.spec.file.empty() ? object.spec.name : object.spec.file;
  auto holds_none = [&] {
    ThrowInputError(file, "cavity",
                    "holds no particle of radius " + std::to_string(task.liquid.radius) +
                        " m, but task '" + task.name + "' fills it");
  };
  // what the user asked for
  if (request.particles >= 0) {
    if (request.particles > choice.capacity) {
      ThrowInputError(file, "cavity",
                      "holds only " + std::to_string(choice.capacity) + " particles of radius " +
                          std::to_string(task.liquid.radius) + " m below its rim, asked for " +
                          std::to_string(request.particles));
    }
    choice.particles = request.particles;
    choice.rule = "particles";
    return choice;
  }
  if (request.fill != 0) {
    CheckFillFraction(request.fill);
    if (choice.capacity == 0) holds_none();
    choice.particles = std::max(1, static_cast<int>(std::lround(request.fill * choice.capacity)));
    choice.rule = "fill";
    return choice;
  }
  if (task.particles == 0) {
    choice.rule = "task";
    return choice;
  }
  if (choice.capacity == 0) holds_none();
  // the task's fill carried over from the training object
  if (task.policy.object.empty()) {
    choice.particles = std::min(task.particles, choice.capacity);
    choice.rule = "task";
    return choice;
  }
  const std::shared_ptr<const ObjectModel> training = TrainingObject(task.policy.object);
  choice.training_capacity = CalcParticleCapacity(*training, task);
  if (task.kind == TaskKind::kShake) {
    // the same fraction of the depth, at least kMinShakeParticles
    const physics::Cavity& cavity = object.geometry.cavity;
    const double fraction = DepthFractionOf(training->geometry.cavity, task, task.particles);
    const double level = cavity.floor_z() + fraction * (cavity.rim_z() - cavity.floor_z());
    const int most = std::min(task.particles, choice.capacity);
    choice.particles =
        std::clamp(CountBelow(cavity, task, level), std::min(kMinShakeParticles, most), most);
    choice.rule = "depth";
    return choice;
  }
  const double carried =
      double(task.particles) * choice.capacity / std::max(1, choice.training_capacity);
  choice.particles = std::clamp(static_cast<int>(std::lround(carried)), 1,
                                std::min(task.particles, choice.capacity));
  choice.rule = "capacity";
  return choice;
}

TaskSpec WithFill(const ObjectModel& object, const TaskSpec& task, const FillRequest& request) {
  TaskSpec filled = task;
  filled.particles = ChooseFill(object, task, request).particles;
  return filled;
}

}  // namespace sagat::scenarios
