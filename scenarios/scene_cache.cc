#include "sagat/scenarios/scene_cache.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "sagat/common/error.h"

namespace sagat::scenarios {

SceneCache::SceneCache(size_t capacity) : capacity_(std::max<size_t>(capacity, 1)) {}

std::shared_ptr<const SettledScene> SceneCache::Get(
    uint64_t key, const ObjectModel& object, const TaskSpec& task, uint64_t seed,
    std::chrono::steady_clock::time_point deadline) {
  const std::pair<uint64_t, uint64_t> id{key, seed};
  std::promise<std::shared_ptr<const SettledScene>> promise;
  Scene scene;
  bool settle_here = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = scenes_.begin();
    while (it != scenes_.end() && it->first != id) ++it;
    if (it != scenes_.end()) {
      scenes_.splice(scenes_.begin(), scenes_, it);
      scene = it->second;
    } else {
      scene = promise.get_future().share();
      scenes_.emplace_front(id, scene);
      if (scenes_.size() > capacity_) scenes_.pop_back();
      settle_here = true;
      ++num_settled_;
    }
  }
  if (settle_here) {
    try {
      promise.set_value(SettleScene(object, task, seed, deadline));
    } catch (...) {
      promise.set_exception(std::current_exception());
    }
  }
  std::shared_ptr<const SettledScene> settled = scene.get();
  if (settled->fingerprint != CalcSceneFingerprint(object, task)) {
    throw std::logic_error("SceneCache: key " + std::to_string(key) +
                           " was used for another object or task (a scene of '" +
                           settled->object_name + "')");
  }
  return settled;
}

int SceneCache::num_settled() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return num_settled_;
}

}  // namespace sagat::scenarios
