#!/usr/bin/python3
"""The enhancement chain in plain NumPy/SciPy: the yardstick of issue 17's end-to-end figure.

    tools/numpy_chain.py FILE --rpm R [--fs HZ] [--var NAME] [--windows N]
                         [--geometry BALLS,BALL_MM,PITCH_MM,CONTACT_DEG] [--json]

Cuts FILE (a MATLAB .mat: the longest numeric vector, or --var; or a one-column CSV/text) into
1-s windows and runs on each, with the same stages and settings as engine/dsp (features.h):
  AR      Levinson on the FFT autocorrelation, order 1..60 chosen by the residual's kurtosis
          (every 4th order, then +-3 around the best), residual by lfilter;
  EVA     lengths 8, 16, 32, 64 (each from the previous best, centred), <= 30 iterations:
          C = E[z^2 x x'] - E[z^2] R - 2 E[z x] E[z x]', C f = lambda R f by scipy.linalg.eigh,
          stops as eva.h describes;
  indices impulse and margin factors, Welch mean frequency, spectral skewness and kurtosis,
          RMS-frequency ratio;
  envelope the band of highest spectral kurtosis (whole band, halves ... sixteenths, half
          overlapping), its squared Hilbert envelope's spectrum, BPFO/BPFI/2xBSF over the local
          median (harmonics 1..3).
Prints the median and 90th-percentile seconds per window (one thread; NumPy's own BLAS).
Only the time is the product here: the C++ chain is the one whose numbers are tested.
"""
import argparse
import json
import sys
import time

import numpy as np
import scipy.io
import scipy.linalg
import scipy.signal

# Default --geometry: 6205-2RS, as in engine/core/bearing.cc's catalogue.
DEFAULT_GEOMETRY = "9,7.94,39.04,0"


def fault_frequencies(g, rpm):
    fr = rpm / 60.0
    ratio = g["ball_mm"] / g["pitch_mm"] * np.cos(np.radians(g["contact_deg"]))
    return dict(
        shaft=fr,
        bpfo=g["balls"] / 2 * fr * (1 - ratio),
        bpfi=g["balls"] / 2 * fr * (1 + ratio),
        bsf=g["pitch_mm"] / (2 * g["ball_mm"]) * fr * (1 - ratio * ratio),
    )


def kurtosis(x):
    d = x - x.mean()
    m2 = np.mean(d * d)
    return float(np.mean(d**4) / (m2 * m2)) if m2 > 0 else 0.0


def levinson(r, pmax):
    """Coefficients a[p] (a_0 = 1) of every order 1..pmax."""
    a = np.zeros(pmax + 1)
    a[0] = 1.0
    err = r[0]
    out = {}
    for p in range(1, pmax + 1):
        k = -(r[p] + np.dot(a[1:p], r[p - 1:0:-1])) / err
        a[1:p + 1] = a[1:p + 1] + k * a[p - 1::-1][:p]
        err *= 1 - k * k
        out[p] = a[:p + 1].copy()
    return out


