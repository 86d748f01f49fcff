#!/usr/bin/python3
"""Which change of the model moves the six indices towards the recordings' (docs/calibration.md,
"What sets the index gap").

For each variant of the healthy calibration it simulates 2-s records of the recordings' nine
faults (inner, outer at 6:00, ball; 0.1778, 0.3556, 0.5334 mm; 1797 rpm; --seeds seeds), reads
their features with `diagctl fidelity` (the chain the database rows go through) and prints, per
index, the median |ln(real/probe)| over the nine faults (real: the median of the fault's
recordings, probe: the median of its seeds), how many faults' spectral skewness differs in
sign, and the share of 0.5-5.5 kHz power the probes put in 2-4 kHz (the recordings: 76-98 %).
It also prints, per variant, a healthy probe's impulse factor beside the healthy recording's,
and, for the calibration as it is, each fault's raw kurtosis and crest factor (before the chain)
and impulse factor (after it), recordings beside probes.

Variants: the calibration as it is; the same with the AR background replaced by a
phase-randomised copy of the healthy record (its exact amplitude spectrum, tones kept, scaled to
the calibration's background RMS; `--noise-g` of the simulator set to ~0 and the copy added
here); and the same with the housing support stiffness replaced by each --support-n-m value.
Nothing is fitted: the probes are compared with the fault recordings, so this measures, it
chooses nothing.

    tools/index_gap_probe.py [--build build] [--db deploy/default.db]
        [--calibration deploy/calibration/normal-97-part1-v4.json]
        [--manifest ../shared/data/cwru/MANIFEST.tsv] [--support-n-m 1.2e8,5e8] [--seeds 2]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import scipy.io
from scipy.io import wavfile
from scipy.signal import resample_poly, welch

INDICES = ["impulse_factor", "margin_factor", "mean_frequency", "spectral_skewness",
           "spectral_kurtosis", "rms_ratio"]
RATE_HZ = 12000
DURATION_S = 2
RPM = 1797


def read_manifest(path):
    """The manifest's rows as dicts, each with "path": its file's absolute path."""
    with open(path) as f:
        lines = [line.rstrip("\n").split("\t") for line in f if line.strip()]
    header = lines[0]
    rows = [dict(zip(header, row)) for row in lines[1:]]
    for r in rows:
        r["path"] = os.path.abspath(os.path.join(os.path.dirname(path), r["file"]))
    return rows


def read_recording(row):
    """A manifest recording's drive-end signal and its rate, Hz."""
    x = scipy.io.loadmat(row["path"])[row["de_variable"]].ravel().astype(float)
    return x, float(row["sample_rate_hz"])


