# Runs tools/check-packages.py against a copy of tools/setup.sh without the package DROP;
# the check must then fail and name it (the test's PASS_REGULAR_EXPRESSION).
file(READ ${SETUP} _setup)
string(REGEX REPLACE " ${DROP}( |\n)" "\\1" _without "${_setup}")
if(_without STREQUAL _setup)
  message(FATAL_ERROR "${SETUP} does not list ${DROP}")
endif()
file(WRITE ${WORK}/setup-without-${DROP}.sh "${_without}")
execute_process(COMMAND ${PYTHON} ${CHECK} --setup ${WORK}/setup-without-${DROP}.sh ${BUILD}
                RESULT_VARIABLE _rc)
if(_rc EQUAL 0)
  message(FATAL_ERROR "the check passed although ${DROP} is not in the list")
endif()
