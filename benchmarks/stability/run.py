#!/usr/bin/python3
"""Stability map (issue 13): which settings of the scheme stay stable and
accurate, which drift, and which blow up, on the quick β = 0 taper
(config/taper_sand_quick.ini, Δ = 2.5 mm) pushed --shortening (3 cm).

Swept, one axis at a time around the defaults, and CFL against each of the
others (kernel, h/Δ, AV, artificial stress): [time] cfl, [sph] av_alpha =
av_beta, artificial_stress, [kernel] type and h_over_spacing.

Each run is classed:
  blow-up  the run stopped with exit 1 and the blow-up check's reason
           (step, particle, cause) - never a result;
  drift    it finished, but the slope α at the end differs from the
           reference run (the defaults: CFL 0.2, AV 1, Wendland C2,
           h/Δ 1.3) by more than --tol-alpha degrees, or its v_rms/V by
           more than 25 %;
  stable   otherwise.
Writes stability.csv and stability.png (one panel per swept pair) into
--out, and prints the largest CFL that stays stable for each setting.

  benchmarks/stability/run.py --exe build/src/sandsph --jobs 2 --out benchmarks/stability/results
"""
import argparse
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
sys.path.insert(0, os.path.join(ROOT, "tests"))
import isolated  # noqa: E402  a private Open MPI session directory per start
from sandsph.analysis.analyze_run import analyze  # noqa: E402

CFLS = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0]
VARIANTS = [  # (label, --set list)
    ("defaults", []),
    ("cubic spline", ["kernel.type=cubic_spline"]),
    ("h/dx 1.5", ["kernel.h_over_spacing=1.5"]),
    ("h/dx 1.1", ["kernel.h_over_spacing=1.1"]),
    ("AV 0.5", ["sph.av_alpha=0.5", "sph.av_beta=0.5"]),
    ("AV 0.1", ["sph.av_alpha=0.1", "sph.av_beta=0.1"]),
    ("AV 2", ["sph.av_alpha=2", "sph.av_beta=2"]),
    ("artificial stress", ["sph.artificial_stress=true"]),
]


