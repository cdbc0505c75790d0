# Scenario descriptions, their YAML loaders, and the rollout.
set(SAGAT_SCENARIOS_SOURCES
  # camera and scene files (rendering issue)
  # objects, tasks and the rollout (foundation issue)
)
# floor-2 modules that exist in this tree
set(scenario_deps sagat::common yaml-cpp)
foreach(module dmp physics rendering)
  if(TARGET sagat_${module})
    list(APPEND scenario_deps sagat::${module})
  endif()
endforeach()
if(SAGAT_SCENARIOS_SOURCES)
  sagat_add_module(scenarios SOURCES ${SAGAT_SCENARIOS_SOURCES} PUBLIC_DEPS ${scenario_deps})
endif()
