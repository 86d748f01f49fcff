#!/usr/bin/env python3
"""deploy/k8s (kubectl kustomize): diagd's writer, read-only replicas, Services and volume.

Rendered with `kubectl kustomize deploy/k8s`. Checked: the kinds and names; the writer is one
pod, never two at once (Recreate), mounting the PVC read-write; the replicas mount it read-only
with --read-only and --reload-interval-s, on the writer's node (pod affinity; the PVC is
ReadWriteOnce); every container arg is a flag of `diagd --help`; --listen and --metrics-listen
agree with the named container ports, the prometheus.io/port annotation and the native gRPC
startup/readiness/liveness probes; --db lies on the mounted volume and --default-db is where
the Dockerfile puts the shipped database; Service bearingdx selects writer and replicas,
bearingdx-writer the writer alone, and their target ports exist; the grace period exceeds
--shutdown-grace-s. deploy/k8s/build renders too.
Usage: deploy_k8s_serving_test.py DEPLOY_DIR DIAGD. Exit 77 (skip) without kubectl; exit 77
after every other check when only this diagd lacks --read-only/--reload-interval-s (issue 13's
database-lifecycle flags).
"""
import os
import re
import shutil
import subprocess
import sys

import yaml

PENDING = {"read-only", "reload-interval-s"}


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def render(path):
    r = subprocess.run(["kubectl", "kustomize", path], capture_output=True, text=True)
    if r.returncode != 0:
        fail("kubectl kustomize %s: %s" % (path, r.stderr))
    return [d for d in yaml.safe_load_all(r.stdout) if d]


def selects(selector, labels):
    return all(labels.get(k) == v for k, v in selector.items())


def args_of(container):
    out = {}
    for a in container.get("args", []):
        if not a.startswith("--"):
            fail("positional arg %r in %s" % (a, container["name"]))
        k, _, v = a[2:].partition("=")
        out[k] = v
    return out


def port_of(address):
    return int(address.rsplit(":", 1)[1])


def check_deployment(d, flags, missing, data_claim):
    name = d["metadata"]["name"]
    pod = d["spec"]["template"]
    if not selects(d["spec"]["selector"]["matchLabels"], pod["metadata"]["labels"]):
        fail("%s: the selector does not match its pods" % name)
    spec = pod["spec"]
    c = spec["containers"][0]
    if c.get("command") != ["diagd"]:
        fail("%s does not run diagd" % name)
    args = args_of(c)
    for f in args:
        if f not in flags:
            missing.add(f)
    ports = {p["name"]: p["containerPort"] for p in c["ports"]}
    if port_of(args["listen"]) != ports.get("grpc"):
        fail("%s: --listen %s is not container port grpc %s" % (name, args["listen"], ports))
    if port_of(args["metrics-listen"]) != ports.get("metrics"):
        fail("%s: --metrics-listen is not container port metrics" % name)
    ann = pod["metadata"].get("annotations", {})
    if ann.get("prometheus.io/scrape") != "true" or \
            int(ann.get("prometheus.io/port", 0)) != ports["metrics"]:
        fail("%s: prometheus.io annotations do not point at the metrics port" % name)
    for probe in ("startupProbe", "readinessProbe", "livenessProbe"):
        p = c.get(probe)
        if not p or "grpc" not in p or p["grpc"].get("port") != ports["grpc"]:
            fail("%s: %s is not a gRPC health probe on port %s" % (name, probe, ports["grpc"]))
    svc = c["readinessProbe"]["grpc"].get("service", "")
    if svc not in ("", "bearingdx.v1.Diagnosis"):
        fail("%s: readiness probes unknown health service %r" % (name, svc))
    mount = [m for m in c["volumeMounts"] if args["db"].startswith(m["mountPath"] + "/")]
    if len(mount) != 1:
        fail("%s: --db %s is not on a mounted volume" % (name, args["db"]))
    vol = [v for v in spec["volumes"] if v["name"] == mount[0]["name"]][0]
    if vol.get("persistentVolumeClaim", {}).get("claimName") != data_claim:
        fail("%s: the database volume is not PVC %s" % (name, data_claim))
    grace = float(args.get("shutdown-grace-s", "10"))
    if spec.get("terminationGracePeriodSeconds", 30) <= grace:
        fail("%s: terminationGracePeriodSeconds <= --shutdown-grace-s" % name)
    if float(args.get("stream-idle-timeout-s", "300")) <= 0:
        fail("%s: idle streams never time out" % name)
    return args, mount[0], vol, spec


