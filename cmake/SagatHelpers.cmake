# Shared build helpers: warnings, module libraries, tests.

# Warnings are private to each target; with SAGAT_WERROR they fail the build.
function(sagat_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           -Wnon-virtual-dtor -Wno-unused-parameter)
  if(SAGAT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# sagat_add_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One library per module: sagat_<name>, aliased sagat::<name>, installed with its public headers
# under include/sagat/<name>/ and exported as sagat::<name> (sagatConfig.cmake). Headers are
# included as "sagat/<name>/x.h": in the build tree through build/include/sagat, a link to the
# source tree; installed, from include/.
function(sagat_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(sagat_${name} STATIC ${ARG_SOURCES})
  add_library(sagat::${name} ALIAS sagat_${name})
  target_include_directories(sagat_${name} PUBLIC $<BUILD_INTERFACE:${SAGAT_INCLUDE_DIR}>
                                                  $<INSTALL_INTERFACE:include>)
  set_target_properties(sagat_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS sagat_${name} EXPORT sagatTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  file(GLOB headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.h
       ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.h)
  foreach(header ${headers})
    get_filename_component(folder ${header} DIRECTORY)
    install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sagat/${name}/${folder})
  endforeach()
  target_compile_features(sagat_${name} PUBLIC cxx_std_17)
  set_target_properties(sagat_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(sagat_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  if(SAGAT_EIGEN_NAN_INIT)
    target_compile_definitions(sagat_${name} PUBLIC EIGEN_INITIALIZE_MATRICES_BY_NAN)
  endif()
  sagat_set_warnings(sagat_${name})
endfunction()

# sagat_add_test(<dir/unit> [LIBS ...] [LABELS ...] [TIMEOUT s])
# Builds tests/<dir>/<unit>_test.cc into one executable and registers it with CTest.
function(sagat_add_test path)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LIBS;LABELS" ${ARGN})
  get_filename_component(unit ${path} NAME)
  get_filename_component(dir ${path} DIRECTORY)
  set(target ${dir}_${unit}_test)
  add_executable(${target} ${PROJECT_SOURCE_DIR}/tests/${path}_test.cc)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})  # "tests/test_util.h"
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} sagat_test_main GTest::gtest)
  target_compile_definitions(${target} PRIVATE
    SAGAT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    SAGAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  sagat_set_warnings(${target})
  add_test(NAME ${dir}/${unit} COMMAND ${target})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  if(SAGAT_SANITIZE)  # instrumented code runs 2-5 times slower
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * 3")
  endif()
  set(labels ${dir} ${ARG_LABELS})
  # a temporary folder of its own (::testing::TempDir()), so that test programs, and suites of
  # two checkouts run at once, never share a file
  set(tmp ${CMAKE_BINARY_DIR}/test_tmp/${target})
  file(MAKE_DIRECTORY ${tmp})
  set_tests_properties(${dir}/${unit} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${labels}"
    ENVIRONMENT "TEST_TMPDIR=${tmp}")
endfunction()
