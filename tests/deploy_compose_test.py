#!/usr/bin/env python3
"""deploy/docker-compose.yml, nginx-grpc.conf and prometheus.yml describe one deployment.

`docker-compose config` accepts the file in the default and the "lb" profile. What `up` starts:
the writer diagd alone by default; with --profile lb the writer, two read-only replicas, nginx
and Prometheus, each once. One database volume: the writer mounts it read-write, the replicas
read-only with --read-only and --reload-interval-s set. nginx's upstreams name exactly those
diagd services (DatabaseAdmin: the writer alone, `grpc_next_upstream off`). Prometheus scrapes
every diagd's metrics port, and `promtool check config` accepts prometheus.yml and its rules.
Every BEARINGDX_* variable is a flag of `diagd --help`.
Usage: deploy_compose_test.py DEPLOY_DIR DIAGD. Exit 77 (skip) without docker-compose; exit 77
after every other check passed when only this diagd lacks flags the files use (issue 13's
--read-only/--reload-interval-s land with the database-lifecycle work).
"""
import os
import re
import shutil
import subprocess
import sys

import yaml

WRITER = "diagd"
# Flags of issue 13's database-lifecycle work: until this diagd has them, the test skips (77)
# after every other check; any other flag the files use and diagd lacks fails.
PENDING = {"read-only", "reload-interval-s"}


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def compose(deploy, *args):
    r = subprocess.run(["docker-compose", "-f", "docker-compose.yml", *args], cwd=deploy,
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail("docker-compose %s rejects the file: %s" % (" ".join(args), r.stderr))
    return r.stdout


def started(config, profiles):
    """Services `up` starts: those without profiles, and those of an active profile."""
    return sorted(n for n, s in config["services"].items()
                  if not s.get("profiles") or set(s["profiles"]) & set(profiles))


def mounts(service):
    """[(volume, target, read_only)] of a service in `docker-compose config` output."""
    out = []
    for v in service.get("volumes", []):
        if isinstance(v, str):
            parts = v.split(":")
            out.append((parts[0], parts[1], len(parts) > 2 and "ro" in parts[2].split(",")))
        else:
            out.append((v.get("source"), v.get("target"), bool(v.get("read_only"))))
    return out


def diagd_flags(diagd):
    help_text = subprocess.run([diagd, "--help"], capture_output=True, text=True).stdout
    return set(re.findall(r"^\s+--([a-z][a-z0-9-]*)", help_text, re.M))


def main():
    deploy, diagd = sys.argv[1], sys.argv[2]
    if not shutil.which("docker-compose"):
        print("SKIP: docker-compose not installed (Debian package docker-compose)")
        sys.exit(77)
    default = yaml.safe_load(compose(deploy, "config"))
    lb = yaml.safe_load(compose(deploy, "--profile", "lb", "config"))
    replicas = ["diagd-replica-1", "diagd-replica-2"]
    if started(default, []) != [WRITER]:
        fail("the default profile starts %s, expected only the writer" % started(default, []))
    want = sorted([WRITER, "lb", "prometheus"] + replicas)
    if started(lb, ["lb"]) != want:
        fail("--profile lb starts %s, expected %s" % (started(lb, ["lb"]), want))
    svc = lb["services"]
    diagds = [WRITER] + replicas
    data = "/var/lib/bearingdx/data"
    flags = diagd_flags(diagd)
    missing = set()
    metrics_ports = {}
    for name in diagds:
        s = svc[name]
        env = s.get("environment", {})
        for key in env:
            if key.startswith("BEARINGDX_"):
                flag = key[len("BEARINGDX_"):].lower().replace("_", "-")
                if flag not in flags:
                    missing.add(flag)
        if env.get("BEARINGDX_LISTEN", "").rsplit(":", 1)[-1] != "50051":
            fail("%s does not listen on 50051" % name)
        m = env.get("BEARINGDX_METRICS_LISTEN", "")
        if not m:
            fail("%s has no metrics endpoint" % name)
        metrics_ports[name] = m.rsplit(":", 1)[-1]
        if float(env.get("BEARINGDX_STREAM_IDLE_TIMEOUT_S", "300")) > 300:
            fail("%s: a stream idle timeout above nginx's 400 s stream timeouts" % name)
        vols = [v for v in mounts(s) if v[1] == data]
        if len(vols) != 1 or vols[0][0] != "bearingdx-data":
            fail("%s does not mount volume bearingdx-data at %s: %s" % (name, data, mounts(s)))
        read_only = vols[0][2]
        if name == WRITER:
            if read_only:
                fail("the writer mounts the database read-only")
            if str(env.get("BEARINGDX_READ_ONLY", "false")).lower() in ("1", "true", "yes", "on"):
                fail("the writer runs --read-only")
        else:
            if not read_only:
                fail("%s mounts the database read-write" % name)
            if str(env.get("BEARINGDX_READ_ONLY")).lower() != "true":
                fail("%s lacks BEARINGDX_READ_ONLY=true" % name)
            if float(env.get("BEARINGDX_RELOAD_INTERVAL_S", "0")) <= 0:
                fail("%s does not poll for a new build (BEARINGDX_RELOAD_INTERVAL_S)" % name)
            if "diagd" not in s.get("depends_on", {}):
                fail("%s does not wait for the writer to create the database" % name)
    if "50051" not in str(default["services"][WRITER].get("ports")):
        fail("the writer does not publish 50051")
    for dep in diagds:
        if svc["lb"]["depends_on"].get(dep, {}).get("condition") != "service_healthy":
            fail("nginx does not wait for a healthy %s" % dep)

    # nginx: the upstreams are these services.
    conf = open(os.path.join(deploy, "nginx-grpc.conf")).read()
    if not any(str(m[0]).endswith("nginx-grpc.conf") for m in mounts(svc["lb"])):
        fail("lb does not mount nginx-grpc.conf")
    upstreams = dict(re.findall(r"upstream\s+(\w+)\s*\{([^}]*)\}", conf))
    hosts = {k: re.findall(r"server\s+([\w.-]+):50051", v) for k, v in upstreams.items()}
    if hosts.get("diagd_writer") != [WRITER]:
        fail("upstream diagd_writer is %s, expected the writer alone" % hosts.get("diagd_writer"))
    if sorted(hosts.get("diagd_all", [])) != sorted(diagds):
        fail("upstream diagd_all is %s, expected %s" % (hosts.get("diagd_all"), diagds))
    admin = re.search(r"location\s+/bearingdx\.v1\.DatabaseAdmin/\s*\{([^}]*)\}", conf)
    if not admin or "grpc_pass grpc://diagd_writer;" not in admin.group(1) or \
            "grpc_next_upstream off;" not in admin.group(1):
        fail("DatabaseAdmin is not sent to the writer alone with grpc_next_upstream off")

    # Prometheus: every diagd's metrics port, a valid configuration.
    prom = yaml.safe_load(open(os.path.join(deploy, "prometheus.yml")))
    targets = sorted(t for sc in prom["scrape_configs"] for st in sc["static_configs"]
                     for t in st["targets"])
    want_targets = sorted("%s:%s" % (n, metrics_ports[n]) for n in diagds)
    if targets != want_targets:
        fail("prometheus.yml scrapes %s, expected %s" % (targets, want_targets))
    pm = mounts(svc["prometheus"])
    for f in ["prometheus.yml"] + prom.get("rule_files", []):
        if not any(str(m[0]).endswith(f) and m[1] == "/etc/prometheus/" + f for m in pm):
            fail("the prometheus service does not mount %s at /etc/prometheus/" % f)
    if shutil.which("promtool"):
        r = subprocess.run(["promtool", "check", "config", "prometheus.yml"], cwd=deploy,
                           capture_output=True, text=True)
        if r.returncode != 0:
            fail("promtool check config: %s%s" % (r.stdout, r.stderr))
        print(r.stdout.strip())
    else:
        print("note: promtool not installed (Debian package prometheus): config not validated")
    if missing - PENDING:
        fail("the compose file sets BEARINGDX_ variables diagd --help does not list: --%s"
             % ", --".join(sorted(missing - PENDING)))
    if missing:
        print("SKIP: every other check passed, but this diagd lacks --%s (used by the compose "
              "file)" % ", --".join(sorted(missing)))
        sys.exit(77)
    print("PASS: %s" % ", ".join(want))


if __name__ == "__main__":
    main()
