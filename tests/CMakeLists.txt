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

# The tree is formatted as .clang-format says (Debian 12's clang-format 14, installed by
# tools/setup.sh): every tracked C++ file, checked without changing it.
find_program(SAGAT_CLANG_FORMAT clang-format)
if(NOT SAGAT_CLANG_FORMAT)
  set(SAGAT_CLANG_FORMAT clang-format)  # the test then fails, naming the missing program
endif()
add_test(NAME format/clang_format
  COMMAND sh -c "git ls-files -z '*.cc' '*.h' | xargs -0 '${SAGAT_CLANG_FORMAT}' --dry-run -Werror"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(format/clang_format PROPERTIES LABELS format TIMEOUT 300)

# An installed sagat used by another project (find_package, <sagat/...> headers, the installed
# scenarios), and the installed command: install/consumer (tests/install/run_consumer.sh).
if(SAGAT_BUILD_TOOLS)
  add_test(NAME install/consumer
    COMMAND ${PROJECT_SOURCE_DIR}/tests/install/run_consumer.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test_tmp/install_consumer)
  set_tests_properties(install/consumer PROPERTIES LABELS install TIMEOUT 600
    ENVIRONMENT "SAGAT_SCENARIOS_DIR=")
endif()
