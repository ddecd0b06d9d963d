sinew_test(analysis_tests sinew_analysis sinew_render)

# Timing harness (Google Benchmark), built with the tests, not run by ctest.
add_executable(analysis_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/AnalysisBench.cpp)
target_link_libraries(analysis_bench PRIVATE sinew_analysis benchmark::benchmark)
target_compile_options(analysis_bench PRIVATE ${SINEW_WARNINGS})
target_include_directories(analysis_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(analysis_bench PRIVATE SINEW_MODELS="${SINEW_MODELS}")
set_target_properties(analysis_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
