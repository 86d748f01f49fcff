#!/bin/sh
# deploy/docker-compose.yml is a valid Compose file, in the default and in the "lb" profile,
# and describes what DESIGN §2 promises: diagd with gRPC + metrics ports and a data volume;
# under "lb" two replicas behind nginx with deploy/nginx-grpc.conf mounted.
# Usage: deploy_compose_test.sh DEPLOY_DIR. Exit 77 (skip) when docker-compose is absent.
set -eu
deploy_dir=$1
if ! command -v docker-compose >/dev/null 2>&1; then
  echo "SKIP: docker-compose not installed (Debian package docker-compose)"
  exit 77
fi
cd "$deploy_dir"
fail() { echo "FAIL: $*"; exit 1; }

default=$(docker-compose -f docker-compose.yml config) || fail "docker-compose config rejects the file"
lb=$(docker-compose -f docker-compose.yml --profile lb config) || fail "config --profile lb rejects it"

# The default profile: only the single diagd is started.
services=$(docker-compose -f docker-compose.yml config --services | sort | tr '\n' ' ')
echo "services: $services"
case "$default" in *"50051:50051"*|*"published: 50051"*) ;; *) fail "diagd does not publish 50051";; esac
case "$default" in *"/var/lib/bearingdx/data"*) ;; *) fail "no data volume for diagd";; esac
case "$default" in *"BEARINGDX_LISTEN: 0.0.0.0:50051"*) ;; *) fail "BEARINGDX_LISTEN not set";; esac
# What `up` would start without a profile: services with no profiles key.
for s in diagd-a diagd-b lb; do
  printf '%s\n' "$default" | awk -v s="  $s:" '$0==s{f=1;next} /^  [^ ]/{f=0} f&&/profiles:/{p=1} END{exit !p}' \
    || fail "$s is not limited to a profile"
done

# The lb profile: two replicas and nginx with the gRPC config.
for s in diagd-a diagd-b lb; do
  case "$lb" in *"  $s:"*) ;; *) fail "--profile lb lacks service $s";; esac
done
case "$lb" in *"nginx-grpc.conf"*) ;; *) fail "lb does not mount nginx-grpc.conf";; esac
case "$lb" in *"service_healthy"*) ;; *) fail "lb does not wait for healthy replicas";; esac
echo "PASS"
