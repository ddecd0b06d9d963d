# Unit tests per layer, CLI end-to-end tests, rendering and GUI tests; benchmarks are
# built here too (tests/bench) but not run by ctest. The shared helpers (tests/support,
# namespace sinew::testing) are on every test's include path.
include(GoogleTest)
set(SINEW_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(SINEW_MODELS ${PROJECT_SOURCE_DIR}/models)

function(sinew_test name)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(${name} ${_sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${SINEW_WARNINGS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    SINEW_TEST_DATA="${SINEW_TEST_DATA}" SINEW_MODELS="${SINEW_MODELS}"
    SINEW_DOCS="${PROJECT_SOURCE_DIR}/docs"
    SINEW_CLI="$<TARGET_FILE:sinew>")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# One folder per layer of src/ (io, model, physiology, dynamics, analysis, render, gui), the
# command-line programs (cli), and the generated chains, benchmarks and fuzz targets.
foreach(area io model physiology dynamics analysis render cli gui chain bench fuzz)
  add_subdirectory(${area})
endforeach()
add_subdirectory(setup)
# pytest suites of the Python module (tests/python/test_*.py).
add_subdirectory(python)
