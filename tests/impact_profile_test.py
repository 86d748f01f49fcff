#!/usr/bin/python3
"""tools/impact_profile.py measures what a synthetic impact train was made with.

A 12 kHz record of 4 s: at every BPFI period of the 6205 at 1797 rpm an impact rings at 3.5 kHz
with an envelope decaying as exp(-t / 0.6 ms); its amplitude follows the shaft angle as
1 + 0.5 cos(2 pi f_r t) (a load zone of known depth); Gaussian background 0.01 RMS. The tool
must give back the decay (to two samples), the load zone's depth (max/min of the fold, 3) and
the spread of the impacts (p90/p10 of 1 + 0.5 cos over uniform phases: 1.476 / 0.524 = 2.82), and a train without modulation
(outer) must show none. Usage: impact_profile_test.py REPO_ROOT
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

FS = 12000.0
RPM = 1797.0
TAU_S = 0.6e-3


def synthetic(fault_hz, modulation, seconds=4.0, seed=3):
    rng = np.random.default_rng(seed)
    n = int(seconds * FS)
    t = np.arange(n) / FS
    x = 0.01 * rng.standard_normal(n)
    fr = RPM / 60
    k = 0
    while k / fault_hz < seconds - 0.01:
        t0 = k / fault_hz
        amp = 1 + modulation * math.cos(2 * math.pi * fr * t0)
        i0 = int(math.ceil(t0 * FS))
        seg = t[i0:i0 + int(10 * TAU_S * FS)] - t0
        x[i0:i0 + len(seg)] += amp * np.exp(-seg / TAU_S) * np.sin(2 * math.pi * 3500 * seg)
        k += 1
    return x


def run_tool(root, x, location):
    with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
        f.write("time_s,acceleration_g\n")
        for i, v in enumerate(x):
            f.write(f"{i / FS:.6f},{v:.6e}\n")
        path = f.name
    try:
        out = subprocess.run([sys.executable, os.path.join(root, "tools", "impact_profile.py"),
                              path, "--location", location, "--rpm", str(RPM), "--json"],
                             check=True, capture_output=True, text=True).stdout
    finally:
        os.remove(path)
    return json.loads(out)


def main():
    root = sys.argv[1]
    failures = []

    def check(what, ok):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    g = 7.94 / 39.04
    bpfi = 4.5 * RPM / 60 * (1 + g)
    bpfo = 4.5 * RPM / 60 * (1 - g)
    inner = run_tool(root, synthetic(bpfi, 0.5), "inner")
    prof = inner["profile"]
    depth = max(prof) / min(prof)
    check(f"decay {inner['decay_ms']:.3f} ms within 2 samples of {1e3 * TAU_S} ms",
          abs(inner["decay_ms"] - 1e3 * TAU_S) <= 2e3 / FS)
    # 8 bins of 45 degrees: the extreme bins' medians are 1 +- 0.5 cos(~11 to 22 degrees).
    check(f"load-zone depth {depth:.2f} within 15 % of 2.8", abs(depth / 2.8 - 1) <= 0.15)
    check(f"p90/p10 {inner['p90_over_p10']:.2f} within 10 % of 2.82",
          abs(inner["p90_over_p10"] / 2.82 - 1) <= 0.10)
    check(f"carrier {inner['carrier_hz']:.3f} Hz within 0.2 % of the shaft rate",
          abs(inner["carrier_hz"] / (RPM / 60) - 1) <= 2e-3)
    outer = run_tool(root, synthetic(bpfo, 0.0), "outer")
    check(f"unmodulated train: p90/p10 {outer['p90_over_p10']:.2f} below 1.15",
          outer["p90_over_p10"] < 1.15)
    check(f"impacts stand out: peak/bg {outer['peak_over_background']:.1f} above 10",
          outer["peak_over_background"] > 10)
    check("an outer pit has no fold", "profile" not in outer)
    if failures:
        sys.exit(1)


if __name__ == "__main__":
    main()
