# clvr: out-of-core OpenCL volume renderer. The top level only sets options and
# hands off to the folders; see README.md for the architecture.
cmake_minimum_required(VERSION 3.22)
project(clvr VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CLVR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CLVR_BUILD_TOOLS "Build the benchmarks in tools/" ON)
option(CLVR_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(CLVR_FUZZ "Build only the libFuzzer targets of tests/fuzz (Clang)" OFF)

if(CLVR_FUZZ)
  # The fuzzers need only the header parsers and their libraries.
  find_package(glm REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
  add_library(clvr_options INTERFACE)
  target_compile_options(clvr_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(OpenCL REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
# pkg-config rather than OpenImageIOConfig.cmake: Debian 12's config names
# /usr/include/opencv4, which exists only with libopencv-dev installed.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# Sort-last rendering over MPI (src/mpi, README "MPI"): on when an MPI is
# found (Debian: libopenmpi-dev); without it clvr builds and tests as before.
find_package(MPI QUIET COMPONENTS CXX)
option(CLVR_MPI "Build the MPI sort-last renderer (mpirun -n P clvr render ...)" ${MPI_CXX_FOUND})
if(CLVR_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "CLVR_MPI is on but no MPI was found: apt-get install libopenmpi-dev openmpi-bin")
endif()
if(SKBUILD)
  set(CLVR_MPI OFF)
endif()
message(STATUS "clvr: MPI ${CLVR_MPI}")

# Warnings and the floating-point rule every target shares. Contraction is off
# so the host reference computes sample positions with the same roundings as
# the kernels (which say FP_CONTRACT OFF): see kernels/shared/sampling.h.
add_library(clvr_options INTERFACE)
target_compile_options(clvr_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wno-missing-field-initializers -ffp-contract=off)
if(CLVR_SANITIZE)
  target_compile_options(clvr_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(clvr_options INTERFACE -fsanitize=address,undefined)
endif()

# `pip install .` (scikit-build-core sets SKBUILD) builds only the Python module.
if(SKBUILD)
  set(CLVR_BUILD_TESTS OFF)
  set(CLVR_BUILD_TOOLS OFF)
endif()

# Unity builds: each target compiles its files in batches of 8, so the
# templates they share (nlohmann/json, CLI11, GoogleTest, libstdc++) are
# instantiated and optimised once a batch instead of once a file; see README
# "CI" for the measured gain. An edit recompiles its whole batch: configure
# with -DCLVR_UNITY=OFF for short edit-build loops, which also checks that
# each file includes what it uses (CI's fuzz build compiles the parsers
# file by file).
option(CLVR_UNITY "Compile each target's sources in batches (faster clean builds)" ON)
set(CMAKE_UNITY_BUILD ${CLVR_UNITY})
if(CLVR_UNITY AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # In a batch every source is an included file, so GCC takes a .cpp's own
  # classes holding its anonymous-namespace types for a header's.
  target_compile_options(clvr_options INTERFACE -Wno-subobject-linkage)
endif()

include(GNUInstallDirs)
include(cmake/EmbedKernels.cmake)
include(cmake/PrecompiledHeaders.cmake)
add_subdirectory(src)
include(cmake/PythonModule.cmake)
if(SKBUILD)
  set_target_properties(clvr clvr_shared PROPERTIES EXCLUDE_FROM_ALL ON)
else()
  include(cmake/Install.cmake)
endif()
if(CLVR_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(CLVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
