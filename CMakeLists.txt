cmake_minimum_required(VERSION 3.25)
project(sinew VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Every dependency of the whole product, found once here. A missing one stops the configure
# with the Debian package that provides it (tools/setup.sh installs them all).
function(sinew_missing what debian)
  message(FATAL_ERROR "${what} was not found. Install the Debian package ${debian}:\n"
    "  sudo apt-get install --no-install-recommends ${debian}\n"
    "(./tools/setup.sh installs every package Sinew needs), then configure again.")
endfunction()
macro(sinew_find_package name debian)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    sinew_missing("${name} (CMake package)" ${debian})
  endif()
endmacro()
macro(sinew_pkg_config prefix module debian)
  pkg_check_modules(${prefix} QUIET IMPORTED_TARGET ${module})
  if(NOT ${prefix}_FOUND)
    sinew_missing("${module} (pkg-config module)" ${debian})
  endif()
endmacro()

find_package(PkgConfig QUIET)
if(NOT PKG_CONFIG_FOUND)
  sinew_missing("pkg-config" pkg-config)
endif()
sinew_find_package(Eigen3 libeigen3-dev 3.3 NO_MODULE)
sinew_find_package(Simbody libsimbody-dev)
sinew_pkg_config(IPOPT ipopt coinor-libipopt-dev)
sinew_pkg_config(OSMESA osmesa libosmesa6-dev)
sinew_find_package(tinyxml2 libtinyxml2-dev)
sinew_find_package(PNG libpng-dev)
sinew_find_package(nlohmann_json nlohmann-json3-dev 3)
sinew_find_package(CLI11 libcli11-dev)
# Qt: each component with its own package; Charts needs Qt6OpenGL, which qt6-charts-dev
# only recommends.
foreach(_qt Core:qt6-base-dev Gui:qt6-base-dev Widgets:qt6-base-dev Test:qt6-base-dev
            OpenGL:libqt6opengl6-dev Charts:qt6-charts-dev)
  string(REPLACE ":" ";" _qt "${_qt}")
  list(GET _qt 0 _component)
  list(GET _qt 1 _debian)
  find_package(Qt6 6.2 QUIET COMPONENTS ${_component})
  if(NOT Qt6${_component}_FOUND)
    sinew_missing("Qt 6 ${_component}" ${_debian})
  endif()
endforeach()
sinew_find_package(GTest libgtest-dev)
sinew_find_package(benchmark libbenchmark-dev)
find_package(Threads REQUIRED)

set(SINEW_WARNINGS -Wall -Wextra -Wpedantic)

# tools/sanitize.sh: AddressSanitizer and UndefinedBehaviorSanitizer on everything built here
# (the run's UBSAN_OPTIONS make every report fatal); with clang also libFuzzer's coverage
# instrumentation, so that tests/fuzz builds its fuzz targets against the same libraries.
option(SINEW_SANITIZE "Build with -fsanitize=address,undefined (see tools/sanitize.sh)" OFF)
# A test's time limit: the sanitizers make everything 3-5 times slower (a GUI test that
# takes 60 s on a loaded machine takes over 240 s sanitized).
if(SINEW_SANITIZE)
  set(SINEW_TEST_TIMEOUT 1200)
else()
  set(SINEW_TEST_TIMEOUT 240)
endif()
if(SINEW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()

# The version, written once (project() above): sinew/Version.h generated into the build
# folder, for the programs that print it (link sinew_version).
configure_file(include/sinew/Version.h.in ${PROJECT_BINARY_DIR}/include/sinew/Version.h @ONLY)
add_library(sinew_version INTERFACE)
target_include_directories(sinew_version INTERFACE ${PROJECT_BINARY_DIR}/include)

enable_testing()
add_subdirectory(src)
add_subdirectory(tools)
add_subdirectory(tests)
