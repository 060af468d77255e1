# libFuzzer targets, one per header parser (CLVR_FUZZ=ON, Clang only). They
# link a small library of the parsers and what they call, built with the
# fuzzer's instrumentation plus ASan and UBSan, instead of all of clvr_core,
# so the fuzz build takes a minute, not the whole project's build time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CLVR_FUZZ needs Clang (configure with CXX=clang++ or clang++-14)")
endif()
set(src ${PROJECT_SOURCE_DIR}/src)
file(GLOB io_sources CONFIGURE_DEPENDS ${src}/io/*.cpp)
# Image stacks (OpenImageIO) and the format factory are not header parsers.
list(REMOVE_ITEM io_sources ${src}/io/image_stack_reader.cpp ${src}/io/open_volume.cpp ${src}/io/procedural.cpp)
# The transfer-function readers (clvr's JSON, ParaView colour maps) and what they call.
set(tf_sources ${src}/render/scene/transfer_function.cpp ${src}/render/scene/paraview_colormap.cpp
  ${src}/render/scene/color_space.cpp ${src}/render/scene/tf_presets.cpp)
add_library(clvr_fuzz_parsers STATIC ${io_sources} ${src}/store/manifest.cpp ${src}/store/brick_source.cpp
  ${src}/store/brick_params.cpp ${src}/util/error.cpp ${tf_sources})
target_include_directories(clvr_fuzz_parsers PUBLIC ${src} ${PROJECT_SOURCE_DIR}/kernels)
target_compile_options(clvr_fuzz_parsers PUBLIC -fsanitize=fuzzer-no-link,address,undefined
  -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
target_link_libraries(clvr_fuzz_parsers PUBLIC clvr_options glm::glm nlohmann_json::nlohmann_json
  PkgConfig::XXHASH ZLIB::ZLIB)

file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(f ${fuzz_sources})
  get_filename_component(name ${f} NAME_WE)
  add_executable(${name} ${f})
  target_link_libraries(${name} PRIVATE clvr_fuzz_parsers)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