def healthy_record_12k(rows):
    """The manifest's healthy recording at 12 kHz, mean removed."""
    normal = next(r for r in rows if r["location"] == "normal")
    x, rate = read_recording(normal)
    if int(rate) % RATE_HZ:
        sys.exit(f"index_gap_probe: the healthy recording's rate {rate:g} Hz is not a multiple "
                 f"of {RATE_HZ} Hz")
    x = resample_poly(x, 1, int(rate) // RATE_HZ)
    return x - x.mean()


def phase_randomised(record, rms_g, n, seed):
    """n samples of a random-phase copy of `record` (its amplitude spectrum kept), at rms_g."""
    rng = np.random.default_rng(seed)
    spectrum = np.abs(np.fft.rfft(record))
    phase = rng.uniform(0, 2 * np.pi, len(spectrum))
    phase[0] = 0
    copy = np.fft.irfft(spectrum * np.exp(1j * phase), len(record))
    copy = np.resize(np.roll(copy, -int(rng.integers(len(record)))), n)
    return copy * rms_g / np.sqrt(np.mean(copy ** 2))


def share_2_4khz(path):
    rate, x = wavfile.read(path)
    f, p = welch(x.astype(float), rate, nperseg=1024)
    total = p[(f >= 500) & (f < 5500)].sum()
    return p[(f >= 2000) & (f < 4000)].sum() / total


def raw_statistics(x, rate_hz):
    """Median over the 1-s windows of the raw signal's kurtosis and crest factor."""
    n = int(rate_hz)
    windows = [x[i:i + n] - np.mean(x[i:i + n]) for i in range(0, len(x) - n + 1, n)]
    kurtosis = [np.mean(w ** 4) / np.mean(w ** 2) ** 2 for w in windows]
    crest = [np.max(np.abs(w)) / np.sqrt(np.mean(w ** 2)) for w in windows]
    return np.median(kurtosis), np.median(crest)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--db", default="deploy/default.db")
    ap.add_argument("--calibration", default="deploy/calibration/normal-97-part1-v4.json")
    ap.add_argument("--manifest", default="../shared/data/cwru/MANIFEST.tsv")
    ap.add_argument("--support-n-m", default="1.2e8,5e8",
                    help="housing support stiffnesses to try, N/m, comma-separated")
    ap.add_argument("--seeds", type=int, default=2)
    args = ap.parse_args()
    diagctl = os.path.join(args.build, "client/diagctl")
    rows = read_manifest(args.manifest)
    faults = sorted({(r["location"], r["diameter_mm"], r["depth_mm"]) for r in rows
                     if r["location"] != "normal"})
    with open(args.calibration) as f:
        base = json.load(f)
    work = tempfile.mkdtemp(prefix="index-gap-probe-")

    variants = {"calibration": (args.calibration, False),
                "phase-randomised background": (args.calibration, True)}
    for k in args.support_n_m.split(","):
        cal = json.loads(json.dumps(base))
        cal["simulator"]["support_radial_stiffness_n_m"] = float(k)
        cal["simulator"]["support_tangential_stiffness_n_m"] = float(k)
        path = os.path.join(work, f"support-{k}.json")
        with open(path, "w") as f:
            json.dump(cal, f)
        variants[f"support {float(k):.3g} N/m"] = (path, False)

    healthy = healthy_record_12k(rows)

    def simulate(v, fault_index, defect, seed):
        """One probe record of variant v (defect LOC:WIDTH:DEPTH, or None: healthy); its name."""
        cal, surrogate = variants[v]
        name = f"v{list(variants).index(v)}-f{fault_index}-s{seed}.wav"
        path = os.path.join(work, name)
        cmd = [diagctl, "simulate", "--rpm", str(RPM), "--duration", str(DURATION_S),
               "--fs", str(RATE_HZ), "--calibration", cal, "--seed", str(seed), "--out", path]
        if defect:
            cmd += ["--defect", defect]
        if surrogate:
            cmd += ["--noise-g", "1e-12"]
        subprocess.run(cmd, check=True, capture_output=True)
        if surrogate:
            _, x = wavfile.read(path)
            x = x.astype(float) + phase_randomised(
                healthy, base["noise_g_rms"], len(x), 1000 * fault_index + seed)
            wavfile.write(path, RATE_HZ, x.astype(np.float32))
        return name

    manifest = os.path.join(work, "MANIFEST.tsv")
    probes = {}  # (variant, fault) -> [file names]; fault ("normal", "0") for the healthy probe
    with open(manifest, "w") as out:
        out.write("file\tlocation\tdiameter_mm\tdepth_mm\trpm\tsample_rate_hz\n")
        for r in rows:  # the recordings themselves, by absolute path
            out.write(f"{r['path']}\t{r['location']}\t{r['diameter_mm']}"
                      f"\t{r['depth_mm']}\t{r['rpm']}\t{r['sample_rate_hz']}\n")
        for v in variants:
            for fi, (loc, width, depth) in enumerate(faults):
                for seed in range(1, args.seeds + 1):
                    name = simulate(v, fi, f"{loc}:{width}:{depth}", seed)
                    probes.setdefault((v, (loc, width)), []).append(name)
                    out.write(f"{name}\t{loc}\t{width}\t{depth}\t{RPM}\t{RATE_HZ}\n")
            for seed in range(1, args.seeds + 1):
                name = simulate(v, len(faults), None, seed)
                probes.setdefault((v, ("normal", "0")), []).append(name)
                out.write(f"{name}\tnormal\t0\t0\t{RPM}\t{RATE_HZ}\n")

    # Not check=True: fidelity also reports on the simulated band shares, which it cannot
    # simulate for the probes' healthy rows; every recording's features are printed anyway.
    result = subprocess.run([diagctl, "fidelity", manifest, "--db", args.db, "--json"],
                            capture_output=True, text=True)
    features = {}
    for line in result.stdout.splitlines():
        rec = json.loads(line)
        if rec.get("type") == "recording":
            features[os.path.basename(rec["file"])] = rec
    real = {}
    for r in rows:
        if r["location"] != "normal":
            real.setdefault((r["location"], r["diameter_mm"]), []).append(
                features[os.path.basename(r["file"])])
    healthy_real = features[next(os.path.basename(r["file"]) for r in rows
                                 if r["location"] == "normal")]

    real_shares = [r["band_share_real_2000_3000"] + r["band_share_real_3000_4000"]
                   for recs in real.values() for r in recs]
    print(f"median |ln(real/probe)| over the {len(real)} faults; skew: faults whose spectral "
          f"skewness differs in sign; 2-4 kHz: the probes' share of 0.5-5.5 kHz power "
          f"(recordings {min(real_shares):.0%}-{max(real_shares):.0%}); healthy: a healthy "
          f"probe's impulse factor (the healthy recording's {healthy_real['impulse_factor_real']:.2f})")
    print(f"{'variant':32s}" + "".join(f"{n[:10]:>11s}" for n in INDICES)
          + "  skew sign   2-4 kHz  healthy")
    for v in variants:
        gaps = {n: [] for n in INDICES}
        sign_differs = 0
        shares = []
        for fault, recs in real.items():
            names = probes[(v, fault)]
            for n in INDICES:
                r = np.median([rec[f"{n}_real"] for rec in recs])
                p = np.median([features[name][f"{n}_real"] for name in names])
                if n == "spectral_skewness" and r * p <= 0:
                    sign_differs += 1
                    gaps[n].append(np.inf)
                else:
                    gaps[n].append(abs(np.log(r / p)))
            shares += [share_2_4khz(os.path.join(work, name)) for name in names]
        healthy_probe = np.median([features[name]["impulse_factor_real"]
                                   for name in probes[(v, ("normal", "0"))]])
        print(f"{v:32s}" + "".join(f"{np.median(gaps[n]):11.3f}" for n in INDICES)
              + f"  {sign_differs:4d} of {len(real)}  {np.median(shares):7.0%}"
              + f"  {healthy_probe:7.2f}")

    # Before and after the chain, for the calibration as it is: the raw signals alike, the
    # enhanced ones not.
    print("\ncalibration as it is, recordings / probes (medians over 1-s windows, then over the "
          "fault's recordings or seeds)")
    print(f"{'fault':14s} {'raw kurtosis':>17s} {'raw crest factor':>17s} {'impulse factor':>17s}")
    for (loc, width), recs in sorted(real.items()):
        names = probes[(list(variants)[0], (loc, width))]
        real_raw = [raw_statistics(*read_recording(r)) for r in rows
                    if (r["location"], r["diameter_mm"]) == (loc, width)]
        probe_raw = [raw_statistics(wavfile.read(os.path.join(work, n))[1].astype(float),
                                    RATE_HZ) for n in names]
        cells = []
        for k in range(2):
            cells.append(f"{np.median([s[k] for s in real_raw]):8.1f} /"
                         f"{np.median([s[k] for s in probe_raw]):6.1f}")
        cells.append(f"{np.median([r['impulse_factor_real'] for r in recs]):8.1f} /"
                     f"{np.median([features[n]['impulse_factor_real'] for n in names]):6.1f}")
        print(f"{loc + ' ' + width:14s} " + " ".join(f"{c:>17s}" for c in cells))
    print(f"(records and manifest in {work})")


if __name__ == "__main__":
    main()
