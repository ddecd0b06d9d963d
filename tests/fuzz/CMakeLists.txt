# The regression files of every bug found (regressions/*.nmcb) through the built `sinew`:
# part of the normal build and of ctest.
sinew_test(fuzz_regression_tests nlohmann_json::nlohmann_json)
target_compile_definitions(fuzz_regression_tests PRIVATE
  SINEW_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/regressions")
add_dependencies(fuzz_regression_tests sinew)

# libFuzzer targets (targets/*.cpp), built when the compiler links -fsanitize=fuzzer: clang
# with libFuzzer, as tools/sanitize.sh configures build-sanitize. tools/fuzz.sh runs them
# with the seed corpus (corpus/) and the dictionary of the format's tags (nmcb.dict).
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }
]] SINEW_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(SINEW_HAVE_LIBFUZZER)
  function(sinew_fuzz_target name)
    add_executable(${name} targets/${name}.cpp ${ARGN})
    target_compile_options(${name} PRIVATE ${SINEW_WARNINGS})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endfunction()
  # Load, compile, build the Simulation, equilibrate, analyse, simulate a little, save.
  sinew_fuzz_target(fuzz_model)
  target_link_libraries(fuzz_model PRIVATE sinew_analysis)
  # The GUI's load path on the offscreen platform: open the file, edit a value in the tree.
  sinew_fuzz_target(fuzz_gui ${PROJECT_SOURCE_DIR}/tests/gui/GuiTestSupport.cpp)
  set_target_properties(fuzz_gui PROPERTIES AUTOMOC ON)
  target_link_libraries(fuzz_gui PRIVATE sinew_gui Qt6::Test)
  target_include_directories(fuzz_gui PRIVATE ${PROJECT_SOURCE_DIR}/src/gui
                             ${PROJECT_SOURCE_DIR}/tests/gui)
  target_compile_definitions(fuzz_gui PRIVATE SINEW_MODELS="${SINEW_MODELS}")
endif()
