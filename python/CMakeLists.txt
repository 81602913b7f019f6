# The Python package (import prism): the _prism extension module, pybind11 over prism_lib.
#
# Built here for two callers: the main build (PRISM_PYTHON, on when pybind11 and a Python with
# numpy and its development headers are found), which lays the package out in
# ${CMAKE_BINARY_DIR}/python/prism so CTest runs the pytest suite against the build tree; and
# setup.py (`pip install .`), which configures a build of this target alone and copies the module
# into the wheel.
#
# The interpreter: -DPython_EXECUTABLE=... when given; otherwise the first of `python3` on PATH
# and /usr/bin/python3 that imports numpy (a pyenv or conda python3 found first on PATH may lack
# Debian's python3-numpy; Debian's /usr/bin/python3 has it once the package is installed).
if(NOT DEFINED Python_EXECUTABLE)
  find_program(PRISM_PATH_PYTHON3 NAMES python3 NO_CACHE)
  foreach(candidate IN ITEMS ${PRISM_PATH_PYTHON3} /usr/bin/python3)
    if(candidate AND EXISTS ${candidate})
      execute_process(COMMAND ${candidate} -c "import numpy" RESULT_VARIABLE numpy_missing OUTPUT_QUIET ERROR_QUIET)
      if(numpy_missing EQUAL 0)
        set(Python_EXECUTABLE ${candidate})
        break()
      endif()
    endif()
  endforeach()
endif()
if(NOT DEFINED Python_EXECUTABLE)
  message(STATUS "prism: Python package not built: no python3 that imports numpy (Debian: apt-get install python3-dev python3-numpy pybind11-dev, or -DPython_EXECUTABLE=...)")
  return()
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "prism: Python package not built: ${Python_EXECUTABLE} needs its development headers (python3-dev) and pybind11 (pybind11-dev)")
  return()
endif()
message(STATUS "prism: Python package for ${Python_EXECUTABLE} (Python ${Python_VERSION})")

set(PRISM_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/prism)
# NO_EXTRAS: no -flto (GCC's LTO objects cannot be linked by lld, which the build uses).
pybind11_add_module(prism_python MODULE NO_EXTRAS ${CMAKE_CURRENT_SOURCE_DIR}/src/module.cpp)
set_target_properties(prism_python PROPERTIES OUTPUT_NAME _prism
  LIBRARY_OUTPUT_DIRECTORY ${PRISM_PYTHON_PACKAGE_DIR})
target_compile_options(prism_python PRIVATE ${PRISM_WARNINGS})
target_link_libraries(prism_python PRIVATE prism_lib)
# The package's Python files beside the module (copied again whenever one changes).
file(GLOB PRISM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/prism/*.py)
foreach(f IN LISTS PRISM_PYTHON_SOURCES)
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${PRISM_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()
# Their bytecode too, as `pip install` leaves it: an interpreter run with
# PYTHONDONTWRITEBYTECODE would otherwise compile __init__.py on every import (3 ms of the first
# frame, docs/PERFORMANCE.md "Python").
execute_process(COMMAND ${Python_EXECUTABLE} -m compileall -q ${PRISM_PYTHON_PACKAGE_DIR} OUTPUT_QUIET)
set(PRISM_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
set(PRISM_PYTHON_BUILT ON PARENT_SCOPE)
