#!/bin/sh
# Builds the whole suite with AddressSanitizer + UndefinedBehaviorSanitizer
# (-DBEARINGDX_SANITIZE=ON) in build-asan and runs ctest there. Arguments go to ctest, e.g.
#   tools/asan-test.sh -L unit        # the unit label only (the full suite is slow under ASan)
# Environment: JOBS (default 2), BDX_ASAN_BUILD (default build-asan).
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=${JOBS:-2}
build=$root/${BDX_ASAN_BUILD:-build-asan}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBEARINGDX_SANITIZE=ON -DBEARINGDX_BUILD_BENCH=OFF >/dev/null
ninja -C "$build" -j "$jobs"
# Leaks are findings too; a sanitizer report fails the test that triggered it.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --test-dir "$build" -j "$jobs" --output-on-failure "$@"
