# clvr._clvr, the module's C++ half, next to python/clvr/__init__.py in
# build/python/clvr, so the tests import the build tree's package with
# PYTHONPATH=build/python; `pip install .` installs both into the wheel.
pybind11_add_module(_clvr clvr_module.cpp)
target_link_libraries(_clvr PRIVATE clvr_api)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # pybind11 links with plain -flto, which GCC runs on one core and warns
  # about ("using serial compilation of 3 LTRANS jobs") in every build.
  target_link_options(_clvr PRIVATE -flto=auto)
endif()
set_target_properties(_clvr PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/clvr)
# (configure_file reconfigures when the source changes.)
configure_file(clvr/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/clvr/__init__.py COPYONLY)
if(SKBUILD)
  install(TARGETS _clvr clvr_image LIBRARY DESTINATION clvr)
endif()
