# The Python module: `import sinew` from build/python (PYTHONPATH=build/python). The
# extension sinew._sinew (pybind11) wraps the layers; the pure-Python package around it
# (src/python/sinew/: docstrings, sinew.sweep on Dask) is copied next to it.
#
# Debian's own interpreter, /usr/bin/python3, is the one with python3-numpy, python3-dev and
# pybind11-dev: a python3 earlier on PATH (pyenv, a virtualenv) has none of them, so it is
# taken only when /usr/bin/python3 does not exist.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
if(NOT Python3_Development.Module_FOUND)
  sinew_missing("Python 3's headers (Python.h, for the sinew module)" python3-dev)
endif()
sinew_find_package(pybind11 pybind11-dev CONFIG)
# numpy is imported at run time only (pybind11/numpy.h needs no numpy headers); check for it
# here so a missing package is named at configure time, not at the first `import sinew`.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
                RESULT_VARIABLE _numpy_missing OUTPUT_QUIET ERROR_QUIET)
if(_numpy_missing)
  sinew_missing("numpy for ${Python3_EXECUTABLE}" python3-numpy)
endif()

set(SINEW_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "build folder of the package")
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(sinew_python MODULE NO_EXTRAS ${_sources})
target_link_libraries(sinew_python PRIVATE sinew_analysis sinew_render sinew_model sinew_version)
target_compile_options(sinew_python PRIVATE ${SINEW_WARNINGS})
# Our static layers stay inside the module: none of their symbols is exported, so they can
# never clash with another extension module's.
target_link_options(sinew_python PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(sinew_python PROPERTIES
  OUTPUT_NAME _sinew
  LIBRARY_OUTPUT_DIRECTORY ${SINEW_PYTHON_DIR}/sinew
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
# The module's sources include no Simbody header (the layers' public headers keep Simbody
# behind forward declarations), so they are C++20 like the rest; NDEBUG stays undefined
# through sinew_dynamics' PUBLIC -UNDEBUG (see src/dynamics/CMakeLists.txt).

# The pure-Python files, copied at build time so an edit needs no re-configure.
file(GLOB _package CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sinew/*.py)
set(_copies)
foreach(_file ${_package})
  get_filename_component(_name ${_file} NAME)
  add_custom_command(OUTPUT ${SINEW_PYTHON_DIR}/sinew/${_name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${_file} ${SINEW_PYTHON_DIR}/sinew/${_name}
                     DEPENDS ${_file} VERBATIM)
  list(APPEND _copies ${SINEW_PYTHON_DIR}/sinew/${_name})
endforeach()
add_custom_target(sinew_python_package ALL DEPENDS ${_copies})
add_dependencies(sinew_python sinew_python_package)
