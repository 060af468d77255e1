# The core library holds every stage (one folder each, see README.md); the
# public API (include/clvr, implemented in src/api) is a thin layer over it;
# the `clvr` executable is only src/cli, built on that API.
file(GLOB core_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/util/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/store/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/partition/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cache/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cl/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render/*/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/image/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
# src/mpi's pure parts (rank partition, schedules, merge rules) are core; its
# mpi_*.cpp files need MPI and make clvr_mpi.
file(GLOB mpi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_*.cpp)
list(REMOVE_ITEM core_sources ${mpi_sources})
add_library(clvr_core STATIC ${core_sources})
clvr_embed_kernels(clvr_core)
clvr_precompile_headers(clvr_core)
# Position-independent: the core is linked into libclvr.so and the Python module.
set_target_properties(clvr_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(clvr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/kernels
  ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(clvr_core PUBLIC CL_HPP_ENABLE_EXCEPTIONS CL_HPP_TARGET_OPENCL_VERSION=120
  CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_TARGET_OPENCL_VERSION=120)
target_link_libraries(clvr_core PUBLIC clvr_options OpenCL::OpenCL glm::glm
  nlohmann_json::nlohmann_json PkgConfig::XXHASH ZLIB::ZLIB PNG::PNG ${CMAKE_DL_LIBS})

# The image module (image/image_module_abi.h): the one part of clvr that links
# OpenImageIO, loaded by the core (image/image_files.cpp) when an image is
# first read or written. Linked directly, OpenImageIO's 260 libraries cost
# every process ~0.3 s before main. Built beside the CLI (build/src), which
# finds it there; installed in <libdir>/clvr, and in the wheel beside _clvr.
add_library(clvr_image MODULE image/oiio/oiio_module.cpp)
target_include_directories(clvr_image PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(clvr_image PRIVATE clvr_options PkgConfig::OIIO)
set_target_properties(clvr_image PROPERTIES CXX_VISIBILITY_PRESET hidden UNITY_BUILD OFF)
add_dependencies(clvr_core clvr_image)
target_compile_definitions(clvr_core PRIVATE
  CLVR_IMAGE_MODULE_NAME="$<TARGET_FILE_NAME:clvr_image>"
  CLVR_IMAGE_MODULE_BUILD_PATH="$<TARGET_FILE:clvr_image>"
  CLVR_IMAGE_MODULE_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/clvr/$<TARGET_FILE_NAME:clvr_image>"
  CLVR_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")

# The API, compiled once: linked statically into the CLI, the tests and the
# Python module (clvr_api), and as the installed libclvr.so (clvr::clvr).
file(GLOB api_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/api/*.cpp)
add_library(clvr_api_objects OBJECT ${api_sources})
set_target_properties(clvr_api_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(clvr_api_objects PUBLIC clvr_core)
target_compile_definitions(clvr_api_objects PRIVATE CLVR_VERSION="${PROJECT_VERSION}")

add_library(clvr_api STATIC $<TARGET_OBJECTS:clvr_api_objects>)
target_link_libraries(clvr_api PUBLIC clvr_core)

add_library(clvr_shared SHARED $<TARGET_OBJECTS:clvr_api_objects>)
target_link_libraries(clvr_shared PRIVATE clvr_core)
target_include_directories(clvr_shared PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(clvr_shared PROPERTIES OUTPUT_NAME clvr EXPORT_NAME clvr
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
add_library(clvr::clvr ALIAS clvr_shared)

if(CLVR_MPI)
  add_library(clvr_mpi STATIC ${mpi_sources})
  target_link_libraries(clvr_mpi PUBLIC clvr_api MPI::MPI_CXX)
  target_compile_definitions(clvr_mpi PUBLIC CLVR_WITH_MPI)
endif()

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(clvr ${cli_sources})
target_link_libraries(clvr PRIVATE clvr_api CLI11::CLI11)
if(CLVR_MPI)
  target_link_libraries(clvr PRIVATE clvr_mpi)
endif()
