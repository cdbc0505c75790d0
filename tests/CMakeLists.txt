# The test suite mirrors the source tree: tests/<module>/<unit>_test.cc. May include: every
# module.
add_library(sagat_test_main STATIC test_main.cc)
target_link_libraries(sagat_test_main PUBLIC GTest::gtest)
target_compile_features(sagat_test_main PUBLIC cxx_std_17)

add_subdirectory(common)
add_subdirectory(dmp)
add_subdirectory(physics)
add_subdirectory(rendering)
add_subdirectory(plot)
add_subdirectory(kinematics)
add_subdirectory(scenarios)
add_subdirectory(assessment)
add_subdirectory(experiments)
add_subdirectory(analysis)
add_subdirectory(tools)
add_subdirectory(batch)
