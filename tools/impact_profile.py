#!/usr/bin/python3
"""How a recording's defect impacts look in time: the waveform-level side of issue 12's model gap.

    tools/impact_profile.py FILE... --location inner|outer|ball [--rpm R] [--fs HZ] [--var NAME]
                            [--band LO,HI] [--seconds S] [--geometry B,D_MM,PITCH_MM,DEG] [--json]

FILE is a CWRU-style .mat (the *_DE_time vector, or --var; rpm from its *RPM variable unless
--rpm) or a CSV whose last column is the signal (e.g. `diagctl simulate --out x.csv`, header
allowed). The indices of the database (impulse factor, kurtosis, ...) say THAT the simulated and
recorded signals differ; these figures say HOW, so that a model change can be aimed and checked:

  peak/bg     median over the fault periods of the largest envelope value in the period, over
              the median envelope (the impacts' height above what lies between them);
  p90/p10     spread of those per-period peaks (1 for a train of equal impacts; a defect that
              strikes hard only in a narrow load zone gives a large spread);
  profile     per-period peaks folded over the revolution that carries the defect through the
              load zone (inner: the shaft, ball: the cage; outer pits do not move: none), 8 bins,
              the median of each over the median envelope, rotated so that the largest is 5th:
              the load zone as the signal shows it;
  decay ms    time for the median impact envelope (impacts above 4x the median envelope,
              aligned on their peaks) to fall to 1/e of its peak: the transfer path's damping.

Band-pass LO-HI Hz (default 2000 to min(5500, 0.45 fs)), 4th-order Butterworth forward and
backward, Hilbert envelope; the fault period is 1/BPFI, 1/BPFO or 1/(2 BSF). The carrier
rate of the fold is refined within +-1 % of the nominal one (the rate at which the per-period
peaks line up best in phase), since a speed error of 0.5 % smears 8 s of shaft phase over a
revolution.
"""
import argparse
import json
import os
import sys

import numpy as np
import scipy.io
import scipy.signal

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from numpy_chain import DEFAULT_GEOMETRY, fault_frequencies  # noqa: E402

PROFILE_BINS = 8


def read(path, var):
    """(signal, rpm or None)."""
    if path.endswith(".mat"):
        mat = scipy.io.loadmat(path)
        names = [k for k in mat if not k.startswith("__")]
        if var is None:
            de = [k for k in names if k.endswith("_DE_time")]
            if not de:
                sys.exit(f"{path}: no *_DE_time variable; name one with --var")
            var = de[0]
        rpm = [float(np.ravel(mat[k])[0]) for k in names if k.endswith("RPM")]
        return np.asarray(mat[var], float).ravel(), (rpm[0] if rpm else None)
    rows = []
    with open(path) as f:
        for line in f:
            try:
                rows.append(float(line.strip().split(",")[-1]))
            except ValueError:
                continue  # a header line
    return np.asarray(rows), None


def per_period_peaks(env, period):
    """(peak value, sample index of the peak) of each whole period."""
    n = int(len(env) / period)
    peaks, where = np.empty(n), np.empty(n, int)
    for i in range(n):
        lo, hi = int(i * period), int((i + 1) * period)
        j = lo + int(np.argmax(env[lo:hi]))
        peaks[i], where[i] = env[j], j
    return peaks, where


def fold(peaks, where, fs, carrier_hz, bins=PROFILE_BINS):
    phase = (where / fs * carrier_hz) % 1.0
    out = np.full(bins, np.nan)
    for b in range(bins):
        sel = (phase >= b / bins) & (phase < (b + 1) / bins)
        if sel.any():
            out[b] = np.median(peaks[sel])
    return out


def refined_fold(peaks, where, fs, carrier_hz):
    """The fold at the carrier rate within +-1 % of the nominal one whose phases line the
    peaks up best: the largest first circular harmonic |sum (p - mean p) e^(2 pi i phase)|."""
    t = where / fs
    dev = peaks - peaks.mean()
    rates = carrier_hz * np.linspace(0.99, 1.01, 401)
    coherence = [abs(np.sum(dev * np.exp(2j * np.pi * t * f))) for f in rates]
    f = float(rates[int(np.argmax(coherence))])
    return fold(peaks, where, fs, f), f


