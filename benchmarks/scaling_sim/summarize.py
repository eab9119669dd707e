#!/usr/bin/env python3
"""The tables of run.sh from its per-run CSVs (DIR/raw/*.csv, step_bench).

    summarize.py DIR   ->  DIR/validation.csv, DIR/strong.csv, DIR/weak.csv

A run's s_per_step is the largest over its ranks (they end each step in one
Allreduce, so they agree to the barrier's cost); compute_* and halo_* are
the max and mean over ranks of the step's phase timers (halo includes the
wait in the step's Allreduce, so a rank that computes less waits more
there); imbalance = compute_max / compute_mean. rebuild_call_s is one
neighbour rebuild (migration, sort, lists; the slowest rank), which the
push does about every REBUILD_INTERVAL steps: s_per_step_amortized adds
rebuild_call_s / REBUILD_INTERVAL. Strong efficiency: t_1 / (N t_N); weak
efficiency, per particle since the 1-rank box holds proportionally more
wall particles: (t_1 / n_1) / (t_N / (n_N / N)) with n the particle count.
Every point is the least (by s_per_step) of its repeats (raw/NAME_kK.csv):
the least disturbed by the other jobs on this machine. Validation: for 1
and 2 ranks the least of the real and of the simulated repeats, and the
medians.
"""
import csv
import glob
import os
import re
import statistics
import sys

REBUILD_INTERVAL = 330  # docs/performance.md: 6 rebuilds in 2000 push steps (1.25 mm box)


def load(path):
    rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(path))]
    n = len(rows)
    comp = [r["compute"] for r in rows]
    halo = [r["halo"] for r in rows]
    return {
        "ranks": n,
        "particles": int(sum(r["particles"] for r in rows)),
        "s_per_step": max(r["s_per_step"] for r in rows),
        "cpu_s_per_step": max(r["cpu_s_per_step"] for r in rows),
        "compute_max": max(comp), "compute_mean": sum(comp) / n,
        "halo_max": max(halo), "halo_mean": sum(halo) / n,
        "rebuild_in_step": max(r["rebuild"] for r in rows),
        "rebuild_call_s": max(r["rebuild_call_s"] for r in rows),
        "setup_s": max(r["setup_s"] for r in rows),
        "columns": int(rows[0]["columns"]),
        "ranks_y": int(rows[0].get("ranks_y", 1)),
        "reduction_max": max(r.get("reduction", float("nan")) for r in rows),
        "imbalance": max(comp) / (sum(comp) / n),
    }


def least(paths):
    """The run of least s_per_step per point: {point name: run}."""
    best = {}
    for p in paths:
        name = re.sub(r"_k\d+\.csv$", "", os.path.basename(p))
        r = load(p)
        if name not in best or r["s_per_step"] < best[name]["s_per_step"]:
            best[name] = r
    return best


def write(path, rows, cols):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow([("%.6g" % r[c]) if isinstance(r[c], float) else r[c] for c in cols])
    print("wrote", path)


PHASES = ["compute_max", "compute_mean", "halo_max", "halo_mean", "imbalance", "rebuild_in_step",
          "rebuild_call_s", "s_per_step_amortized", "efficiency_amortized", "setup_s", "columns", "ranks_y", "reduction_max"]


def scaling(runs, weak):
    runs.sort(key=lambda r: r["ranks"])
    base = runs[0]
    for r in runs:
        r["s_per_step_amortized"] = r["s_per_step"] + r["rebuild_call_s"] / REBUILD_INTERVAL
        for key, eff in (("s_per_step", "efficiency"), ("s_per_step_amortized", "efficiency_amortized")):
            if weak:
                r[eff] = (base[key] / base["particles"]) / (r[key] / (r["particles"] / r["ranks"]))
            else:
                r[eff] = base[key] / (r["ranks"] * r[key])
    return runs


def main():
    d = sys.argv[1]
    raw = os.path.join(d, "raw")
    val = []
    for n in (1, 2):
        real = [load(p) for p in sorted(glob.glob(os.path.join(raw, "val_real_n%d_k*.csv" % n)))]
        sim = [load(p) for p in sorted(glob.glob(os.path.join(raw, "val_sim_n%d_k*.csv" % n)))]
        if not real or not sim:
            continue
        rs, ss = [r["s_per_step"] for r in real], [r["s_per_step"] for r in sim]
        val.append({"ranks": n, "real_s_per_step": min(rs), "simulated_s_per_step": min(ss),
                    "ratio": min(ss) / min(rs), "real_median": statistics.median(rs),
                    "simulated_median": statistics.median(ss),
                    "real_cpu_s_per_step": min(r["cpu_s_per_step"] for r in real),
                    "repeats": len(rs), "particles": real[0]["particles"]})
    write(os.path.join(d, "validation.csv"), val,
          ["ranks", "real_s_per_step", "simulated_s_per_step", "ratio", "real_median",
           "simulated_median", "real_cpu_s_per_step", "repeats", "particles"])
    strong = []
    spacings = sorted({re.match(r"strong_(.+)_n\d+_k\d+\.csv", os.path.basename(p)).group(1)
                       for p in glob.glob(os.path.join(raw, "strong_*_n*_k*.csv"))}, reverse=True)
    for sp in spacings:
        runs = list(least(glob.glob(os.path.join(raw, "strong_%s_n*_k*.csv" % sp))).values())
        for r in scaling(runs, weak=False):
            r["spacing"] = sp
            strong.append(r)
    write(os.path.join(d, "strong.csv"), strong,
          ["ranks", "particles", "s_per_step", "efficiency", "spacing"] + PHASES)
    weak = scaling(list(least(glob.glob(os.path.join(raw, "weak_n*_k*.csv"))).values()), weak=True)
    write(os.path.join(d, "weak.csv"), weak, ["ranks", "particles", "s_per_step", "efficiency"] + PHASES)


if __name__ == "__main__":
    main()
