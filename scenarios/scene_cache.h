#pragma once
/// @file
/// Settled scenes shared by the candidates of one scene: the settle of the liquid depends on the
/// object, the task and the seed only, so it is computed once and every candidate's rollout
/// starts from it (RolloutOptions::scene).

#include <chrono>
#include <cstdint>
#include <future>
#include <list>
#include <memory>
#include <mutex>
#include <utility>

#include "sagat/scenarios/object.h"
#include "sagat/scenarios/rollout.h"
#include "sagat/scenarios/task.h"

namespace sagat::scenarios {

/// A bounded cache of settled scenes, keyed by a caller's scene key (e.g. a batch's job index)
/// and the seed. The first caller of a key settles the scene; callers in other threads wait for
/// it instead of settling it again. Up to `capacity` scenes are kept (least recently used go
/// first); a scene evicted and asked for again is settled again, identically.
/// Thread-safe.
class SceneCache {
 public:
  explicit SceneCache(size_t capacity = 8);
  SceneCache(const SceneCache&) = delete;
  SceneCache& operator=(const SceneCache&) = delete;

  /// The scene of (object, task, seed) under `key`. One key must always come with the same
  /// object and task (checked on CalcSceneFingerprint(); std::logic_error otherwise).
  /// The caller that settles the scene gives it `deadline` (SettleScene()); a settle that passed
  /// it is a kTimedOut scene, cached like any other.
  /// @throws as SettleScene(), to every caller of that key and seed (a failed settle stays
  ///   cached like a scene).
  std::shared_ptr<const SettledScene> Get(uint64_t key, const ObjectModel& object,
                                          const TaskSpec& task, uint64_t seed,
                                          std::chrono::steady_clock::time_point deadline =
                                              std::chrono::steady_clock::time_point::max());

  /// Scenes settled so far (a cost diagnostic).
  int num_settled() const;

 private:
  using Scene = std::shared_future<std::shared_ptr<const SettledScene>>;
  size_t capacity_;
  mutable std::mutex mutex_;
  std::list<std::pair<std::pair<uint64_t, uint64_t>, Scene>> scenes_;  // most recent first
  int num_settled_ = 0;
};

}  // namespace sagat::scenarios
