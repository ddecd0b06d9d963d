#!/usr/bin/env bash
# Installs every Debian 12 package Sinew needs (build, tests, GUI, benchmarks, fuzzing,
# Python module), then configures and builds it in ./build.
#
# --no-install-recommends keeps set-up lean, so every package the build or the tests read
# is named here, even when another package merely recommends it (libqt6opengl6-dev: Qt
# Charts' CMake files need Qt6OpenGL, yet qt6-charts-dev only recommends it).
# tools/check-packages.sh (run by CI) fails when this list misses a package the build read.
#
# SINEW_SETUP_ONLY=1 installs the packages without building (CI builds in tools/test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
# Groups, in order: toolchain; the libraries of the product; Qt; tests and benchmarks;
# the GUI's end-to-end tests (X server, window manager, keyboard); the fuzz target and
# sanitizers (clang, libFuzzer); the layout check (clang-format, tools/format-check.sh); the
# Python module and its sweeps on Dask; MuJoCo (the benchmark's peer) and Boost.Odeint
# (integrators).
$SUDO apt-get install -y --no-install-recommends \
  build-essential cmake pkg-config ccache git python3 \
  libeigen3-dev libsimbody-dev coinor-libipopt-dev libosmesa6-dev libtinyxml2-dev libpng-dev \
  nlohmann-json3-dev libcli11-dev \
  qt6-base-dev qt6-charts-dev libqt6opengl6-dev \
  libgtest-dev libbenchmark-dev \
  xvfb xauth openbox xdotool x11-utils \
  clang-14 libclang-rt-14-dev llvm-14 lld-14 clang-format \
  pybind11-dev python3-dev python3-numpy python3-pytest python3-distributed python3-matplotlib \
  libmujoco-dev libboost-dev
if [ -z "${SINEW_SETUP_ONLY:-}" ]; then ./tools/build.sh; fi
