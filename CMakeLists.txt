cmake_minimum_required(VERSION 3.22)
project(sagat VERSION 0.1.0 LANGUAGES C CXX)

option(SAGAT_BUILD_TESTS "Build the GoogleTest suite (needs GTest)" ON)
option(SAGAT_BUILD_TOOLS "Build the sagat command" ON)
include(CMakeDependentOption)
cmake_dependent_option(SAGAT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON
  "SAGAT_BUILD_TESTS" OFF)
option(SAGAT_EIGEN_NAN_INIT "Initialise Eigen matrices with NaN (debugging)" OFF)
option(SAGAT_WERROR "Treat compiler warnings as errors" ON)
# Sanitizer and fuzzing builds (tools/run_sanitizers.sh), each in a build folder of its own.
set(SAGAT_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined or thread")
option(SAGAT_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries are linked into the Python module (a shared object) too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
if(SAGAT_SANITIZE)
  add_compile_options(-fsanitize=${SAGAT_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SAGAT_SANITIZE})
  # Under g++'s ASan, Eigen would pad its own aligned blocks, while orocos-kdl (built without a
  # sanitizer) hands over plain malloc blocks: an Eigen vector allocated in one and freed in the
  # other is a bad free. glibc's malloc is 16-byte aligned already, as Eigen assumes elsewhere.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(SAGAT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SAGAT_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # coverage for libFuzzer in every library; only the fuzz targets link libFuzzer's main
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
include(GNUInstallDirs)
# "sagat/<module>/x.h" in the build tree: build/include/sagat links to the source tree
set(SAGAT_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${SAGAT_INCLUDE_DIR})
if(NOT EXISTS ${SAGAT_INCLUDE_DIR}/sagat)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR} ${SAGAT_INCLUDE_DIR}/sagat SYMBOLIC)
endif()
include(SagatHelpers)

# --- dependencies, as imported targets ------------------------------------------------------
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SUNDIALS REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)  # .npz archives (common/npy.h)
find_package(assimp 5 REQUIRED)  # mesh import (common/mesh.h)
find_package(Threads REQUIRED)
find_package(MPI COMPONENTS CXX)  # optional: `mpirun sagat batch` past one machine

# the Python module (python/): Debian's /usr/bin/python3 unless told otherwise
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
endif()
find_package(Python 3 COMPONENTS Interpreter Development)
if(Python_FOUND)
  find_package(pybind11 CONFIG)
endif()
cmake_dependent_option(SAGAT_BUILD_PYTHON "Build the Python module sagat (pybind11)" ON
  "pybind11_FOUND" OFF)

if(SAGAT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(SAGAT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# --- the house, lowest floor first ---------------------------------------------------------
add_subdirectory(common)
add_subdirectory(dmp)
add_subdirectory(physics)
add_subdirectory(rendering)
add_subdirectory(plot)
add_subdirectory(kinematics)
add_subdirectory(scenarios)
add_subdirectory(batch)
add_subdirectory(assessment)
add_subdirectory(experiments)
add_subdirectory(analysis)
if(SAGAT_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(SAGAT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(SAGAT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SAGAT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SAGAT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# --- install: libraries, headers, the shipped scenarios and the package configuration -----
install(EXPORT sagatTargets NAMESPACE sagat:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sagat)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/sagatConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sagatConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sagat
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sagatConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sagatConfig.cmake ${PROJECT_BINARY_DIR}/sagatConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sagat)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sagat/scenarios
  PATTERN "*.cc" EXCLUDE PATTERN "*.h" EXCLUDE PATTERN "CMakeLists.txt" EXCLUDE)
install(FILES LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/sagat)
