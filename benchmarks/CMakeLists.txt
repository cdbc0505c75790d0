# Benchmarks arrive with the rollout.
# rendering: one 320 x 240 camera frame (colour + labels + depth + action-region state)
add_executable(render_benchmark render_benchmark.cc)
target_link_libraries(render_benchmark PRIVATE sagat::rendering benchmark::benchmark)
sagat_set_warnings(render_benchmark)
