# sinew_bench: Google Benchmark timings of load/compile/build, equilibration, stability,
# simulation and rendering on the ten-muscle model and generated chains (N = 10, 30, 100).
# Built by the normal build, not run by ctest: tools/bench.sh runs it and prints the table.
file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sinew_bench ${_bench_sources})
target_link_libraries(sinew_bench PRIVATE sinew_chain_model sinew_analysis sinew_render sinew_gui
                      benchmark::benchmark)
# The live-equilibration benchmarks drive the GUI's LiveEquilibrator and MainWindow.
target_include_directories(sinew_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/gui)
target_compile_options(sinew_bench PRIVATE ${SINEW_WARNINGS})
target_compile_definitions(sinew_bench PRIVATE SINEW_MODELS="${SINEW_MODELS}")
target_compile_definitions(sinew_bench PRIVATE SINEW_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# The whole-process benchmarks run the programs themselves.
target_compile_definitions(sinew_bench PRIVATE SINEW_CLI="$<TARGET_FILE:sinew>"
                           SINEW_GUI="$<TARGET_FILE:sinew-gui>")
add_dependencies(sinew_bench sinew sinew-gui)
# MuJoCo beside Sinew (Debian's libmujoco-dev): the comparison is skipped, with a message,
# where it is missing. Found by header and library rather than find_package(mujoco):
# Debian 12's mujocoTargets.cmake lists /usr/include/libqhull_r/, which the package does
# not need or install, and CMake refuses the imported target.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  target_include_directories(sinew_bench SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(sinew_bench PRIVATE ${MUJOCO_LIBRARY})
  target_compile_definitions(sinew_bench PRIVATE SINEW_BENCH_MUJOCO=1)
else()
  message(STATUS "MuJoCo not found: sinew_bench skips the MuJoCo comparison")
endif()
# C++20 like the rest: the benchmarks use the layers' public headers only (no Simbody
# header, which would need C++17), and the render headers need C++20 (defaulted ==).
