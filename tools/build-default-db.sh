#!/bin/sh
# Rebuilds deploy/default.db, the damage database that ships with the project, from the spec in
# deploy/default-db.args (the paper's grid on the CWRU speeds, calibrated on the healthy CWRU
# baseline, plus an a-priori cage slip and motor preload: the calibration file it names). It
# runs SHARDS `bdxtool build-shard` processes side by side (one per core by default) and joins
# them with `bdxtool merge-shards`,
# the same path as the Kubernetes Job of deploy/k8s/build/.
#   tools/build-default-db.sh [--shards N] [--bdxtool PATH] [--out FILE]
# A run that is interrupted resumes where it stopped when started again (work in progress is
# kept in build/default-db-shards/).
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
shards=$(nproc)
bdxtool=$root/build/offline/bdxtool
out=$root/deploy/default.db
while [ $# -gt 0 ]; do
  case $1 in
    --shards) shards=$2; shift 2 ;;
    --bdxtool) bdxtool=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "build-default-db: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$bdxtool" ] || { echo "build-default-db: $bdxtool not built (cmake --build build --target bdxtool)" >&2; exit 1; }
cd "$root"
work=$root/build/default-db-shards
mkdir -p "$work"
args=$(grep -v '^#' deploy/default-db.args | tr '\n' ' ')
start=$(date +%s)
pids=""
i=0
while [ $i -lt "$shards" ]; do
  # shellcheck disable=SC2086
  "$bdxtool" build-shard --out "$work/shard-$i.db" --shard-count "$shards" --shard-index $i \
    --threads 1 --force $args 2>"$work/shard-$i.log" &
  pids="$pids $!"
  i=$((i + 1))
done
echo "build-default-db: $shards shards running (progress in $work/shard-*.log)"
status=0
for p in $pids; do wait "$p" || status=1; done
[ $status -eq 0 ] || { echo "build-default-db: a shard failed; see $work/shard-*.log" >&2; exit 1; }
files=""
i=0
while [ $i -lt "$shards" ]; do files="$files $work/shard-$i.db"; i=$((i + 1)); done
# shellcheck disable=SC2086
"$bdxtool" merge-shards --out "$out" --force $files
echo "build-default-db: $out in $(( $(date +%s) - start )) s"
