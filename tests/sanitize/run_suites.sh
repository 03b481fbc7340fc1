#!/usr/bin/env bash
# Runs every GoogleTest suite (test_*) of an ASan+UBSan tree: run_suites.sh BUILD_DIR.
# Leaks are reported (detect_leaks=1) with lsan.supp, which may name only Open MPI's and
# hwloc's own leaks; UB aborts. Fails when a suite fails or a sanitizer reports.
set -uo pipefail
build=${1:?usage: run_suites.sh BUILD_DIR}
here=$(cd "$(dirname "$0")" && pwd)
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$here/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The sanitizers' reports are wanted, not the driver's OpenMP threads' noise.
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
status=0
cd "$build/tests" || exit 1
for exe in ./test_*; do
  [ -f "$exe" ] && [ -x "$exe" ] || continue
  start=$(date +%s)
  if "$exe" --gtest_brief=1 > "$exe.sanitize.log" 2>&1; then
    echo "$(basename "$exe"): ok ($(( $(date +%s) - start )) s)"
  else
    echo "$(basename "$exe"): FAILED ($(( $(date +%s) - start )) s)"
    grep -E -A25 'ERROR: (Address|Leak)Sanitizer|runtime error|\[  FAILED  \]' "$exe.sanitize.log" | head -n 80
    status=1
  fi
done
exit $status
