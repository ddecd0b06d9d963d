# The Python module's pytest suites, one CTest test per file (test_*.py), run by Debian's
# python3 against build/python. Each module a test imports is located here, so that
# tools/check-packages.py sees its Debian package (a missing one stops the configure).
foreach(_module pytest:python3-pytest numpy:python3-numpy distributed:python3-distributed
                matplotlib:python3-matplotlib)
  string(REPLACE ":" ";" _module "${_module}")
  list(GET _module 0 _name)
  list(GET _module 1 _debian)
  string(TOUPPER "SINEW_PYTHON_MODULE_${_name}" _var)
  if(NOT ${_var})
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import ${_name}; print(${_name}.__file__)"
                    OUTPUT_VARIABLE _file OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                    RESULT_VARIABLE _failed)
    if(_failed)
      sinew_missing("The Python module ${_name} (for ${Python3_EXECUTABLE})" ${_debian})
    endif()
    set(${_var} ${_file} CACHE FILEPATH "${_name}, imported by tests/python")
  endif()
endforeach()

file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(_test ${_tests})
  get_filename_component(_name ${_test} NAME_WE)
  string(REGEX REPLACE "^test_" "" _name ${_name})
  add_test(NAME python.${_name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${_test}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${_name} PROPERTIES TIMEOUT ${SINEW_TEST_TIMEOUT} ENVIRONMENT
    "PYTHONPATH=${SINEW_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;SINEW_CLI=$<TARGET_FILE:sinew>;SINEW_MODELS=${SINEW_MODELS};SINEW_SOURCE=${PROJECT_SOURCE_DIR};SINEW_PREFERENCES=${CMAKE_CURRENT_BINARY_DIR}/no-preferences.json;MPLBACKEND=Agg;SINEW_TEST_WORK=${CMAKE_CURRENT_BINARY_DIR}")
endforeach()
