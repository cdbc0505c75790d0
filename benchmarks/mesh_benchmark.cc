// Building a mesh object as a user's file gives it: load (assimp), repair, rest placement,
// winding-number voxelisation and mass, for a clean real mesh (the MuJoCo mug, 24.5k
// triangles, closed) and a defective one (the MORSE blue cup: a separate handle tube with open
// ends, so its caps are summed near them). The object files are those of scenarios/objects/real.
#include <string>

#include <benchmark/benchmark.h>

#include "sagat/scenarios/object.h"

namespace sagat::scenarios {
namespace {

void BuildObject(benchmark::State& state, const std::string& name) {
  const std::string file = std::string(SAGAT_SOURCE_DIR) + "/scenarios/objects/real/" + name;
  const ObjectSpec spec = LoadObjectSpec(file);
  for (auto _ : state) {
    const auto model = BuildObjectModel(spec);
    benchmark::DoNotOptimize(model->mass.mass);
  }
}

void BM_BuildCleanMeshObject(benchmark::State& state) {
  BuildObject(state, "mujoco_mug_rest.yaml");
}
void BM_BuildDefectiveMeshObject(benchmark::State& state) {
  BuildObject(state, "morse_cup_blue.yaml");
}
BENCHMARK(BM_BuildCleanMeshObject)->Unit(benchmark::kMillisecond)->Iterations(5)->Repetitions(3);
BENCHMARK(BM_BuildDefectiveMeshObject)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->Repetitions(3);

}  // namespace
}  // namespace sagat::scenarios

BENCHMARK_MAIN();
