# Finds what the Python module needs: Python's headers (FindPython, for the
# interpreter given by Python_EXECUTABLE, the presets' /usr/bin/python3) and
# pybind11 (Debian's pybind11-dev). Sets CELLSTRESS_PYTHON_FOUND; when either
# is missing the module is left out with a message, and the rest builds as
# before.
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python_FOUND AND pybind11_FOUND)
  set(CELLSTRESS_PYTHON_FOUND TRUE)
  # The static libraries end up in a shared object. Without semantic
  # interposition (nothing here relies on it) -fPIC code inlines and calls
  # the libraries' own functions as directly as the default -fPIE.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-fno-semantic-interposition)
  endif()
  message(STATUS "cellstress Python module: Python ${Python_VERSION} (${Python_EXECUTABLE}), pybind11 ${pybind11_VERSION}")
else()
  set(CELLSTRESS_PYTHON_FOUND FALSE)
  message(STATUS "cellstress Python module left out: Python's headers or pybind11 not found (scripts/install-deps.sh installs them)")
endif()
