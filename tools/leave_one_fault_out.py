#!/usr/bin/python3
"""Leave-one-fault-out validation of the reference-fault calibration (issue 12 item 5).

For every fault of a labelled manifest (one damaged bearing: LOCATION:WIDTH_MM[@CLOCK], every
recording of it at any load), fits `diagctl calibrate-faults --leave-out FAULT` on the other
faults, builds a database with that calibration (`bdxtool build-shard`, a coarse grid at the
left-out fault's speeds), serves it with diagd and evaluates the left-out fault's recordings
(`diagctl evaluate --mode both --json`). The same grid built with the healthy calibration alone
is evaluated on the same recordings as the baseline. Nothing is fitted on the fault that is
predicted. Prints one line per fold and the pooled figures; --json-out keeps everything.

  tools/leave_one_fault_out.py MANIFEST.tsv --base CAL.json [--work DIR] [--only FAULT ...]
"""
import argparse
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fault_key(row):
    key = "%s:%g" % (row["location"], float(row["diameter_mm"]))
    if row["location"] == "outer" and row.get("outer_position"):
        key += "@" + row["outer_position"]
    return key


def run(cmd, **kw):
    print("+ " + " ".join(cmd), file=sys.stderr, flush=True)
    return subprocess.run(cmd, check=True, **kw)


