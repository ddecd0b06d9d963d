# The `sinew` command-line program: one file per subcommand, each registering itself.
file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sinew/*.cpp)
add_executable(sinew ${_cli_sources})
target_compile_options(sinew PRIVATE ${SINEW_WARNINGS})
target_link_libraries(sinew PRIVATE sinew_model sinew_version CLI11::CLI11
  nlohmann_json::nlohmann_json)
foreach(layer physiology dynamics analysis render)
  if(TARGET sinew_${layer})
    target_link_libraries(sinew PRIVATE sinew_${layer})
  endif()
endforeach()
# Subcommands use the layers' public headers only; none includes Simbody's (those need
# C++17, see src/dynamics/CMakeLists.txt), so the CLI is C++20 like the rest.

# The N-link chain generator for benchmarks and scaling studies (make_chain_model).
add_subdirectory(make_chain_model)
