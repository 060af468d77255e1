# Precompiled headers for the targets with many translation units. Each of
# clvr's ~180 files pulls in ~120k lines of headers (libstdc++, nlohmann/json,
# GLM, GoogleTest); precompiling them cut a clean build's CPU time by 11% on
# 2 cores (20 min 21 s -> 18 min 5 s: most of a build is code generation).
# The list holds only third-party and standard headers, so an edit to clvr's
# own headers never rebuilds a PCH. CLVR_PCH=OFF checks
# that every file still includes what it uses (the fuzz build never uses it).
option(CLVR_PCH "Precompile the standard and third-party headers" ON)

set(clvr_pch_headers
  <algorithm> <array> <atomic> <chrono> <cmath> <condition_variable> <cstdint> <cstring>
  <filesystem> <fstream> <functional> <map> <memory> <mutex> <optional> <random> <sstream>
  <string> <thread> <vector> <nlohmann/json.hpp> <glm/glm.hpp>)

# clvr_precompile_headers(target [GTEST]): GTEST adds <gtest/gtest.h>.
function(clvr_precompile_headers target)
  if(NOT CLVR_PCH)
    return()
  endif()
  cmake_parse_arguments(PCH "GTEST" "" "" ${ARGN})
  set(headers ${clvr_pch_headers})
  if(PCH_GTEST)
    list(APPEND headers <gtest/gtest.h>)
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
endfunction()
