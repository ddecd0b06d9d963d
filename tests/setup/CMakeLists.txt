# Set-up: tools/setup.sh installs every Debian package this build read (tools/check-packages.py),
# and the check really catches a missing one (qt6-charts-dev only recommends
# libqt6opengl6-dev, which Qt Charts' CMake files need: issue 11).
# Debian's python3 (a fresh machine has no other), even where another one comes first in PATH.
find_program(SINEW_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SINEW_PYTHON3 python3 REQUIRED)
set(_check ${PROJECT_SOURCE_DIR}/tools/check-packages.py)
add_test(NAME setup.everyPackageTheBuildReadIsInstalled
         COMMAND ${SINEW_PYTHON3} ${_check} ${CMAKE_BINARY_DIR})
set_tests_properties(setup.everyPackageTheBuildReadIsInstalled PROPERTIES
  PASS_REGULAR_EXPRESSION "every package the build read is installed"
  FAIL_REGULAR_EXPRESSION "MISSING")
add_test(NAME setup.checkNamesAPackageMissingFromTheList
         COMMAND ${CMAKE_COMMAND} -DCHECK=${_check} -DPYTHON=${SINEW_PYTHON3}
                 -DSETUP=${PROJECT_SOURCE_DIR}/tools/setup.sh -DBUILD=${CMAKE_BINARY_DIR}
                 -DDROP=libqt6opengl6-dev -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckWithout.cmake)
set_tests_properties(setup.checkNamesAPackageMissingFromTheList PROPERTIES
  PASS_REGULAR_EXPRESSION "MISSING libqt6opengl6-dev: not installed by")
# tools/format-check.sh checks the lines a change touches and nothing else (a scratch
# repository; needs git and clang-format, both in tools/setup.sh).
find_program(SINEW_BASH bash REQUIRED)
add_test(NAME setup.formatCheckChecksChangedLinesOnly
         COMMAND ${SINEW_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/format-check-test.sh
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(setup.formatCheckChecksChangedLinesOnly PROPERTIES
  PASS_REGULAR_EXPRESSION "format-check: checks changed lines only"
  FAIL_REGULAR_EXPRESSION "FAILED")
