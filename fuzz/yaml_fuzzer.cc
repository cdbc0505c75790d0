// The YAML readers, one per build of this file (SAGAT_FUZZ_READER picks it): object, task,
// grasp, camera, render scene and arm files. See fuzz_input.h for what counts as a crash.
#include <cstddef>
#include <cstdint>

#include "sagat/kinematics/arm_file.h"
#include "sagat/scenarios/camera_file.h"
#include "sagat/scenarios/grasp.h"
#include "sagat/scenarios/object.h"
#include "sagat/scenarios/render_scene_file.h"
#include "sagat/scenarios/task.h"

#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sagat;
  sagat::fuzz::ReadFileOrRefuse(data, size, ".yaml", [](const std::string& path) {
#if SAGAT_FUZZ_READER == 1
    scenarios::LoadObjectSpec(path);
#elif SAGAT_FUZZ_READER == 2
    scenarios::LoadTaskSpec(path);
#elif SAGAT_FUZZ_READER == 3
    scenarios::LoadGraspFile(path);
#elif SAGAT_FUZZ_READER == 4
    scenarios::ReadCameraFile(path);
#elif SAGAT_FUZZ_READER == 5
    scenarios::ReadRenderSceneFile(path);
#elif SAGAT_FUZZ_READER == 6
    kinematics::LoadArmModel(path);
#else
#error "SAGAT_FUZZ_READER names no YAML reader"
#endif
  });
  return 0;
}
