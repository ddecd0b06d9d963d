#!/usr/bin/env bash
# Configures (once) and builds Sinew in ./build with two jobs (JOBS=N for more).
# A first build from nothing takes about 9 minutes on 2 cores; later ones reuse ccache.
# Progress: the [NN%] counter of each line; `VERBOSE=1 tools/build.sh` shows the commands.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
# ccache hits across clones and worktrees of the repository: paths below the checkout are
# hashed relative to it, and the build folder's own path is not hashed.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE:-RelWithDebInfo}
fi
cmake --build "$BUILD_DIR" -j"${JOBS:-2}"
