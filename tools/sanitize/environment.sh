# Sourced by tools/sanitize.sh and tools/fuzz.sh: how the sanitizers report. Every finding
# stops the program with a stack trace (a failed test); third-party leaks are suppressed
# by lsan.supp, each with its reason.
_sanitize_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1:check_initialization_order=1:suppressions=$_sanitize_dir/asan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:suppressions=$_sanitize_dir/ubsan.supp}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$_sanitize_dir/lsan.supp:print_suppressions=0}
