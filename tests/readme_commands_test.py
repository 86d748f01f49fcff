#!/usr/bin/env python3
"""The README's commands work as written.

Runs, against a real diagd serving a copy of the shipped database:
  - every line of the Quick start's client block (health, diagnose, simulate), with
    `build/client/diagctl` pointed at this build and this diagd;
  - the README's rebuild command `diagctl db regenerate $(cat deploy/default-db.args)
    --version NEW ...` exactly as written (through bash, in the repository root), checking the
    job is accepted and then cancelling it (the whole grid takes 46 minutes);
  - that same command again with the version of the shipped build: ALREADY_EXISTS.
Usage: readme_commands_test.py REPO_ROOT DIAGD DIAGCTL
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def code_blocks(readme):
    """The ```sh blocks, each a list of commands (continuation lines joined)."""
    blocks = re.findall(r"```sh\n(.*?)```", readme, re.S)
    out = []
    for b in blocks:
        cmds, cur = [], ""
        for line in b.splitlines():
            if line.endswith("\\"):
                cur += line[:-1].strip() + " "
                continue
            cur += line.strip()
            cmds.append(cur.split("  #")[0].strip())
            cur = ""
        out.append([c for c in cmds if c])
    return out


def main():
    root, diagd, diagctl = sys.argv[1:4]
    readme = open(os.path.join(root, "README.md")).read()
    work = tempfile.mkdtemp(prefix="bdx-readme-")
    db = os.path.join(work, "db.db")
    shutil.copy(os.path.join(root, "deploy", "default.db"), db)
    port_file = os.path.join(work, "port")
    log = open(os.path.join(work, "diagd.log"), "w")
    proc = subprocess.Popen([diagd, "--db", db, "--listen", "127.0.0.1:0", "--port-file",
                             port_file, "--threads", "2"], stderr=log, stdout=log)
    try:
        for _ in range(600):
            if os.path.exists(port_file) and open(port_file).read().strip():
                break
            if proc.poll() is not None:
                fail("diagd exited: " + open(log.name).read())
            time.sleep(0.1)
        port = open(port_file).read().strip()
        env = dict(os.environ, BEARINGDX_SERVER="127.0.0.1:" + port)
        env["PATH"] = os.path.dirname(diagctl) + os.pathsep + env["PATH"]

        def run(cmd, expect_ok=True):
            r = subprocess.run(["bash", "-c", cmd], cwd=root, env=env, capture_output=True,
                               text=True, timeout=600)
            if expect_ok and r.returncode != 0:
                fail("`%s` exited %d:\n%s%s" % (cmd, r.returncode, r.stdout, r.stderr))
            return r

        # 1. The Quick start's client block: the one whose commands start build/client/diagctl.
        quick = [b for b in code_blocks(readme)
                 if b and all(c.startswith("build/client/diagctl") for c in b)]
        if not quick:
            fail("no Quick start block of build/client/diagctl commands in the README")
        ran = 0
        for cmd in quick[0]:
            cmd = cmd.replace("build/client/diagctl", diagctl, 1)
            cmd = cmd.replace("/tmp/", work + "/")
            missing = [p for p in re.findall(r"\.\./shared/\S+", cmd)
                       if not os.path.exists(os.path.join(root, p))]
            if missing:
                print("skipped (data missing: %s): %s" % (missing[0], cmd))
                continue
            r = run(cmd)
            print("ok:", cmd, "->", (r.stdout.strip().splitlines() or [""])[-1][:100])
            ran += 1
        if ran == 0:
            fail("no Quick start command ran")

        # 2. The rebuild command, exactly as the README writes it (minus --wait).
        m = re.search(r"`(diagctl db regenerate \$\(cat deploy/default-db\.args\) --version NEW[^`]*)`",
                      readme)
        if not m:
            fail("the README's `diagctl db regenerate $(cat deploy/default-db.args) --version NEW` "
                 "command is gone")
        cmd = m.group(1).replace(" --wait", "")
        r = run(cmd)
        job = re.search(r"job (\d+) started", r.stdout)
        if not job:
            fail("`%s` did not start a job: %s" % (cmd, r.stdout))
        print("ok:", cmd, "->", r.stdout.strip())
        run("diagctl jobs cancel " + job.group(1))
        # The shipped version is taken: refused at once.
        shipped = re.search(r"--version=(\S+)", open(os.path.join(root, "deploy",
                                                                   "default-db.args")).read())
        r = run(cmd.replace("--version NEW", "--version " + shipped.group(1)), expect_ok=False)
        if r.returncode == 0 or "ALREADY_EXISTS" not in r.stderr:
            fail("a duplicate version was not refused: %d %s" % (r.returncode, r.stderr))
        print("ok: duplicate version refused:", r.stderr.strip()[:120])
    finally:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
        shutil.rmtree(work, ignore_errors=True)
    print("README commands: all passed")


if __name__ == "__main__":
    main()
