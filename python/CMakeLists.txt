# Floor 6, beside tools/: the Python module `sagat` (pybind11), thin bindings of the library
# for scripts and notebooks (python/sagat_module.cc). May include: every module.
pybind11_add_module(sagat_python sagat_module.cc)
set_target_properties(sagat_python PROPERTIES
  OUTPUT_NAME sagat
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(sagat_python PRIVATE sagat::analysis sagat::assessment sagat::scenarios
  sagat::rendering sagat::common)
sagat_set_warnings(sagat_python)

# the Python suite (python/tests) against the module just built, with Debian's pytest
if(SAGAT_BUILD_TESTS)
  set(tmp ${CMAKE_BINARY_DIR}/test_tmp/python)
  file(MAKE_DIRECTORY ${tmp})
  add_test(NAME python/pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${tmp}
            ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python/pytest PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SAGAT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
