#!/bin/sh
# Builds the damage database on a Kubernetes cluster: the volume and the Indexed Job of
# shards, a wait for all of them, then the merge Job. The image bearingdx:latest must be
# reachable by the cluster (docker build -f deploy/Dockerfile -t bearingdx .).
#   deploy/k8s/build/build-database.sh [--timeout 2h]
# The result is /shards/bearingdx.db on the bearingdx-shards volume; copy it out with
#   kubectl cp <a pod mounting the volume>:/shards/bearingdx.db bearingdx.db
set -eu
timeout=2h
[ "${1:-}" = "--timeout" ] && timeout=$2
here=$(cd "$(dirname "$0")" && pwd)
kubectl apply -k "$here"
echo "waiting for the shards (kubectl get pods -l app.kubernetes.io/component=database-build)"
kubectl wait --for=condition=complete --timeout="$timeout" job/bearingdx-build-shards
kubectl delete job bearingdx-merge-shards --ignore-not-found
kubectl apply -f "$here/merge-job.yaml"
kubectl wait --for=condition=complete --timeout=30m job/bearingdx-merge-shards
kubectl logs job/bearingdx-merge-shards
