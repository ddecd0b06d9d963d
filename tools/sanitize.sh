#!/usr/bin/env bash
# Builds Sinew with AddressSanitizer and UndefinedBehaviorSanitizer in ./build-sanitize and
# runs the whole test suite there, GUI included (Qt's offscreen platform). Any report in
# Sinew's code fails it: an ASan error, a UBSan finding (halt_on_error), a leak. Leaks that
# come only from third-party libraries are suppressed by tools/sanitize/lsan.supp, each
# with its reason.
#
# With clang-14 (tools/setup.sh installs it) the build also carries libFuzzer's coverage,
# so the fuzz targets of tests/fuzz are built too (tools/fuzz.sh runs them).
#
#   tools/sanitize.sh              build, then every test
#   tools/sanitize.sh -R model     build, then the tests matching a ctest regex
#   SINEW_SANITIZE_BUILD_ONLY=1    configure and build only (tools/fuzz.sh uses it)
# A first build from nothing takes about 25 minutes on 2 cores; later ones reuse ccache.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${SANITIZE_BUILD_DIR:-build-sanitize}
source tools/sanitize/environment.sh
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  compilers=()
  if command -v clang++-14 >/dev/null 2>&1; then
    compilers=(-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14)
  fi
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSINEW_SANITIZE=ON "${compilers[@]}"
fi
cmake --build "$BUILD_DIR" -j"${JOBS:-2}" ${SINEW_SANITIZE_TARGETS:+--target $SINEW_SANITIZE_TARGETS}
if [ -n "${SINEW_SANITIZE_BUILD_ONLY:-}" ]; then exit 0; fi
export QT_QPA_PLATFORM=offscreen
# Sanitized programs run a few times slower: more time per test than the normal suite.
status=0
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"${JOBS:-2}" --timeout 1200 -E '^python\.' "$@" ||
  status=$?
# The Python tests: Debian's interpreter is not sanitized, so the sanitizers' runtime (the
# compiler's shared ASan runtime, which carries UBSan's too) is preloaded into it for the
# sanitized module. Its leak check is off there: CPython does not free its own objects at
# exit. The tests run the sanitized `sinew` without the preload (tests/python/conftest.py).
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$BUILD_DIR/CMakeCache.txt")
case "$cxx" in
  *clang*) runtime=$("$cxx" -print-file-name=libclang_rt.asan-x86_64.so) ;;
  *) runtime=$("$cxx" -print-file-name=libasan.so) ;;
esac
# Only the Python tests among those asked for: ctest keeps the last -R alone, so this
# pass names them one by one (from ctest -N with the caller's arguments).
python_tests=$(ctest --test-dir "$BUILD_DIR" -N "$@" |
  sed -n 's/^ *Test *#[0-9]*: \(python\..*\)$/\1/p' | sed 's/\./\\./g' | paste -sd'|')
if [ -n "$python_tests" ]; then
  LD_PRELOAD=$runtime ASAN_OPTIONS=$ASAN_OPTIONS:detect_leaks=0 \
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j"${JOBS:-2}" --timeout 1200 \
    -R "^(${python_tests})\$" || status=$?
fi
exit $status
