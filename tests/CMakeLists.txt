# Two test binaries mirror the sources: unit tests need no OpenCL device,
# *_cl_test.cpp files run kernels (on PoCL in CI). ctest labels: unit, opencl.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE all_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB_RECURSE cl_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cl_test.cpp)
set(unit_tests ${all_tests})
if(cl_tests)
  list(REMOVE_ITEM unit_tests ${cl_tests})
endif()
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)

add_executable(clvr_unit_tests ${unit_tests} ${support_sources})
target_include_directories(clvr_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clvr_unit_tests PRIVATE clvr_api GTest::gtest_main)
target_compile_definitions(clvr_unit_tests PRIVATE CLVR_BINARY="$<TARGET_FILE:clvr>")
add_dependencies(clvr_unit_tests clvr)
gtest_discover_tests(clvr_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(clvr_opencl_tests ${cl_tests} ${support_sources})
target_include_directories(clvr_opencl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clvr_opencl_tests PRIVATE clvr_api GTest::gtest_main)
target_compile_definitions(clvr_opencl_tests PRIVATE CLVR_BINARY="$<TARGET_FILE:clvr>")
add_dependencies(clvr_opencl_tests clvr)
gtest_discover_tests(clvr_opencl_tests PROPERTIES LABELS opencl DISCOVERY_TIMEOUT 60)

# The accuracy benchmark is not a CI test, but its quick mode (one small
# scene, two steps) must keep running and writing its CSV.
if(CLVR_BUILD_TOOLS)
  add_test(NAME AccuracySweep.QuickRunWritesItsCsv
    COMMAND sh -c "$<TARGET_FILE:accuracy_sweep> quick.csv --quick && grep -q '^scene,classify,step_voxels' quick.csv && test $(grep -c preintegrated quick.csv) -ge 6"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(AccuracySweep.QuickRunWritesItsCsv PROPERTIES LABELS opencl)
endif()

# The installed package: `cmake --install` into a fresh prefix, then
# examples/ configured, built and run against it (see the script).
add_test(NAME Install.ExampleBuildsAgainstThePackage
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/example_against_package.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.ExampleBuildsAgainstThePackage PROPERTIES LABELS opencl)

# The Python module's tests (python/tests), against the build tree's package.
if(CLVR_PYTHON)
  add_test(NAME Python.Module
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(Python.Module PROPERTIES LABELS opencl
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CLVR_BINARY=$<TARGET_FILE:clvr>;PYTHONDONTWRITEBYTECODE=1")
endif()
