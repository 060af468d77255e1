# The core library holds every stage (one folder each, see README.md); the
# `clvr` executable is only src/cli.
file(GLOB core_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/util/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/store/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/partition/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cache/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cl/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/image/*.cpp)
add_library(clvr_core STATIC ${core_sources})
clvr_embed_kernels(clvr_core)
target_include_directories(clvr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/kernels)
target_compile_definitions(clvr_core PUBLIC CL_HPP_ENABLE_EXCEPTIONS CL_HPP_TARGET_OPENCL_VERSION=120
  CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_TARGET_OPENCL_VERSION=120)
target_link_libraries(clvr_core PUBLIC clvr_options OpenCL::OpenCL PkgConfig::OIIO glm::glm
  nlohmann_json::nlohmann_json PkgConfig::XXHASH ZLIB::ZLIB)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(clvr ${cli_sources})
target_link_libraries(clvr PRIVATE clvr_core CLI11::CLI11)
