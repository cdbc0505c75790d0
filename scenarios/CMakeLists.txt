# Floor 3: scenario descriptions and their YAML loaders, success criteria, candidates, the one
# status of a candidate (rollout.h), and the rollout composing floors 1-2.
# May include: common, dmp, physics, rendering, kinematics; not batch or plot (analyses over
# rollouts live in analysis/).
set(SAGAT_SCENARIOS_SOURCES
  # camera and scene files (rendering issue)
  camera_file.cc
  render_scene_file.cc
  # objects, tasks and the rollout (foundation issue)
  demonstration.cc
  grasp.cc
  object.cc
  rollout.cc
  scene_cache.cc
  record_file.cc
  rollout_camera.cc
  task.cc
  # object catalogue and grasp candidates (issue 5)
  candidates.cc
  catalogue.cc
  # tasks: ground truth and the policy-driven rollout (issue 5)
  policy_rollout.cc
  success.cc
  task_motion.cc
  fill.cc
)
# floor-2 modules that exist in this tree
set(scenario_deps sagat::common yaml-cpp nlohmann_json::nlohmann_json)
foreach(module dmp physics rendering kinematics)
  if(TARGET sagat_${module})
    list(APPEND scenario_deps sagat::${module})
  endif()
endforeach()
if(SAGAT_SCENARIOS_SOURCES)
  sagat_add_module(scenarios SOURCES ${SAGAT_SCENARIOS_SOURCES} PUBLIC_DEPS ${scenario_deps})
  # where ScenariosDir() finds the shipped catalogue, tasks and libraries (catalogue.h)
  target_compile_definitions(sagat_scenarios PRIVATE
    SAGAT_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios"
    SAGAT_INSTALLED_SCENARIOS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/sagat/scenarios")
endif()
