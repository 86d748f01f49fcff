#!/usr/bin/python3
"""Location on simulated machines that ring their impacts above the 12 kHz analysis band,
with the wideband lines (engine/dsp/wideband.h) on and off.

The machine: the shipped calibration with a 100x stiffer housing support (5e8 N/m) and the
sensor mount at 9 kHz (damping 0.1), a white background (the fitted one exists at 12 kHz
only), simulated at 48 kHz for inner, outer and ball pits of 0.3556 mm and for a healthy
bearing, over background levels that bury the part of the impacts below 4.7 kHz step by step.
Then the database's own model (the shipped calibration, white background) at 48 kHz, inner,
outer and ball pits of 0.18-0.53 mm: the location with and without the wideband lines.
Every record is diagnosed by two diagd serving a copy of the same database, one with
--wideband-max-rate-hz 0. Nothing here is fitted; it is a simulated machine unlike CWRU's.

usage: tools/wideband_sweep.py [--build build] [--db deploy/default.db] [--seeds 2]
"""
import argparse
import collections
import json
import os
import contextlib
import shutil
import subprocess
import tempfile

from local_diagd import LocalDiagd

LOCATIONS = ["inner", "outer", "ball", "none"]
NOISE_G = ["0.3", "0.6", "1.0", "1.5"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--db", default="deploy/default.db")
    ap.add_argument("--calibration", default="deploy/calibration/normal-97-part1-v4.json")
    ap.add_argument("--seeds", type=int, default=2)
    a = ap.parse_args()
    diagctl = os.path.join(a.build, "client/diagctl")
    work = tempfile.mkdtemp(prefix="wideband-sweep-")
    cal = json.load(open(a.calibration))
    cal.pop("background", None)  # fitted at 12 kHz: white noise at 48 kHz instead
    sim = cal["simulator"]
    sim["sensor_mount_hz"] = 9000.0
    sim["sensor_mount_damping_ratio"] = 0.1
    sim["support_radial_stiffness_n_m"] = sim["support_tangential_stiffness_n_m"] = 5e8
    cal_path = os.path.join(work, "stiff-9khz.json")
    json.dump(cal, open(cal_path, "w"))
    # The database's own model (the shipped calibration, white background) at 48 kHz: where it
    # rings inside the analysis band, the wideband lines must not change the answers.
    own = json.load(open(a.calibration))
    own.pop("background", None)
    own_path = os.path.join(work, "own-model.json")
    json.dump(own, open(own_path, "w"))

    with contextlib.ExitStack() as stack:
        servers = {name: stack.enter_context(LocalDiagd(a.build, a.db, extra)).address
                   for name, extra in (("on", []), ("off", ["--wideband-max-rate-hz", "0"]))}
        votes = collections.defaultdict(collections.Counter)
        for loc in LOCATIONS:
            for noise in NOISE_G:
                for seed in range(1, a.seeds + 1):
                    rec = os.path.join(work, f"{loc}_{noise}_{seed}.csv")
                    defect = [] if loc == "none" else ["--defect", f"{loc}:0.3556:0.2794"]
                    subprocess.run([diagctl, "simulate", "--rpm", "1797", "--duration", "3",
                                    "--fs", "48000", "--out", rec, "--calibration", cal_path,
                                    "--noise-g", noise, "--seed", str(seed)] + defect,
                                   check=True, capture_output=True)
                    for name, address in servers.items():
                        out = subprocess.run([diagctl, "--server", address,
                                              "diagnose", rec, "--rpm", "1797", "--json"],
                                             capture_output=True, text=True).stdout
                        for line in out.splitlines():
                            if line.startswith("{"):
                                d = json.loads(line)
                                if "window" in d and "location" in d:
                                    votes[(name, loc, noise)][d["location"]] += 1
        print("location right, windows (3 one-second windows x seeds), 48 kHz, 9 kHz mount")
        print(f"{'truth':6} {'noise g':>7}   {'wideband on':28} wideband off")
        totals = collections.Counter()
        for loc in LOCATIONS:
            for noise in NOISE_G:
                row = []
                for name in ("on", "off"):
                    v = votes[(name, loc, noise)]
                    n = sum(v.values())
                    totals[(name, loc == "none", "right")] += v[loc]
                    totals[(name, loc == "none", "all")] += n
                    row.append(f"{v[loc]}/{n} {dict(v)}")
                print(f"{loc:6} {noise:>7}   {row[0]:28} {row[1]}")
        for name in ("on", "off"):
            print(f"wideband {name}: fault windows located {totals[(name, False, 'right')]}"
                  f"/{totals[(name, False, 'all')]}, healthy windows none "
                  f"{totals[(name, True, 'right')]}/{totals[(name, True, 'all')]}")
        same = total = 0
        for loc in ("inner", "outer", "ball"):
            for width in ("0.1778", "0.3556", "0.5334"):
                rec = os.path.join(work, f"own_{loc}_{width}.csv")
                subprocess.run([diagctl, "simulate", "--rpm", "1797", "--duration", "3", "--fs",
                                "48000", "--out", rec, "--calibration", own_path, "--seed", "7",
                                "--defect", f"{loc}:{width}:0.2794"],
                               check=True, capture_output=True)
                answers = {}
                for name, address in servers.items():
                    out = subprocess.run([diagctl, "--server", address, "diagnose",
                                          rec, "--rpm", "1797", "--json"],
                                         capture_output=True, text=True).stdout
                    answers[name] = [json.loads(line)["location"] for line in out.splitlines()
                                     if line.startswith("{") and "\"window\"" in line]
                total += len(answers["on"])
                same += sum(x == y for x, y in zip(answers["on"], answers["off"]))
        print(f"the database's own model at 48 kHz (shipped calibration, white background, "
              f"0.18-0.53 mm pits): the same location with and without in {same} of {total} "
              f"windows")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