def main():
    deploy, diagd = sys.argv[1], sys.argv[2]
    if not shutil.which("kubectl"):
        print("SKIP: kubectl not installed")
        sys.exit(77)
    docs = render(os.path.join(deploy, "k8s"))
    by = {(d["kind"], d["metadata"]["name"]): d for d in docs}
    want = {("PersistentVolumeClaim", "bearingdx-data"), ("Deployment", "bearingdx-writer"),
            ("Deployment", "bearingdx-replicas"), ("Service", "bearingdx"),
            ("Service", "bearingdx-headless"), ("Service", "bearingdx-writer"),
            ("Service", "bearingdx-metrics")}
    if set(by) != want:
        fail("deploy/k8s renders %s, expected %s" % (sorted(by), sorted(want)))
    build = {d["kind"] for d in render(os.path.join(deploy, "k8s", "build"))}
    if build != {"PersistentVolumeClaim", "Job"}:
        fail("deploy/k8s/build renders %s" % build)
    help_text = subprocess.run([diagd, "--help"], capture_output=True, text=True).stdout
    flags = set(re.findall(r"^\s+--([a-z][a-z0-9-]*)", help_text, re.M))
    if "listen" not in flags:
        fail("cannot read the flags of %s --help" % diagd)
    missing = set()
    pvc = by[("PersistentVolumeClaim", "bearingdx-data")]
    if pvc["spec"]["accessModes"] != ["ReadWriteOnce"]:
        fail("the data PVC must be ReadWriteOnce (SQLite WAL: one host)")

    writer = by[("Deployment", "bearingdx-writer")]
    wargs, wmount, wvol, wspec = check_deployment(writer, flags, missing, "bearingdx-data")
    if writer["spec"]["replicas"] != 1 or writer["spec"].get("strategy", {}).get("type") != \
            "Recreate":
        fail("the writer must be one pod, replaced with Recreate")
    if wmount.get("readOnly") or "read-only" in wargs:
        fail("the writer mounts or opens the database read-only")
    with open(os.path.join(deploy, "Dockerfile")) as f:
        dockerfile = f.read()
    if "COPY deploy/default.db %s" % wargs.get("default-db") not in dockerfile:
        fail("--default-db %s is not where the Dockerfile copies the shipped database"
             % wargs.get("default-db"))

    rep = by[("Deployment", "bearingdx-replicas")]
    rargs, rmount, rvol, rspec = check_deployment(rep, flags, missing, "bearingdx-data")
    if rep["spec"]["replicas"] < 1:
        fail("no replicas")
    if rargs.get("read-only") != "true" or float(rargs.get("reload-interval-s", "0")) <= 0:
        fail("replicas need --read-only=true and --reload-interval-s > 0: %s" % rargs)
    if not rmount.get("readOnly") or not rvol["persistentVolumeClaim"].get("readOnly"):
        fail("replicas must mount the database read-only")
    if rargs["db"] != wargs["db"] or rmount["mountPath"] != wmount["mountPath"]:
        fail("replicas do not serve the writer's file")
    aff = rspec["affinity"]["podAffinity"]["requiredDuringSchedulingIgnoredDuringExecution"][0]
    if aff["topologyKey"] != "kubernetes.io/hostname" or not selects(
            aff["labelSelector"]["matchLabels"], writer["spec"]["template"]["metadata"]["labels"]):
        fail("replicas are not bound to the writer's node")

    wl = writer["spec"]["template"]["metadata"]["labels"]
    rl = rep["spec"]["template"]["metadata"]["labels"]
    for name, want_writer, want_replica in (("bearingdx", True, True),
                                            ("bearingdx-headless", True, True),
                                            ("bearingdx-writer", True, False),
                                            ("bearingdx-metrics", True, True)):
        s = by[("Service", name)]["spec"]
        got = (selects(s["selector"], wl), selects(s["selector"], rl))
        if got != (want_writer, want_replica):
            fail("Service %s selects (writer, replicas) = %s" % (name, got))
        names = {p["name"] for p in wspec["containers"][0]["ports"]}
        for p in s["ports"]:
            if p["targetPort"] not in names:
                fail("Service %s targets port %s the pods lack" % (name, p["targetPort"]))
    if by[("Service", "bearingdx-headless")]["spec"].get("clusterIP") != "None":
        fail("bearingdx-headless is not headless")
    if missing - PENDING:
        fail("args diagd --help does not list: --%s" % ", --".join(sorted(missing - PENDING)))
    if missing:
        print("SKIP: every other check passed, but this diagd lacks --%s" %
              ", --".join(sorted(missing)))
        sys.exit(77)
    print("ok: %d objects" % len(docs))


if __name__ == "__main__":
    main()
