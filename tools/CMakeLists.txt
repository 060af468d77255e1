# Benchmarks: one executable per file; CI runs only their quick modes
# (tests/CMakeLists.txt).
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The MPI benchmark needs MPI (CLVR_MPI).
list(REMOVE_ITEM tool_sources ${CMAKE_CURRENT_SOURCE_DIR}/mpi_bench.cpp)
if(CLVR_MPI)
  add_executable(mpi_bench mpi_bench.cpp)
  target_link_libraries(mpi_bench PRIVATE clvr_mpi CLI11::CLI11)
endif()
foreach(src ${tool_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE clvr_core CLI11::CLI11)
endforeach()
