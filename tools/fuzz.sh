#!/bin/sh
# Builds the libFuzzer targets (fuzz/) with clang in build-fuzz, generates their seed corpora,
# replays the saved crash inputs in fuzz/regressions/, then runs each target for SECONDS.
# Usage: tools/fuzz.sh [SECONDS_PER_TARGET (default 60)] [TARGET...]
# Environment: CLANG_SUFFIX (default -14), JOBS (default 2), BDX_FUZZ_BUILD (default build-fuzz),
# BDX_FUZZ_EXTRA_FLAGS (added to the compile flags, e.g. -fno-sanitize=pointer-overflow to
# fuzz past a known finding; use its own BDX_FUZZ_BUILD folder).
# One allocation above 512 MB (from inputs of at most 256 KB) counts as a finding.
# Exit 0 when no target crashed; 1 otherwise (the crashing inputs are left under
# build-fuzz/artifacts/). A summary line per target: executions, coverage, crash or not.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
[ $# -gt 0 ] && shift
targets=${*:-"fuzz_diagnose fuzz_read_mat fuzz_read_csv fuzz_read_wav fuzz_database"}
suffix=${CLANG_SUFFIX--14}
jobs=${JOBS:-2}
build=$root/${BDX_FUZZ_BUILD:-build-fuzz}
if ! command -v "clang++$suffix" >/dev/null 2>&1; then
  echo "fuzz.sh: clang++$suffix not found (Debian: clang-14 libclang-rt-14-dev)" >&2
  exit 2
fi

flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
flags="$flags -fno-omit-frame-pointer -g -O1 ${BDX_FUZZ_EXTRA_FLAGS:-}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_C_COMPILER="clang$suffix" -DCMAKE_CXX_COMPILER="clang++$suffix" \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DBEARINGDX_BUILD_TESTS=OFF -DBEARINGDX_BUILD_BENCH=OFF >/dev/null
# shellcheck disable=SC2086
ninja -C "$build" -j "$jobs" make_fuzz_seeds $targets

seeds=$build/seeds
"$build/fuzz/make_fuzz_seeds" "$seeds"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

failed=0
summary=""
for t in $targets; do
  case $t in
    fuzz_database) max_len=262144 ;;
    fuzz_diagnose) max_len=32768 ;;
    *) max_len=65536 ;;
  esac
  bin=$build/fuzz/$t
  # Saved crash inputs first: each must now run clean.
  for r in "$root"/fuzz/regressions/"$t"-*; do
    [ -f "$r" ] || continue
    if "$bin" -runs=1 -malloc_limit_mb=512 "$r" >"$build/$t.regression.log" 2>&1; then
      echo "$t: regression $(basename "$r") passes"
    else
      echo "$t: regression $(basename "$r") STILL FAILS (see $build/$t.regression.log)"
      failed=1
    fi
  done
  corpus=$build/corpus/$t
  artifacts=$build/artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  log=$build/$t.log
  echo "== $t: ${seconds}s (log $log)"
  rc=0
  "$bin" -max_total_time="$seconds" -max_len="$max_len" -timeout=20 -rss_limit_mb=2560 \
    -malloc_limit_mb=512 \
    -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" "$seeds/$t" >"$log" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1)
  if [ "$rc" -ne 0 ]; then
    failed=1
    line="$t: CRASH (rc $rc) after ${runs:-?} executions, $cov; inputs in $artifacts"
    grep -m 3 -E 'ERROR: |runtime error|SUMMARY' "$log" || true
  else
    line="$t: ${runs:-?} executions in ${seconds}s, $cov, no crash"
  fi
  echo "$line"
  summary="$summary$line
"
done
echo "---- summary"
printf '%s' "$summary"
exit "$failed"
