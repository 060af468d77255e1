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
endif()

# The peer benchmark against VTK (tools/peer_bench.py) in its quick mode:
# Marschner-Lobb 32^3 at 64x64 through clvr and both VTK mappers, each image
# scored against the converged reference; a mismatched camera, transfer
# function or lattice scores below 30 dB. Skipped (exit 77) where
# python3-vtk9 or Xvfb is not installed: the test never installs anything.
if(CLVR_BUILD_TOOLS)
  add_test(NAME PeerBench.QuickRunMatchesVtk
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/peer_bench.py --quick --no-install --min-psnr 30
            --clvr $<TARGET_FILE:clvr> --helper $<TARGET_FILE:converged_frame> --out peer_quick --work peer_quick/work
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(PeerBench.QuickRunMatchesVtk PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
