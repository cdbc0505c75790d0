# Benchmarks arrive with the rollout.
# dmp: a 4 s pose DMP integrated with dense output at 240 Hz
add_executable(dmp_benchmark dmp_benchmark.cc)
target_link_libraries(dmp_benchmark PRIVATE sagat::dmp benchmark::benchmark)
sagat_set_warnings(dmp_benchmark)
# rendering: one 320 x 240 camera frame (colour + labels + depth + action-region state)
add_executable(render_benchmark render_benchmark.cc)
target_link_libraries(render_benchmark PRIVATE sagat::rendering benchmark::benchmark)
sagat_set_warnings(render_benchmark)
# rollout: the physics of the standard pour (300 particles, handle grasp, 4 s at 240 Hz)
add_executable(rollout_benchmark rollout_benchmark.cc)
target_link_libraries(rollout_benchmark PRIVATE sagat::scenarios benchmark::benchmark)
target_compile_definitions(rollout_benchmark PRIVATE SAGAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sagat_set_warnings(rollout_benchmark)
