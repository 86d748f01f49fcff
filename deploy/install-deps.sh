#!/usr/bin/env bash
# Installs exactly the Debian 12 packages bearingdx needs to build, test and run.
# Used by the README, .ci/run and deploy/Dockerfile. Idempotent; needs root (or sudo).
#
#   deploy/install-deps.sh            # build + test + run dependencies
#   deploy/install-deps.sh --runtime  # only what a built diagd/diagctl needs at run time
set -euo pipefail

build_pkgs=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libfftw3-dev
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc
  libspdlog-dev libsqlite3-dev sqlite3
  libgtest-dev libgmock-dev libbenchmark-dev
  zlib1g-dev libmatio-dev libsndfile1-dev libsoxr-dev libnlopt-cxx-dev prometheus-cpp-dev
  python3 python3-grpcio python3-protobuf python3-numpy python3-scipy python3-yaml openssl docker-compose nginx-light
  prometheus
  clang-14 libclang-rt-14-dev
  libplplot-dev plplot-driver-cairo chromium
)
runtime_pkgs=(
  ca-certificates libgrpc++1.51 libprotobuf32 libfftw3-double3 libfftw3-single3
  libspdlog1.10 libsqlite3-0 libmatio11 libsndfile1 libsoxr0 libnlopt-cxx0
  libprometheus-cpp-core1.0 libprometheus-cpp-pull1.0 libplplot17 plplot-driver-cairo
)

pkgs=("${build_pkgs[@]}")
[[ ${1:-} == --runtime ]] && pkgs=("${runtime_pkgs[@]}")

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; fi

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
