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
# The helpers both binaries share, compiled once.
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(clvr_test_support STATIC ${support_sources})
target_include_directories(clvr_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clvr_test_support PUBLIC clvr_api GTest::gtest)
target_compile_definitions(clvr_test_support PRIVATE CLVR_BINARY="$<TARGET_FILE:clvr>")

# Tests keep their own cache root (compiled programs, cost models) in the
# build tree: thousands of small renders on busy cores must not refine the
# cost models the user's renders plan with.
set(test_cache "CLVR_CACHE_DIR=set:${PROJECT_BINARY_DIR}/test-cache")

# The tests' own code is assertions and calls into the library, which keeps
# the build type's optimisation; at -O1 it compiles ~27% faster than at -O3
# (the helpers in tests/support, which build volumes, keep -O3).
set(test_optimisation $<$<CONFIG:Release>:-O1>)

add_executable(clvr_unit_tests ${unit_tests})
target_compile_options(clvr_unit_tests PRIVATE ${test_optimisation})
target_link_libraries(clvr_unit_tests PRIVATE clvr_test_support GTest::gtest_main)
clvr_precompile_headers(clvr_unit_tests GTEST)
add_dependencies(clvr_unit_tests clvr)
gtest_discover_tests(clvr_unit_tests PROPERTIES LABELS unit ENVIRONMENT_MODIFICATION ${test_cache}
                     DISCOVERY_TIMEOUT 60)

add_executable(clvr_opencl_tests ${cl_tests})
target_compile_options(clvr_opencl_tests PRIVATE ${test_optimisation})
target_link_libraries(clvr_opencl_tests PRIVATE clvr_test_support GTest::gtest_main)
clvr_precompile_headers(clvr_opencl_tests GTEST)
add_dependencies(clvr_opencl_tests clvr)
gtest_discover_tests(clvr_opencl_tests PROPERTIES LABELS opencl ENVIRONMENT_MODIFICATION ${test_cache}
                     DISCOVERY_TIMEOUT 60)

# Only the image module links OpenImageIO (src/image/image_module_abi.h):
# the CLI, the library, the Python module and the tests load it when they
# first read or write an image, and start in milliseconds, not ~0.3 s.
# (Binaries a build leaves out, e.g. the sanitizer stage's, are skipped.)
add_test(NAME ImageModule.OnlyTheModuleLinksOpenImageIO
  COMMAND sh -c "for b in $<TARGET_FILE:clvr> $<TARGET_FILE:clvr_shared> $<TARGET_FILE:_clvr> $<TARGET_FILE:clvr_unit_tests> $<TARGET_FILE:clvr_opencl_tests>; do test -e $b || continue; ldd $b | grep -q libOpenImageIO && { echo $b links OpenImageIO; exit 1; }; done; ldd $<TARGET_FILE:clvr_image> | grep -q libOpenImageIO")
set_tests_properties(ImageModule.OnlyTheModuleLinksOpenImageIO PROPERTIES LABELS unit)

