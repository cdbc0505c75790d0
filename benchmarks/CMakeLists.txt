# Benchmarks arrive with the rollout.
# dmp: a 4 s pose DMP integrated with dense output at 240 Hz
add_executable(dmp_benchmark dmp_benchmark.cc)
target_link_libraries(dmp_benchmark PRIVATE sagat::dmp benchmark::benchmark)
sagat_set_warnings(dmp_benchmark)
# rendering: one 320 x 240 camera frame (colour + labels + depth + action-region state)
add_executable(render_benchmark render_benchmark.cc)
target_link_libraries(render_benchmark PRIVATE sagat::rendering benchmark::benchmark)
sagat_set_warnings(render_benchmark)
