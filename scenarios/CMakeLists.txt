# Scenario descriptions, their YAML loaders, and the rollout.
set(SAGAT_SCENARIOS_SOURCES
  # camera and scene files (rendering issue)
  # objects, tasks and the rollout (foundation issue)
)
if(SAGAT_SCENARIOS_SOURCES)
  sagat_add_module(scenarios
    SOURCES ${SAGAT_SCENARIOS_SOURCES}
    PUBLIC_DEPS sagat::common sagat::physics sagat::dmp sagat::rendering yaml-cpp)
endif()