def one(exe, scene, label, cfl, sets, shortening):
    out = tempfile.mkdtemp(prefix="sandsph-stab-")
    cmd = [exe, "run", scene, "--output", out, "--force", "--quiet",
           "--set", "run.shortening=%g" % shortening, "--set", "time.cfl=%g" % cfl,
           "--set", "output.snapshot_shortening=%g" % shortening]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
    t0 = time.time()
    r = isolated.run(cmd, env=env, capture_output=True, text=True)
    wall = time.time() - t0
    row = dict(variant=label, cfl=cfl, exit=r.returncode, wall_s=round(wall, 1), alpha="",
               vrms_ratio="", reason="", qs_warning=int("quasi-static regime" in r.stderr),
               max_kinetic_ratio="", max_inertial="")
    if r.returncode != 0:
        m = re.search(r"sandsph: error: (.*)", r.stderr)
        row["reason"] = (m.group(1) if m else (r.stderr.strip().splitlines() or ["?"])[-1])[:300]
        shutil.rmtree(out, ignore_errors=True)
        return row
    analyze(out, quiet=True)
    last = [x for x in csv.DictReader(open(os.path.join(out, "analysis.csv"))) if x["stage"] == "1"]
    if last:
        row["alpha"] = round(float(last[-1]["alpha"]), 2)
    ser = list(csv.DictReader(open(os.path.join(out, "series.csv"))))
    push = [x for x in ser if x["stage"] == "1" and float(x["shortening"]) > 0.005]
    if push and "kinetic_ratio" in push[0]:
        row["max_kinetic_ratio"] = round(max(float(x["kinetic_ratio"]) for x in push), 4)
        row["max_inertial"] = round(max(float(x["inertial"]) for x in push), 5)
    if push:
        v = sorted(float(x["v_rms"]) for x in push)[len(push) // 2]
        row["vrms_ratio"] = round(v / 0.02, 3)
    shutil.rmtree(out, ignore_errors=True)
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "src", "sandsph"))
    ap.add_argument("--scene", default=os.path.join(ROOT, "config", "taper_sand_quick.ini"))
    ap.add_argument("--shortening", type=float, default=0.03)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--tol-alpha", type=float, default=1.0)
    ap.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "stability", "results"))
    ap.add_argument("--replot", action="store_true", help="redraw the PNG from the CSV in --out")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.replot:
        rows = list(csv.DictReader(open(os.path.join(a.out, "stability.csv"))))
        for r in rows:
            r["cfl"] = float(r["cfl"])
            r["alpha"] = float(r["alpha"]) if r["alpha"] else ""
            r["qs_warning"] = int(r.get("qs_warning") or 0)
        plot(rows, a)
        return
    tasks = [(label, cfl, sets) for label, sets in VARIANTS for cfl in CFLS]
    with ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(lambda t: one(a.exe, a.scene, t[0], t[1], t[2], a.shortening), tasks))
    ref = next(r for r in rows if r["variant"] == "defaults" and r["cfl"] == 0.2)
    for r in rows:
        if r["exit"] != 0:
            r["class"] = "blow-up"
        elif (r["alpha"] == "" or abs(r["alpha"] - ref["alpha"]) > a.tol_alpha
              or (r["vrms_ratio"] != "" and abs(r["vrms_ratio"] / ref["vrms_ratio"] - 1) > 0.25)):
            r["class"] = "drift"
        else:
            r["class"] = "stable"
    keys = ["variant", "cfl", "class", "exit", "alpha", "vrms_ratio", "qs_warning",
            "max_kinetic_ratio", "max_inertial", "wall_s", "reason"]
    with open(os.path.join(a.out, "stability.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r[k] for k in keys})
    print("reference (defaults, CFL 0.2): alpha %.2f deg, v_rms/V %.3f after %.0f cm"
          % (ref["alpha"], ref["vrms_ratio"], 100 * a.shortening))
    for label, _ in VARIANTS:
        rs = [r for r in rows if r["variant"] == label]
        line = " ".join("%g:%s" % (r["cfl"], r["class"][0].upper()) for r in rs)
        ok = [r["cfl"] for r in rs if r["class"] == "stable"]
        print("%-18s %s   largest stable CFL %s" % (label, line, max(ok) if ok else "none"))
    for r in rows:
        if r["class"] == "blow-up":
            print("  %s, CFL %g: %s" % (r["variant"], r["cfl"], r["reason"][:160]))
    drift = [r for r in rows if r["class"] == "drift"]
    stable = [r for r in rows if r["class"] == "stable"]
    print("quasi-static warning ([run] quasi_static_check = warn): %d of %d drifting runs, "
          "%d of %d stable runs" % (sum(r["qs_warning"] for r in drift), len(drift),
                                    sum(r["qs_warning"] for r in stable), len(stable)))
    plot(rows, a)


def plot(rows, a):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    colour = {"stable": "tab:green", "drift": "tab:orange", "blow-up": "tab:red"}
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for i, (label, _) in enumerate(VARIANTS):
        for r in rows:
            if r["variant"] != label:
                continue
            ax.scatter(r["cfl"], i, s=140, c=colour[r["class"]], marker="s")
            if r["alpha"] != "":
                ax.annotate("%.1f" % r["alpha"], (r["cfl"], i), fontsize=6, ha="center", va="center")
            if r.get("qs_warning"):
                ax.scatter(r["cfl"], i + 0.32, s=14, c="k", marker="x")
    ax.set_yticks(range(len(VARIANTS)))
    ax.set_yticklabels([v[0] for v in VARIANTS])
    ax.set_xlabel("CFL number ([time] cfl)")
    ax.set_title("Stability map, quick beta = 0 taper, 2.5 mm, %.0f cm: green stable, orange drift\n"
                 "(alpha off by > %g deg or v_rms/V by > 25 %%), red blow-up (stopped); "
                 "labels: alpha (deg); x: quasi-static warning" % (100 * a.shortening, a.tol_alpha),
                 fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "stability.png"), dpi=130)


if __name__ == "__main__":
    main()