def build_db(args, calibration, rpms, out, version):
    if os.path.exists(out):
        return
    tmp = out + ".part"
    if os.path.exists(tmp):
        os.remove(tmp)
    run([args.bdxtool, "build-shard", "--out", tmp, "--force", "--threads", str(args.threads),
         "--bearing", args.bearing, "--widths", args.widths,
         "--rpm", ",".join("%g" % r for r in rpms), "--locations", "inner,outer,ball",
         "--depth-mm", str(args.depth_mm), "--duration", "1", "--fs", "12000",
         "--healthy-rows", "10", "--seed", "1", "--version", version,
         "--calibration", calibration], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.rename(tmp, out)


def evaluate(args, db, manifest, data_dir):
    """(evaluate --json report, fidelity per recording) of `manifest` against a served copy of
    `db` (diagd migrates the copy to the binaries' schema; fidelity reads it beside diagd)."""
    port_file = db + ".port"
    if os.path.exists(port_file):
        os.remove(port_file)
    served = db + ".served"
    shutil.copyfile(db, served)
    diagd = subprocess.Popen([args.diagd, "--listen", "127.0.0.1:0", "--db", served,
                              "--port-file", port_file, "--log-level", "warn",
                              "--threads", str(args.threads)])
    try:
        for _ in range(600):
            if os.path.exists(port_file) and open(port_file).read().strip():
                break
            if diagd.poll() is not None:
                raise RuntimeError("diagd exited")
            time.sleep(0.1)
        port = open(port_file).read().strip()
        out = run([args.diagctl, "--server", "127.0.0.1:" + port, "evaluate", manifest,
                   "--data-dir", data_dir, "--mode", "both", "--json"],
                  stdout=subprocess.PIPE, text=True).stdout
        return json.loads(out), fidelity(args, served, manifest, data_dir)
    finally:
        diagd.send_signal(signal.SIGTERM)
        diagd.wait(timeout=60)
        for f in (served, served + "-wal", served + "-shm", port_file):
            if os.path.exists(f):
                os.remove(f)


FIDELITY_INDICES = ("impulse_factor", "margin_factor", "mean_frequency", "spectral_skewness",
                    "spectral_kurtosis", "rms_ratio")


def fidelity(args, db, manifest, data_dir):
    """|ln(real/sim)| per index and recording of `manifest` against `db` (diagctl fidelity)."""
    out = run([args.diagctl, "fidelity", manifest, "--db", db, "--data-dir", data_dir,
               "--neighbours", "5", "--json"], stdout=subprocess.PIPE, text=True).stdout
    recs = [json.loads(line) for line in out.splitlines() if line.strip()]
    return [dict({k: r.get(k + "_abs_log_ratio") for k in FIDELITY_INDICES},
                 band_overlap=r.get("band_overlap"))
            for r in recs if r.get("type") == "recording"]


def median(values):
    v = sorted(x for x in values if x is not None)
    if not v:
        return float("nan")
    m = len(v) // 2
    return v[m] if len(v) % 2 else 0.5 * (v[m - 1] + v[m])


def figures(report, location):
    """Window figures of one class from an evaluate --json report, per mode."""
    out = {}
    for mode, rep in report.items():
        c = rep["classes"][location]
        out[mode] = {k: c.get(k) for k in ("windows", "windows_correct",
                                             "window_location_accuracy", "range_code_accuracy",
                                             "width_interval_coverage", "mean_width_error_mm",
                                             "file_range_code_accuracy")}
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("manifest")
    p.add_argument("--base", required=True, help="healthy calibration JSON")
    p.add_argument("--work", default=os.path.join(ROOT, "build", "lofo"))
    p.add_argument("--data-dir", default=None)
    p.add_argument("--only", action="append", default=[], help="run these folds only")
    p.add_argument("--bearing", default="6205-2RS")
    p.add_argument("--depth-mm", type=float, default=None,
                   help="defect depth of the grid [the manifest's]")
    p.add_argument("--widths", default="0.01:2:0.02")
    p.add_argument("--seeds", default="1")
    p.add_argument("--global-evaluations", default="40")
    p.add_argument("--local-evaluations", default="40")
    p.add_argument("--support-range", default="1",
                   help="calibrate-faults --support-range (1: keep the healthy fit's support)")
    p.add_argument("--max-background-gain", default="1",
                   help="calibrate-faults --max-background-gain (1: keep the healthy background)")
    p.add_argument("--max-preload-n", default="0",
                   help="calibrate-faults --max-preload-n (0: keep the base's axial preload)")
    p.add_argument("--threads", type=int, default=os.cpu_count() or 2)
    p.add_argument("--diagctl", default=os.path.join(ROOT, "build", "client", "diagctl"))
    p.add_argument("--diagd", default=os.path.join(ROOT, "build", "server", "diagd"))
    p.add_argument("--bdxtool", default=os.path.join(ROOT, "build", "offline", "bdxtool"))
    p.add_argument("--json-out", default=None)
    args = p.parse_args()
    data_dir = args.data_dir or os.path.dirname(os.path.abspath(args.manifest))
    os.makedirs(args.work, exist_ok=True)
    with open(args.manifest) as f:
        header = f.readline()
        f.seek(0)
        rows = list(csv.DictReader(f, delimiter="\t"))
    faults = {}
    for r in rows:
        if r["location"] != "normal":
            faults.setdefault(fault_key(r), []).append(r)
    if args.depth_mm is None:
        args.depth_mm = float(next(iter(faults.values()))[0]["depth_mm"])
    folds = []
    for key in sorted(faults):
        if args.only and key not in args.only:
            continue
        safe = key.replace(":", "_").replace("@", "_at_")
        fold_manifest = os.path.join(args.work, safe + ".tsv")
        with open(fold_manifest, "w") as f:
            f.write(header)
            w = csv.DictWriter(f, fieldnames=header.rstrip("\n").split("\t"), delimiter="\t",
                               lineterminator="\n")
            for r in faults[key]:
                w.writerow(r)
        rpms = sorted({round(float(r["rpm"])) for r in faults[key]}, reverse=True)
        cal = os.path.join(args.work, safe + ".json")
        if not os.path.exists(cal):
            t0 = time.time()
            summary = run([args.diagctl, "calibrate-faults", args.manifest, "--base", args.base,
                           "--leave-out", key, "--data-dir", data_dir, "--seeds", args.seeds,
                           "--global-evaluations", args.global_evaluations,
                           "--local-evaluations", args.local_evaluations,
                           "--support-range", args.support_range,
                           "--max-background-gain", args.max_background_gain,
                           "--max-preload-n", args.max_preload_n,
                           "--threads", str(args.threads), "--quiet", "--json",
                           "--out", cal], stdout=subprocess.PIPE, text=True).stdout
            with open(cal + ".summary", "w") as f:
                f.write(summary)
            print("fit without %s: %.0f s" % (key, time.time() - t0), file=sys.stderr)
        summary = json.load(open(cal + ".summary"))
        rpm_tag = "-".join("%g" % r for r in rpms)
        base_db = os.path.join(args.work, "base-%s.db" % rpm_tag)
        build_db(args, args.base, rpms, base_db, "lofo-base-" + rpm_tag)
        fold_db = os.path.join(args.work, safe + ".db")
        build_db(args, cal, rpms, fold_db, "lofo-" + safe)
        loc = faults[key][0]["location"]
        base_report, base_fidelity = evaluate(args, base_db, fold_manifest, data_dir)
        fold_report, fold_fidelity = evaluate(args, fold_db, fold_manifest, data_dir)
        fold = {"fault": key, "recordings": [r["file"] for r in faults[key]],
                "fitted": summary["fitted"], "objective_start": summary["objective_start"],
                "objective": summary["objective"],
                "healthy_only": figures(base_report, loc),
                "fault_fitted": figures(fold_report, loc),
                "fidelity_healthy_only": base_fidelity,
                "fidelity_fault_fitted": fold_fidelity}
        folds.append(fold)
        for which in ("healthy_only", "fault_fitted"):
            for mode, fig in fold[which].items():
                print("%-18s %-13s %-17s location %5.1f %%  code %5.1f %%  interval %5.1f %%  "
                      "width err %.2f mm" % (
                          key, which, mode, 100 * (fig["window_location_accuracy"] or 0),
                          100 * (fig["range_code_accuracy"] or 0),
                          100 * (fig["width_interval_coverage"] or 0),
                          fig["mean_width_error_mm"] or 0), flush=True)
    # Pooled over folds: window counts weighted.
    print("\npooled over %d folds (windows):" % len(folds))
    pooled = {}
    for which in ("healthy_only", "fault_fitted"):
        for mode in ("indices", "indices+envelope"):
            win = cor = cw = cc = ih = 0
            for fold in folds:
                fig = fold[which][mode]
                n = fig["windows"] or 0
                win += n
                cor += fig["windows_correct"] or 0
                located = fig["windows_correct"] or 0
                cw += located
                cc += (fig["range_code_accuracy"] or 0) * located
                ih += (fig["width_interval_coverage"] or 0) * located
            pooled[which + " " + mode] = {"windows": win, "location": cor / max(win, 1),
                                          "code": cc / max(cw, 1), "interval": ih / max(cw, 1)}
            print("  %-13s %-17s location %5.1f %%  code %5.1f %%  interval %5.1f %%" % (
                which, mode, 100 * cor / max(win, 1), 100 * cc / max(cw, 1),
                100 * ih / max(cw, 1)))
    # The model gap on recordings the fit never saw: median over every left-out recording.
    print("\nmedian |ln(real/sim)| per index over the left-out recordings (target <= ln 1.5 = 0.41):")
    keys = FIDELITY_INDICES + ("band_overlap",)
    short = ("impulse", "margin", "meanfreq", "skew", "kurt", "rmsratio", "bands")
    print("  %-13s %s" % ("", " ".join("%9s" % k for k in short)))
    for which in ("fidelity_healthy_only", "fidelity_fault_fitted"):
        recs = [r for fold in folds for r in fold[which]]
        pooled[which] = {k: median([r.get(k) for r in recs]) for k in keys}
        print("  %-13s %s" % (which[9:], " ".join("%9.2f" % pooled[which][k] for k in keys)))
    print("  (bands: the median overlap of the recordings' power by band with the rows'; "
          "1 = alike)")
    if args.json_out:
        with open(args.json_out, "w") as f:
            json.dump({"folds": folds, "pooled": pooled}, f, indent=1)


if __name__ == "__main__":
    main()
