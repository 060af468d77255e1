# The Python module (python/): CLVR_PYTHON is ON by default when pybind11 and
# Python's development files are found (Debian: pybind11-dev, python3-dev).
if(NOT DEFINED Python3_EXECUTABLE AND NOT SKBUILD AND EXISTS /usr/bin/python3)
  # Debian's interpreter, whose numpy and pytest the dependency table
  # installs; a pyenv or venv python first on PATH may have neither.
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
set(clvr_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(clvr_python_default ON)
endif()
option(CLVR_PYTHON "Build the Python module (needs pybind11 and Python development files)" ${clvr_python_default})
if(CLVR_PYTHON)
  if(NOT pybind11_FOUND)
    find_package(pybind11 CONFIG REQUIRED)
  endif()
  add_subdirectory(python)
endif()
