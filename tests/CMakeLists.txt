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
target_link_libraries(clvr_unit_tests PRIVATE clvr_core GTest::gtest_main)
target_compile_definitions(clvr_unit_tests PRIVATE CLVR_BINARY="$<TARGET_FILE:clvr>")
add_dependencies(clvr_unit_tests clvr)
gtest_discover_tests(clvr_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(clvr_opencl_tests ${cl_tests} ${support_sources})
target_include_directories(clvr_opencl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clvr_opencl_tests PRIVATE clvr_core GTest::gtest_main)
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
  # The direct-render benchmark's quick mode: every format, every input mode.
  add_test(NAME DirectRenderBench.QuickRunTimesEveryFormatAndMode
    COMMAND sh -c "${PROJECT_SOURCE_DIR}/tools/direct_render_bench.sh --quick --build ${PROJECT_BINARY_DIR} > direct_quick.txt && cat direct_quick.txt && test $(grep -c '^v\\.' direct_quick.txt) -eq 13 && test $(grep -c 'cached-store' direct_quick.txt) -eq 6 && test $(grep -c 'in-place' direct_quick.txt) -eq 2 && test $(grep -c ' memory ' direct_quick.txt) -eq 5 && ! grep -q nan direct_quick.txt"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(DirectRenderBench.QuickRunTimesEveryFormatAndMode PROPERTIES LABELS opencl)
  # The in-place read benchmark's quick mode: both ways, three orders.
  add_test(NAME InPlaceReadBench.QuickRunComparesPerBrickAndTiledReads
    COMMAND sh -c "$<TARGET_FILE:in_place_read_bench> --quick > in_place_quick.txt && cat in_place_quick.txt && test $(grep -c '^per-brick' in_place_quick.txt) -eq 3 && test $(grep -c '^tiles' in_place_quick.txt) -eq 3"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(InPlaceReadBench.QuickRunComparesPerBrickAndTiledReads PROPERTIES LABELS unit)
endif()