def decay_ms(env, where, fs, floor):
    span = int(0.01 * fs)  # 10 ms after each peak
    segs = [env[j:j + span] / env[j] for j in where if env[j] > floor and j + span <= len(env)]
    if not segs:
        return float("nan"), 0
    r = np.median(np.array(segs), axis=0)
    below = np.nonzero(r < np.exp(-1))[0]
    return (1e3 * below[0] / fs if len(below) else float("inf")), len(segs)


def profile(x, fs, rpm, location, band, geometry):
    ff = fault_frequencies(geometry, rpm)
    ratio = geometry["ball_mm"] / geometry["pitch_mm"] * np.cos(np.radians(geometry["contact_deg"]))
    fault_hz = {"inner": ff["bpfi"], "outer": ff["bpfo"], "ball": 2 * ff["bsf"]}[location]
    carrier_hz = {"inner": ff["shaft"], "outer": None,
                  "ball": ff["shaft"] / 2 * (1 - ratio)}[location]
    sos = scipy.signal.butter(4, band, "bandpass", fs=fs, output="sos")
    env = np.abs(scipy.signal.hilbert(scipy.signal.sosfiltfilt(sos, x - x.mean())))
    background = float(np.median(env))
    peaks, where = per_period_peaks(env, fs / fault_hz)
    out = dict(periods=len(peaks), fault_hz=fault_hz,
               peak_over_background=float(np.median(peaks) / background),
               p90_over_p10=float(np.percentile(peaks, 90) / np.percentile(peaks, 10)))
    out["decay_ms"], out["impacts_in_decay"] = decay_ms(env, where, fs, 4 * background)
    if carrier_hz is not None:
        p, f = refined_fold(peaks, where, fs, carrier_hz)
        p = np.roll(p, PROFILE_BINS // 2 - int(np.nanargmax(p)))
        out["profile"] = [float(v / background) for v in p]
        out["carrier_hz"] = float(f)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--location", required=True, choices=("inner", "outer", "ball"))
    ap.add_argument("--rpm", type=float, help="shaft speed, rpm (default: the .mat file's)")
    ap.add_argument("--fs", type=float, default=12000.0, help="sample rate, Hz (default 12000)")
    ap.add_argument("--var", help="the .mat variable (default: *_DE_time)")
    ap.add_argument("--band", help="LO,HI Hz (default 2000 to min(5500, 0.45 fs))")
    ap.add_argument("--seconds", type=float, default=8.0, help="analyse the first S s (default 8)")
    ap.add_argument("--geometry", default=DEFAULT_GEOMETRY,
                    help="balls, ball diameter mm, pitch diameter mm, contact angle deg "
                         f"(default {DEFAULT_GEOMETRY}: 6205-2RS)")
    ap.add_argument("--json", action="store_true", help="one JSON object per file")
    args = ap.parse_args()
    try:
        balls, ball_mm, pitch_mm, contact_deg = (float(v) for v in args.geometry.split(","))
        band = ([float(v) for v in args.band.split(",")] if args.band
                else [2000.0, min(5500.0, 0.45 * args.fs)])
    except ValueError:
        sys.exit("--geometry wants BALLS,BALL_MM,PITCH_MM,CONTACT_DEG and --band LO,HI")
    if not 0 < band[0] < band[1] < args.fs / 2:
        sys.exit(f"--band {band[0]:g},{band[1]:g}: want 0 < LO < HI < fs/2")
    geometry = dict(balls=balls, ball_mm=ball_mm, pitch_mm=pitch_mm, contact_deg=contact_deg)
    for path in args.files:
        x, file_rpm = read(path, args.var)
        rpm = args.rpm or file_rpm
        if not rpm:
            sys.exit(f"{path}: no shaft speed in the file; give --rpm")
        x = x[:int(args.seconds * args.fs)]
        if len(x) < args.fs / 2:
            sys.exit(f"{path}: shorter than 0.5 s")
        r = profile(x, args.fs, rpm, args.location, band, geometry)
        if args.json:
            print(json.dumps(dict(file=path, rpm=rpm, **r)))
            continue
        text = (f"{os.path.basename(path)[:40]:40s} peak/bg {r['peak_over_background']:5.1f}  "
                f"p90/p10 {r['p90_over_p10']:5.1f}  decay {r['decay_ms']:4.2f} ms")
        if "profile" in r:
            text += "  profile " + " ".join(f"{v:4.1f}" for v in r["profile"])
        print(text)


if __name__ == "__main__":
    main()
