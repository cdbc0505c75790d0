# A project that uses an installed sagat as any other would: find_package and the sagat:: targets.
cmake_minimum_required(VERSION 3.22)
project(sagat_consumer LANGUAGES CXX)
find_package(sagat 0.1 REQUIRED)
add_executable(score_two score_two.cc)
target_link_libraries(score_two PRIVATE sagat::assessment)
target_compile_definitions(score_two PRIVATE SCENARIOS_DIR="${sagat_SCENARIOS_DIR}")
