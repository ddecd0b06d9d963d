#!/usr/bin/env bash
# Fuzzes Sinew with libFuzzer (clang-14; the targets are built in ./build-sanitize with
# AddressSanitizer and UBSan, see tools/sanitize.sh) and prints the run's figures.
#
#   tools/fuzz.sh [SECONDS] [TARGET]     default: 120 s of fuzz_model
#     fuzz_model  load -> compile -> build the Simulation -> equilibrate -> stability ->
#                 a short simulation -> save and reload (tests/fuzz/targets/fuzz_model.cpp)
#     fuzz_gui    open the file in the main window, edit a value in the model tree, on
#                 Qt's offscreen platform (tests/fuzz/targets/fuzz_gui.cpp)
#
# Inputs grow in build-sanitize/fuzz/corpus-TARGET (kept between runs), seeded with
# tests/fuzz/corpus, the shipped models and every regression file; the dictionary is
# tests/fuzz/nmcb.dict. A crash, sanitizer report, uncaught exception, an input that takes
# over 120 s, or more than 4 GB, ends the run with exit 1 and leaves the input in
# build-sanitize/fuzz/artifacts/: add it to tests/fuzz/regressions/ with the fix.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_TO_RUN=${1:-120}
TARGET=${2:-fuzz_model}
BUILD_DIR=${SANITIZE_BUILD_DIR:-build-sanitize}
if ! command -v clang++-14 >/dev/null 2>&1; then
  echo "tools/fuzz.sh: clang-14 is not installed (sudo apt-get install clang-14 libclang-rt-14-dev)" >&2
  exit 2
fi
SINEW_SANITIZE_BUILD_ONLY=1 SINEW_SANITIZE_TARGETS="$TARGET" ./tools/sanitize.sh
source tools/sanitize/environment.sh
export QT_QPA_PLATFORM=offscreen
work="$BUILD_DIR/fuzz/corpus-$TARGET"
artifacts="$BUILD_DIR/fuzz/artifacts/"
mkdir -p "$work" "$artifacts"
log="$BUILD_DIR/fuzz/$TARGET.log"
set +e
# The hang limit: the shipped feedback models take about 20 s an input under the sanitizers
# (the delay equation's dense eigenvalue problems; 0.5 s in a normal build), so 30 s was too
# close to call a hang.
"$BUILD_DIR/fuzz/$TARGET" -max_total_time="$SECONDS_TO_RUN" -timeout=120 -rss_limit_mb=4096 \
  -max_len=65536 -dict=tests/fuzz/nmcb.dict -print_final_stats=1 \
  -artifact_prefix="$artifacts" "$work" tests/fuzz/corpus models tests/fuzz/regressions \
  >"$log" 2>&1
status=$?
set -e
# The figures: executions, coverage (edges) and features, corpus, and any finding.
grep -E '^#[0-9]+.*(INITED|DONE)|stat::|ERROR|SUMMARY|Test unit written|deadly|leak' "$log" | tail -20
if [ $status -ne 0 ]; then
  echo "tools/fuzz.sh: $TARGET found a bug (exit $status); the log is $log" >&2
  tail -60 "$log" >&2
  exit 1
fi
echo "tools/fuzz.sh: $TARGET ran ${SECONDS_TO_RUN} s without a finding"
