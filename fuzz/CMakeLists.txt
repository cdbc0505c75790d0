# libFuzzer targets, one per reader (SAGAT_BUILD_FUZZERS, clang; tools/run_fuzz.sh runs them).
# Each lists its seed files: shipped files of scenarios/ and tests/data/, and derived ones in
# fuzz/seeds/<name>/ (fuzz/make_seeds.py). The list goes to build/fuzz/<name>.seeds.

# sagat_add_fuzzer(<name> <source> LIBS ... [DEFINES ...] SEEDS <glob> ...)
function(sagat_add_fuzzer name source)
  cmake_parse_arguments(ARG "" "" "LIBS;DEFINES;SEEDS" ${ARGN})
  set(target ${name}_fuzzer)
  add_executable(${target} ${source})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})  # "fuzz/fuzz_input.h"
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${target} PRIVATE SAGAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               ${ARG_DEFINES})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  sagat_set_warnings(${target})
  set(seeds)
  foreach(pattern ${ARG_SEEDS} fuzz/seeds/${name}/*)
    file(GLOB found ${PROJECT_SOURCE_DIR}/${pattern})
    list(APPEND seeds ${found})
  endforeach()
  list(JOIN seeds "\n" seed_lines)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}.seeds "${seed_lines}\n")
  set_property(GLOBAL APPEND PROPERTY SAGAT_FUZZERS ${name})
endfunction()

sagat_add_fuzzer(object_yaml yaml_fuzzer.cc LIBS sagat::scenarios sagat::kinematics
  DEFINES SAGAT_FUZZ_READER=1 SEEDS scenarios/objects/*.yaml scenarios/objects/real/*.yaml)
sagat_add_fuzzer(task_yaml yaml_fuzzer.cc LIBS sagat::scenarios sagat::kinematics
  DEFINES SAGAT_FUZZ_READER=2 SEEDS scenarios/tasks/*.yaml)
sagat_add_fuzzer(grasp_yaml yaml_fuzzer.cc LIBS sagat::scenarios sagat::kinematics
  DEFINES SAGAT_FUZZ_READER=3 SEEDS scenarios/grasps/*.yaml)
sagat_add_fuzzer(camera_yaml yaml_fuzzer.cc LIBS sagat::scenarios sagat::kinematics
  DEFINES SAGAT_FUZZ_READER=4 SEEDS scenarios/cameras/*.yaml tests/data/rendering/camera.yaml)
sagat_add_fuzzer(scene_yaml yaml_fuzzer.cc LIBS sagat::scenarios sagat::kinematics
  DEFINES SAGAT_FUZZ_READER=5 SEEDS tests/data/rendering/*_scene.yaml)
sagat_add_fuzzer(arm_yaml yaml_fuzzer.cc LIBS sagat::scenarios sagat::kinematics
  DEFINES SAGAT_FUZZ_READER=6 SEEDS scenarios/robots/*.yaml)
sagat_add_fuzzer(mesh_obj mesh_fuzzer.cc LIBS sagat::common DEFINES SAGAT_FUZZ_EXTENSION=".obj")
sagat_add_fuzzer(mesh_stl mesh_fuzzer.cc LIBS sagat::common DEFINES SAGAT_FUZZ_EXTENSION=".stl")
sagat_add_fuzzer(trajectory_csv trajectory_csv_fuzzer.cc LIBS sagat::common
  SEEDS scenarios/demos/*.csv tests/data/dmp/*.csv)
sagat_add_fuzzer(policy_json policy_json_fuzzer.cc LIBS sagat::dmp)
sagat_add_fuzzer(library_json library_json_fuzzer.cc LIBS sagat::assessment)
foreach(format sagat contact_graspnet gpd npz npy)
  set(extension .txt)
  set(seeds)
  if(format STREQUAL sagat)
    set(enum kSagat)
    set(extension .json)
  elseif(format STREQUAL contact_graspnet)
    set(enum kContactGraspNet)
    set(seeds tests/data/scenarios/contact_graspnet_*.txt)
  elseif(format STREQUAL gpd)
    set(enum kGpd)
    set(seeds tests/data/scenarios/gpd_*.txt)
  elseif(format STREQUAL npz)
    set(enum kContactGraspNetNpz)
    set(extension .npz)
  else()
    set(enum kGraspNetNpy)
    set(extension .npy)
  endif()
  sagat_add_fuzzer(candidates_${format} candidates_fuzzer.cc LIBS sagat::scenarios
    DEFINES SAGAT_FUZZ_FORMAT=${enum} SAGAT_FUZZ_EXTENSION="${extension}" SEEDS ${seeds})
endforeach()
sagat_add_fuzzer(jobs_jsonl jobs_jsonl_fuzzer.cc LIBS sagat::assessment
  SEEDS scenarios/jobs/*.jsonl)
sagat_add_fuzzer(results_jsonl results_jsonl_fuzzer.cc LIBS sagat::batch)
sagat_add_fuzzer(experiment_yaml experiment_yaml_fuzzer.cc LIBS sagat::experiments
  SEEDS scenarios/experiments/*.yaml)

get_property(fuzzers GLOBAL PROPERTY SAGAT_FUZZERS)
list(JOIN fuzzers "\n" fuzzer_lines)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzzers.txt "${fuzzer_lines}\n")
