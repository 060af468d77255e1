# A program outside clvr's build using the installed package:
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=<clvr's install prefix>
cmake_minimum_required(VERSION 3.22)
project(clvr_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(clvr 0.1 REQUIRED)
add_executable(render_volume render_volume.cpp)
target_link_libraries(render_volume PRIVATE clvr::clvr)
