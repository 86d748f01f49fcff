#!/usr/bin/python3
"""Outer pits at 6:00, 3:00 and 12:00, located, sized and placed by databases with and without
the pit's position as an axis (issue 12 item 2).

The records are the database's own model (the shipped calibration with its coloured
background), so this separates what the rows can tell from the model gap: outer pits of
0.1778, 0.3556, 0.5334 and 1.0 mm at each position, at 1785 rpm (between the grid's 1797 and
1772), new noise seeds, 3-s records cut into 1-s windows. Every database named is served by its
own diagd (a copy) and scored by `diagctl evaluate` per position. Nothing here is fitted.

usage: tools/outer_position_sweep.py [--build build] [--seeds 2] DB [DB ...]
  e.g. tools/outer_position_sweep.py <(git show <rev>:deploy/default.db) deploy/default.db
"""
import argparse
import json
import os
import shutil
import subprocess
import tempfile

from local_diagd import LocalDiagd

POSITIONS = [("6:00", 0), ("3:00", 90), ("12:00", 180)]  # clock, degrees from the load centre
WIDTHS_MM = ["0.1778", "0.3556", "0.5334", "1.0"]
RPM = "1785"


def percent(x):
    return "   -  " if x is None else f"{100 * x:5.1f}%"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--calibration", default="deploy/calibration/normal-97-part1-v4.json")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("databases", nargs="+")
    a = ap.parse_args()
    diagctl = os.path.join(a.build, "client/diagctl")
    work = tempfile.mkdtemp(prefix="outer-position-sweep-")
    manifests = {}
    for clock, deg in POSITIONS:
        path = os.path.join(work, f"manifest-{deg}.tsv")
        with open(path, "w") as m:
            m.write("file\tlocation\touter_position\tdiameter_mm\trpm\tsample_rate_hz\n")
            for w in WIDTHS_MM:
                for seed in range(a.seeds):
                    name = f"outer-{deg}-{w}-{seed}.wav"
                    subprocess.run([diagctl, "simulate", "--rpm", RPM, "--duration", "3", "--fs",
                                    "12000", "--defect", f"outer:{w}:0.2794@{deg}", "--seed",
                                    str(1000 + seed), "--calibration", a.calibration, "--out",
                                    os.path.join(work, name)],
                                   check=True, capture_output=True)
                    m.write(f"{name}\touter\t{clock}\t{w}\t{RPM}\t12000\n")
        manifests[clock] = path
    print(f"outer pits of {', '.join(WIDTHS_MM)} mm at {RPM} rpm, {a.seeds} seeds, 3 windows "
          f"each; the shipped calibration ({a.calibration})")
    print(f"{'database':<40} {'position':>8} {'located':>8} {'code':>7} {'|err| mm':>9} "
          f"{'inside':>7} {'placed':>7}")
    try:
        for src in a.databases:
            with LocalDiagd(a.build, src) as server:
                for clock, _ in POSITIONS:
                    out = subprocess.run([diagctl, "--server", server.address, "evaluate",
                                          manifests[clock], "--json"],
                                         check=True, capture_output=True, text=True).stdout
                    ev = json.loads(out)
                    c = ev["classes"]["outer"]
                    print(f"{src[-40:]:<40} {clock:>8} {percent(c['window_location_accuracy'])} "
                          f"{percent(c.get('range_code_accuracy'))} "
                          f"{c.get('mean_width_error_mm') or float('nan'):9.3f} "
                          f"{percent(c.get('width_interval_coverage'))} "
                          f"{percent(ev.get('outer_position_accuracy'))}")
    finally:
        shutil.rmtree(work, ignore_errors=True)

if __name__ == "__main__":
    main()