def ar_residual(x, pmax=60, step=4):
    x = x - x.mean()
    n = len(x)
    nfft = 1 << int(np.ceil(np.log2(n + pmax + 1)))
    spec = np.fft.rfft(x, nfft)
    r = np.fft.irfft(spec * np.conj(spec), nfft)[:pmax + 1] / n
    coeffs = levinson(r, min(pmax, n // 8))
    scores = {}

    def score(p):
        if p not in scores:
            scores[p] = kurtosis(scipy.signal.lfilter(coeffs[p], [1.0], x)[p:])
        return scores[p]

    best = max(range(1, len(coeffs) + 1, step), key=score)
    best = max(range(max(1, best - step + 1), min(len(coeffs), best + step - 1) + 1), key=score)
    return scipy.signal.lfilter(coeffs[best], [1.0], x)[best:]


def eva(x, lengths=(8, 16, 32, 64), iterations=30, tol=1e-6, ktol=3e-3, gain=0.02):
    x = x - x.mean()
    lmax = lengths[-1]
    lags = np.lib.stride_tricks.sliding_window_view(x, lmax)[:, ::-1]  # row t: x(t), x(t-1)...
    m = lags.shape[0]
    best_k, best_f = -1.0, None
    for L in lengths:
        X = lags[:, :L]
        R = X.T @ X / m
        f = np.zeros(L)
        if best_f is None:
            f[L // 2] = 1.0
        else:
            s = (L - len(best_f)) // 2
            f[s:s + len(best_f)] = best_f
        k_best, f_best = -1.0, f
        for it in range(iterations):
            z = X @ f
            k = kurtosis(z)
            improvement = (k - k_best) / k
            if k > k_best:
                k_best, f_best = k, f
            if it >= 2 and improvement < ktol:
                break
            b = X.T @ z / m
            C = (X * (z * z)[:, None]).T @ X / m - np.mean(z * z) * R - 2 * np.outer(b, b)
            w, v = scipy.linalg.eigh(C, R)
            g = v[:, np.argmax(np.abs(w))]
            g = g / np.linalg.norm(g)
            if g[np.argmax(np.abs(g))] < 0:
                g = -g
            change = 1 - abs(g @ f) / np.linalg.norm(f)
            f = g
            if change < tol:
                break
        if best_f is not None and k_best <= best_k * (1 + gain):
            break
        best_k, best_f = k_best, f_best
    return lags[:, :len(best_f)] @ best_f


def indices(y, fs):
    a = np.abs(y)
    freq, p = scipy.signal.welch(y, fs, nperseg=1024)
    amp = np.sqrt(p)
    centroid = np.sum(freq * amp) / np.sum(amp)
    d = amp - amp.mean()
    return dict(
        impulse=a.max() / a.mean(),
        margin=a.max() / np.mean(np.sqrt(a))**2,
        mean_frequency=centroid / (fs / 2),
        spectral_skewness=np.mean(d**3) / np.mean(d**2)**1.5,
        spectral_kurtosis=np.mean(d**4) / np.mean(d**2)**2,
        rms_ratio=np.sqrt(np.sum(freq**2 * amp) / np.sum(amp)) / centroid,
    )


def envelope(y, fs, ff):
    n = len(y)
    nfft = 1 << int(np.ceil(np.log2(n)))
    X = np.fft.rfft(y, nfft)
    half = nfft // 2
    best, band = -np.inf, (1, half)
    for div in (1, 2, 4, 8, 16):
        width = half // div
        for lo in range(0, half - width + 1, max(width // 2, 1)):
            c = np.fft.ifft(X[max(lo, 1):lo + width])
            p = np.abs(c)**2
            sk = np.mean(p * p) / np.mean(p)**2 - 2
            if sk > best:
                best, band = sk, (max(lo, 1), lo + width)
    full = np.zeros(nfft, complex)
    full[band[0]:band[1]] = 2 * X[band[0]:band[1]]
    env = np.abs(np.fft.ifft(full)[:n])**2
    spectrum = np.abs(np.fft.rfft(env - env.mean(), nfft)) / n
    df = fs / nfft

    def line(f0):
        s = 0.0
        for h in (1, 2, 3):
            k = int(round(h * f0 / df))
            lo, hi = max(k - int(round(10 / df)), 1), k + int(round(10 / df)) + 1
            s += spectrum[max(k - 2, 1):k + 3].max() / np.median(spectrum[lo:hi]) / h
        return s

    return dict(bpfo=line(ff["bpfo"]), bpfi=line(ff["bpfi"]), bsf2=line(2 * ff["bsf"]))


def read(path, var, fs):
    if path.endswith(".mat"):
        mat = scipy.io.loadmat(path)
        if var:
            return np.asarray(mat[var], float).ravel()
        vectors = [np.asarray(v, float).ravel() for k, v in mat.items()
                   if not k.startswith("__") and isinstance(v, np.ndarray) and v.dtype.kind in "fi"]
        return max(vectors, key=len)
    return np.loadtxt(path, comments="#", delimiter=",", ndmin=1).ravel()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("file")
    ap.add_argument("--rpm", type=float, required=True, help="shaft speed, rpm")
    ap.add_argument("--fs", type=float, default=12000.0, help="sample rate, Hz (default 12000)")
    ap.add_argument("--var", help="the .mat variable (default: the longest numeric vector)")
    ap.add_argument("--windows", type=int, default=0, help="at most this many windows (0: all)")
    ap.add_argument("--geometry", default=DEFAULT_GEOMETRY,
                    help="balls, ball diameter mm, pitch diameter mm, contact angle deg "
                         f"(default {DEFAULT_GEOMETRY}: 6205-2RS)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    x = read(args.file, args.var, args.fs)
    fs = args.fs
    try:
        balls, ball_mm, pitch_mm, contact_deg = (float(v) for v in args.geometry.split(","))
    except ValueError:
        sys.exit(f"--geometry {args.geometry}: want BALLS,BALL_MM,PITCH_MM,CONTACT_DEG")
    ff = fault_frequencies(dict(balls=balls, ball_mm=ball_mm, pitch_mm=pitch_mm,
                                contact_deg=contact_deg), args.rpm)
    n = int(fs)
    count = len(x) // n if args.windows <= 0 else min(args.windows, len(x) // n)
    if count == 0:
        sys.exit(f"{args.file}: shorter than one 1-s window")
    seconds = []
    for w in range(count):
        t0 = time.process_time()
        y = eva(ar_residual(x[w * n:(w + 1) * n]))
        indices(y, fs)
        envelope(y, fs, ff)
        seconds.append(time.process_time() - t0)
    med, p90 = float(np.median(seconds)), float(np.percentile(seconds, 90))
    if args.json:
        print(json.dumps(dict(file=args.file, windows=count, median_s=med, p90_s=p90)))
    else:
        print(f"{args.file}: {count} windows, CPU per window median {med:.3f} s, p90 {p90:.3f} s")


if __name__ == "__main__":
    main()
