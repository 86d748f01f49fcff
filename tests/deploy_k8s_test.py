#!/usr/bin/env python3
"""deploy/k8s/build (the sharded database build): the manifests parse and agree with each other and with bdxtool's flags.

The shard Job is an Indexed Job whose completions, parallelism and --shard-count agree; each
pod writes shard-$(JOB_COMPLETION_INDEX).db; the merge Job lists exactly those files; both
mount the same claim; the calibration file it names exists in deploy/calibration (the image
copies that folder); the build flags are those of deploy/default-db.args; every build flag is one `bdxtool build-shard --help` lists.
Usage: deploy_k8s_test.py DEPLOY_DIR DIAGD
"""
import os
import re
import subprocess
import sys

import yaml


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def main():
    deploy, bdxtool = sys.argv[1], sys.argv[2]
    k8s = os.path.join(deploy, "k8s", "build")
    docs = {}
    for name in sorted(os.listdir(k8s)):
        if name.endswith(".yaml"):
            with open(os.path.join(k8s, name)) as f:
                docs[name] = list(yaml.safe_load_all(f))
    kust = docs["kustomization.yaml"][0]
    for r in kust["resources"]:
        if r not in docs:
            fail("kustomization lists missing " + r)
    build = docs["build-shards-job.yaml"][0]
    merge = docs["merge-job.yaml"][0]
    pvc = docs["shards-pvc.yaml"][0]
    if build["kind"] != "Job" or build["spec"].get("completionMode") != "Indexed":
        fail("build-shards-job.yaml is not an Indexed Job")
    n = build["spec"]["completions"]
    if build["spec"]["parallelism"] != n:
        fail("parallelism %s != completions %s" % (build["spec"]["parallelism"], n))
    pod = build["spec"]["template"]["spec"]
    c = pod["containers"][0]
    args = c["args"]
    if c.get("command") != ["bdxtool"] or args[0] != "build-shard":
        fail("the shard pods do not run bdxtool build-shard")
    flags = dict(a[2:].split("=", 1) if "=" in a else (a[2:], "") for a in args[1:])
    if int(flags.get("shard-count", "0")) != n:
        fail("--shard-count %s != completions %s" % (flags.get("shard-count"), n))
    if "shard-index" in flags:
        fail("--shard-index must come from JOB_COMPLETION_INDEX, not be fixed")
    if flags.get("out") != "/shards/shard-$(JOB_COMPLETION_INDEX).db":
        fail("unexpected --out " + str(flags.get("out")))
    if pod.get("restartPolicy") != "OnFailure":
        fail("shard pods must restart in place to resume their shard")
    help_text = subprocess.run([bdxtool, "build-shard", "--help"], capture_output=True,
                               text=True, check=True).stdout
    known = set(re.findall(r"^\s+--([a-z-]+)", help_text, re.M))
    for f in flags:
        if f not in known:
            fail("--%s is not a bdxtool build-shard flag" % f)
    cal = flags.get("calibration", "")
    prefix = "/usr/local/share/bearingdx/calibration/"
    if not cal.startswith(prefix) or not os.path.exists(
            os.path.join(deploy, "calibration", cal[len(prefix):])):
        fail("calibration %s is not a file of deploy/calibration" % cal)
    # The spec is the shipped database's (deploy/default-db.args), calibration path aside.
    with open(os.path.join(deploy, "default-db.args")) as f:
        shipped = dict(l.strip()[2:].split("=", 1) for l in f
                       if l.strip() and not l.startswith("#"))
    job_spec = {k: v for k, v in flags.items()
                if k not in ("shard-count", "out", "threads", "force")}
    if os.path.basename(job_spec.get("calibration", "")) != os.path.basename(
            shipped.get("calibration", "")):
        fail("the Job's calibration differs from deploy/default-db.args'")
    job_spec.pop("calibration", None)
    shipped.pop("calibration", None)
    if job_spec != shipped:
        fail("the Job's build flags %s differ from deploy/default-db.args %s" % (job_spec, shipped))
    margs = merge["spec"]["template"]["spec"]["containers"][0]["args"]
    if margs[0] != "merge-shards":
        fail("the merge Job does not run bdxtool merge-shards")
    shards = [a for a in margs[1:] if not a.startswith("--")]
    want = ["/shards/shard-%d.db" % i for i in range(n)]
    if shards != want:
        fail("merge lists %s, expected %s" % (shards, want))
    claims = {v["persistentVolumeClaim"]["claimName"]
              for d in (build, merge) for v in d["spec"]["template"]["spec"]["volumes"]}
    if claims != {pvc["metadata"]["name"]}:
        fail("the Jobs do not share the claim %s: %s" % (pvc["metadata"]["name"], claims))
    with open(os.path.join(deploy, "Dockerfile")) as f:
        if "deploy/calibration" not in f.read():
            fail("the image does not carry deploy/calibration")
    print("ok: %d shards, %d build flags checked" % (n, len(flags)))


if __name__ == "__main__":
    main()