# The long benchmarks reject an unknown or incomplete option (exit 2) before
# they start, and --help prints their usage: a typo must not start a run of
# many minutes with the defaults.
if(CLVR_BUILD_TOOLS)
  add_test(NAME Tools.BenchmarksRejectUnknownOptionsBeforeStarting
    COMMAND sh -c "for t in $<TARGET_FILE:partition_compare> $<TARGET_FILE:lod_bench> $<TARGET_FILE:accuracy_sweep>; do $t --no-such-option 2>/dev/null; test $? -eq 2 || exit 1; $t --help | grep -q '^Usage:' || exit 1; done; $<TARGET_FILE:partition_compare> --size 2>/dev/null; test $? -eq 2 && test ! -e --no-such-option && test ! -e --help"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(Tools.BenchmarksRejectUnknownOptionsBeforeStarting PROPERTIES LABELS unit)
endif()

# The accuracy benchmark is not a CI test, but its quick mode (one small
# scene, two steps) must keep running and writing its CSV.
if(CLVR_BUILD_TOOLS)
  add_test(NAME AccuracySweep.QuickRunWritesItsCsv
    COMMAND sh -c "$<TARGET_FILE:accuracy_sweep> quick.csv --quick && grep -q '^scene,classify,step_voxels' quick.csv && test $(grep -c preintegrated quick.csv) -ge 6"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(AccuracySweep.QuickRunWritesItsCsv PROPERTIES LABELS opencl)
  # The macro-cell benchmark checks old and new answers agree as it times them.
  add_test(NAME MacroBench.QuickRunAgrees
    COMMAND sh -c "$<TARGET_FILE:macro_bench> --quick --dir macro_bench_quick.clvr | grep -q 'speed-up'"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(MacroBench.QuickRunAgrees PROPERTIES LABELS unit)
  # The kernel benchmark's quick mode: both ray casters and the reference on
  # 64^3 into 64x64; it fails when the variants' samples or images differ.
  add_test(NAME KernelBench.QuickRunAgreesAcrossVariants COMMAND $<TARGET_FILE:kernel_bench> --quick)
  set_tests_properties(KernelBench.QuickRunAgreesAcrossVariants PROPERTIES LABELS opencl)
endif()

# The out-of-core sequence benchmark's quick mode (a small store, caches not
# dropped): keeps tools/ooc_bench.sh running and checks that later frames of
# a turntable that fits the budgets read and upload nothing (it exits 1 if not).
if(CLVR_BUILD_TOOLS)
  add_test(NAME OocBench.QuickRunPrintsTheGoalRatios
    COMMAND sh -c "${PROJECT_SOURCE_DIR}/tools/ooc_bench.sh --quick --no-build --build ${CMAKE_BINARY_DIR} --dir ${CMAKE_CURRENT_BINARY_DIR}/ooc-quick > ooc-quick.txt && grep -q '^goal 3: bytes read / contributing' ooc-quick.txt"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(OocBench.QuickRunPrintsTheGoalRatios PROPERTIES LABELS opencl)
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
  # The partition benchmark's quick modes: in core, and out of core from
  # stores with a 2-frame turntable (caches not dropped); every partition
  # must render every scene, and --stats keeps one line per in-core frame
  # (3 scenes x 4 partitions x 1 round), each with its blocks' predictions;
  # out of core every CSV row has its 16 fields, and a partition counted as
  # rendering the semi-adaptive blocks has as many blocks as it; the same in
  # iso mode (--iso, which without --ooc is an error).
  add_test(NAME PartitionCompare.QuickRunsInCoreAndOutOfCore
    COMMAND sh -c "$<TARGET_FILE:partition_compare> --quick --stats pc.jsonl > pc.txt && test $(grep -c '\"frame_predicted_s\"' pc.jsonl) -eq 12 && test $(wc -l < pc.jsonl) -eq 12 && for iso in '' '--iso 100'; do $<TARGET_FILE:partition_compare> --quick --ooc pc-ooc $iso --csv pc-ooc.csv > pc-ooc.txt && cat pc.txt pc-ooc.txt && test $(grep -c ',' pc-ooc.csv) -eq 16 && ! grep -q 'too small' pc-ooc.txt && awk -F, 'NR == 1 { next } NF != 16 { exit 1 } $2 == \"semi\" { s[$1] = $3; next } $16 > 0 && s[$1] != $3 { exit 1 }' pc-ooc.csv || exit 1; done && grep -q 'isosurface at 100' pc-ooc.txt && ! $<TARGET_FILE:partition_compare> --iso 100 2>/dev/null"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(PartitionCompare.QuickRunsInCoreAndOutOfCore PROPERTIES LABELS opencl)
endif()

# The MPI tests (src/mpi, README "MPI"): the driver under mpirun for P = 1, 2,
# 3, 4, 5 and 8 on one machine, each rank's PoCL held to one thread. Without
# CLVR_MPI one test says they were skipped.
if(CLVR_MPI)
  add_executable(mpi_render_driver mpi/mpi_render_driver.cpp)
  target_link_libraries(mpi_render_driver PRIVATE clvr_mpi)
  set(mpirun ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root -x POCL_MAX_PTHREAD_COUNT=1)
  add_test(NAME Mpi.MakeStore COMMAND mpi_render_driver --make-store ${CMAKE_CURRENT_BINARY_DIR}/mpi_store.clvr)
  set_tests_properties(Mpi.MakeStore PROPERTIES FIXTURES_SETUP mpi_store LABELS mpi)
  foreach(p 1 2 3 4 5 8)
    add_test(NAME Mpi.EqualsSingleProcessOn${p}Ranks
      COMMAND ${mpirun} -n ${p} $<TARGET_FILE:mpi_render_driver> ${CMAKE_CURRENT_BINARY_DIR}/mpi_store.clvr)
    set_tests_properties(Mpi.EqualsSingleProcessOn${p}Ranks PROPERTIES FIXTURES_REQUIRED mpi_store LABELS mpi
      ENVIRONMENT "POCL_MAX_PTHREAD_COUNT=1" TIMEOUT 120 RUN_SERIAL ON)
  endforeach()
  add_test(NAME Mpi.CliWritesOnRankZeroAndFailsCleanly
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_cli_test.sh $<TARGET_FILE:clvr> ${MPIEXEC_EXECUTABLE}
            ${CMAKE_CURRENT_BINARY_DIR}/mpi_store.clvr ${CMAKE_CURRENT_BINARY_DIR}/mpi_cli)
  set_tests_properties(Mpi.CliWritesOnRankZeroAndFailsCleanly PROPERTIES FIXTURES_REQUIRED mpi_store LABELS mpi
    TIMEOUT 120 RUN_SERIAL ON)
  # The MPI benchmark's quick mode: measured on 1-3 ranks, then the model.
  if(CLVR_BUILD_TOOLS)
    add_test(NAME MpiBench.QuickRunMeasuresAndModels
      COMMAND sh -c "${PROJECT_SOURCE_DIR}/tools/mpi_bench.sh --quick --build ${PROJECT_BINARY_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}/mpi_bench_quick > mpi_bench_quick.txt && cat mpi_bench_quick.txt && test $(grep -c '^measured' mpi_bench_quick.txt) -eq 8 && test $(grep -c '^model' mpi_bench_quick.txt) -eq 5"
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(MpiBench.QuickRunMeasuresAndModels PROPERTIES LABELS mpi TIMEOUT 120 RUN_SERIAL ON)
  endif()
else()
  add_test(NAME Mpi.SkippedWithoutMpi COMMAND sh -c "echo 'MPI tests skipped: clvr was built without CLVR_MPI (apt-get install libopenmpi-dev openmpi-bin)'; exit 77")
  set_tests_properties(Mpi.SkippedWithoutMpi PROPERTIES SKIP_RETURN_CODE 77 LABELS mpi)
endif()

# The same cache root for the tests added above by add_test.
get_property(added_tests DIRECTORY PROPERTY TESTS)
if(added_tests)
  set_property(TEST ${added_tests} APPEND PROPERTY ENVIRONMENT_MODIFICATION ${test_cache})
endif()
