#include "sagat/batch/pool.h"

#include <map>
#include <mutex>
#include <stdexcept>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sagat/common/rng.h"
#include "sagat/physics/world.h"

namespace sagat::batch {
namespace {

// A real, cheap evaluation: a box dropped onto a table from a seeded height, 0.5 s of Bullet.
class DropWorker : public Worker {
 public:
  ItemResult Evaluate(const WorkItem& item) override {
    if (item.id == "throws") throw std::runtime_error("injected failure");
    if (item.id == "broken") throw std::logic_error("broken invariant");
    std::mt19937_64 rng = MakeGenerator(42, item.index);
    const double height = std::uniform_real_distribution<double>(0.05, 0.3)(rng);
    physics::World world(physics::PhysicsSettings{}, item.index);
    physics::BoxPiece table;
    table.X_OB.translation() = Eigen::Vector3d(0, 0, -0.02);
    table.half_extents = Eigen::Vector3d(0.5, 0.5, 0.02);
    world.AddStaticBox(table, 0.8);
    physics::RigidBodyDesc box;
    box.collision.push_back({Pose::Identity(), Eigen::Vector3d(0.02, 0.02, 0.02)});
    box.mass.mass = 0.1;
    box.mass.inertia_O = 0.1 * 0.0016 / 6 * Eigen::Matrix3d::Identity();
    const Eigen::Quaterniond q(
        Eigen::AngleAxisd(0.3 * item.index, Eigen::Vector3d(1, 1, 0).normalized()));
    world.AddObject(box, MakePose(Eigen::Vector3d(0, 0, height), q));
    for (int i = 0; i < 120; ++i) world.Step();
    nlohmann::json j;
    j["id"] = item.id;
    j["z"] = world.object_pose().translation().z();
    j["qw"] = Eigen::Quaterniond(world.object_pose().rotation()).w();
    return {item.id, j.dump(), false};
  }
};

std::vector<WorkItem> Items(int n) {
  std::vector<WorkItem> items;
  for (int i = 0; i < n; ++i)
    items.push_back({static_cast<size_t>(i), "item" + std::to_string(1000 + i)});
  return items;
}

std::map<std::string, std::string> RunPool(const std::vector<WorkItem>& items, int threads,
                                           PoolSummary* summary = nullptr,
                                           WorkerErrors errors = WorkerErrors::kRecord) {
  std::map<std::string, std::string> results;
  const PoolSummary s = RunThreadPool(
      items, [] { return std::make_unique<DropWorker>(); }, threads,
      [&](ItemResult r) { results[r.id] = r.json; }, errors);
  if (summary) *summary = s;
  return results;
}

TEST(ThreadPool, ResultsDoNotDependOnTheThreadCount) {
  const auto items = Items(12);
  const auto one = RunPool(items, 1);
  EXPECT_EQ(one.size(), 12u);
  EXPECT_EQ(RunPool(items, 2), one);
  EXPECT_EQ(RunPool(items, 4), one);
}

TEST(ThreadPool, AThrowingItemIsRecordedAndTheRestGoOn) {
  auto items = Items(6);
  items[2].id = "throws";
  PoolSummary summary;
  const auto results = RunPool(items, 2, &summary);
  EXPECT_EQ(results.size(), 6u);
  EXPECT_EQ(summary.failed, 1u);
  const nlohmann::json error = nlohmann::json::parse(results.at("throws"));
  EXPECT_EQ(error["status"], "error");
  EXPECT_EQ(error["message"], "injected failure");
  // every other result equals a clean run's
  const auto clean = RunPool(Items(6), 1);
  for (const auto& [id, json] : results) {
    if (id != "throws") {
      EXPECT_EQ(json, clean.at(id));
    }
  }
}

TEST(ThreadPool, PropagateStopsThePoolAtAThrowingItemAndRethrows) {
  auto items = Items(8);
  items[1].id = "throws";
  for (const int threads : {1, 2}) {
    try {
      RunPool(items, threads, nullptr, WorkerErrors::kPropagate);
      ADD_FAILURE() << "no exception on " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "injected failure");
    }
  }
}

// A broken invariant is never an item's failure, whatever the pool records.
TEST(ThreadPool, ALogicErrorAlwaysPropagates) {
  auto items = Items(6);
  items[3].id = "broken";
  for (const WorkerErrors errors : {WorkerErrors::kRecord, WorkerErrors::kPropagate}) {
    EXPECT_THROW(RunPool(items, 2, nullptr, errors), std::logic_error);
  }
}

TEST(ThreadPool, AFailingSinkStopsThePoolAndRethrows) {
  const auto items = Items(8);
  int delivered = 0;
  EXPECT_THROW(RunThreadPool(
                   items, [] { return std::make_unique<DropWorker>(); }, 2,
                   [&](ItemResult) {
                     if (++delivered == 3) throw std::runtime_error("disk full");
                   },
                   WorkerErrors::kRecord),
               std::runtime_error);
  EXPECT_LE(delivered, 4);
}

TEST(ThreadPool, RecordsThreadsGivenAndUsed) {
  PoolSummary summary;
  RunPool(Items(3), 8, &summary);
  EXPECT_EQ(summary.num_threads_given, 8);
  EXPECT_EQ(summary.num_threads_used, 3);
}

}  // namespace
}  // namespace sagat::batch
