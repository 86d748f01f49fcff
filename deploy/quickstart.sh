#!/usr/bin/env bash
# The README's run command: installs what is missing, builds, and starts diagd serving the
# default database on 127.0.0.1:50051 (metrics on 127.0.0.1:9464).
#   deploy/quickstart.sh [extra diagd flags...]
# BUILD_DIR (default build), BEARINGDX_LISTEN and BEARINGDX_DB are honoured.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)" --target diagd diagctl
mkdir -p var
echo "quickstart: starting diagd; try '$build/client/diagctl health' in another shell"
exec "$build/server/diagd" --listen "${BEARINGDX_LISTEN:-127.0.0.1:50051}" \
  --db "${BEARINGDX_DB:-var/bearingdx.db}" \
  --metrics-listen "${BEARINGDX_METRICS_LISTEN:-127.0.0.1:9464}" "$@"
