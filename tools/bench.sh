#!/usr/bin/env bash
# Builds Sinew (tools/build.sh) and runs every benchmark (tests/bench, Google Benchmark),
# printing one table: name, wall time per run, real-time factor of simulations, frame rate
# of renders, the figure of the last run on this machine where it changed (kept in
# $BUILD_DIR/bench-history.tsv), the targets of docs/performance.md, and how each cost
# grows with the number of links N. Takes about two minutes. Extra arguments go to the
# benchmark program, e.g.
#   tools/bench.sh --benchmark_filter=ten_muscle     only the ten-muscle model
#   tools/bench.sh --full-chains                     the 100-link chain's whole second too
#   BUILD_DIR=build-bench tools/bench.sh             another build folder
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
export BUILD_DIR
./tools/build.sh >&2  # build output on stderr: stdout is the table alone
# Timings on a busy machine are inflated: say so up front.
cpus=$(nproc)
load=$(cut -d' ' -f1 /proc/loadavg)
if awk -v l="$load" -v c="$cpus" 'BEGIN { exit !(l > c / 2) }'; then
  echo "warning: load average $load on $cpus CPUs; the timings will be inflated" >&2
fi
# Each figure beside the last run's on this machine, where it changed.
exec "$BUILD_DIR/sinew_bench" --table --history="$BUILD_DIR/bench-history.tsv" "$@"
