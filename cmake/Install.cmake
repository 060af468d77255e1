# `cmake --install`: the CLI, libclvr.so, include/clvr and a CMake package,
# so another project does find_package(clvr) and links clvr::clvr.
include(CMakePackageConfigHelpers)
set(clvr_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/clvr)
install(TARGETS clvr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS clvr_shared EXPORT clvrTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The image module (src/CMakeLists.txt), found by the CLI and libclvr.so
# relative to themselves.
install(TARGETS clvr_image LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/clvr)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/clvr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT clvrTargets NAMESPACE clvr:: DESTINATION ${clvr_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/clvrConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/clvrConfig.cmake INSTALL_DESTINATION ${clvr_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/clvrConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/clvrConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/clvrConfigVersion.cmake
  DESTINATION ${clvr_cmake_dir})
