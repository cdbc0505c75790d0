# Scenario descriptions, their YAML loaders, and the rollout.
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
  # the pouring-spill analysis (issue 8)
  spill.cc
)
# floor-2 modules that exist in this tree
# batch (floor 2, added after this folder) runs the spill analysis's pours on threads
set(scenario_deps sagat::common sagat::batch sagat::plot yaml-cpp nlohmann_json::nlohmann_json)
foreach(module dmp physics rendering kinematics)
  if(TARGET sagat_${module})
    list(APPEND scenario_deps sagat::${module})
  endif()
endforeach()
if(SAGAT_SCENARIOS_SOURCES)
  sagat_add_module(scenarios SOURCES ${SAGAT_SCENARIOS_SOURCES} PUBLIC_DEPS ${scenario_deps})
endif()
