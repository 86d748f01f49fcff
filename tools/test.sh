#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs the whole suite.
#   tools/test.sh [ctest args...]     e.g. tools/test.sh -L unit
# BUILD_DIR (default build) and BEARINGDX_CWRU_DIR (default ../shared/data/cwru) are honoured.
# The whole suite (no ctest args) ends with a bounded fuzzing run: tools/fuzz.sh replays the
# saved crash inputs and runs each libFuzzer target for BDX_FUZZ_SECONDS (default 10; 0 skips)
# in build-fuzz (clang).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
build=${BUILD_DIR:-build}
jobs=$(nproc)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  ${BEARINGDX_CWRU_DIR:+-DBEARINGDX_CWRU_DIR="$BEARINGDX_CWRU_DIR"}
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 900 "$@"
fuzz_s=${BDX_FUZZ_SECONDS:-10}
if [[ $# -eq 0 && $fuzz_s -gt 0 ]]; then
  JOBS=$jobs tools/fuzz.sh "$fuzz_s"
fi
