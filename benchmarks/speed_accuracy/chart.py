#!/usr/bin/python3
"""Speed against accuracy (issue 13): the cost of a run against its error
relative to the most expensive affordable run of the same scene, with the
Pareto front marked, for the beta = 0 taper, the S-point and the stable
wedge.

  taper       runs/accuracy/taper_b0_dx* and qs_taper_* (benchmarks/accuracy/
              study.sh taper_dx taper_dx_fine taper_changes taper_changes2
              taper_av2_cfl qs_auto): slope over 12-14 cm of shortening, by
              the 20-80 % fit and toe to crest; error = the larger of the two
              differences to the reference, the finest taper_b0_dx<D> run
              (0.625 mm since session 6; 0.83 mm before)
  spoint      runs/accuracy/qs_spoint_* (study.sh qs_auto spoint_dx): pro- and
              retro-wedge slopes over the last 2 cm (8-10 cm); error = the
              larger difference to the reference, the 1.25 mm run
  stable      benchmarks/accuracy_cost/results/accuracy_cost.csv, study
              'push': |mean v_rms / V - 1| of the 4 cm push (paper Fig. 4)

Cost is the work, particles x steps, from each run's timings.json, and the
seconds it takes at one measured rate (--rate, particle-steps/s: 1.25 x 10^7
on one core of this machine, docs/performance.md): the runs were made
under different loads, so their own wall times (kept in the CSV) do not
compare. The stable-wedge runs were timed in one run of accuracy_cost/run.py
and keep their own wall times.

  PYTHONPATH=python benchmarks/speed_accuracy/chart.py [--runs runs/accuracy]

Writes speed_accuracy.csv and speed_accuracy.png into --out
(default benchmarks/speed_accuracy/results) and prints the tables.
"""
import argparse
import configparser
import csv
import glob
import json
import math
import os

import numpy as np

from sandsph.analysis.wedges import toe_crest_slope

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TAPER_YTOP = 0.0425  # the layer's top in config/taper_sand_quick.ini


def resolved(run):
    cp = configparser.ConfigParser(inline_comment_prefixes=(";",), strict=False)
    cp.read(os.path.join(run, "config.ini"))
    return cp


def knobs(run):
    c = resolved(run)
    g = lambda s, k: c.get(s, k, fallback="")
    E = min(float(c.get(s, "young")) for s in c.sections() if s.startswith("material."))
    V = max(abs(float(c.get(s, "velocity").split()[0])) for s in c.sections()
            if s.startswith("wall.") and c.has_option(s, "velocity"))
    return {"spacing": float(g("particles", "spacing")), "h_over_dx": float(g("kernel", "h_over_spacing")),
            "E": E, "V": V, "cfl": float(g("time", "cfl")), "av": float(g("sph", "av_alpha")),
            "quasi_static": g("run", "quasi_static") or "off"}


def work(run):
    f = os.path.join(run, "timings.json")
    if not os.path.exists(f):
        return None
    t = json.load(open(f))
    return t["particles"], t["steps"], t["wall_s"]


def window(run, lo, hi):
    f = os.path.join(run, "analysis.csv")
    if not os.path.exists(f):
        return []
    return [r for r in csv.DictReader(open(f)) if lo - 1e-4 <= float(r["shortening"]) <= hi + 1e-4]


def thrusts(run):
    f = os.path.join(run, "summary.json")
    return len(json.load(open(f)).get("thrusts", [])) if os.path.exists(f) else -1


def vrms_ratio(run, V):
    f = os.path.join(run, "series.csv")
    a = np.genfromtxt(f, delimiter=",", names=True)
    m = (a["stage"] == 1) & (a["shortening"] > 0.005)
    return float(np.median(a["v_rms"][m]) / V) if m.any() and V > 0 else float("nan")


def taper_rows(runs):
    rows = []
    for d in sorted(glob.glob(os.path.join(runs, "taper_b0_dx*")) + glob.glob(os.path.join(runs, "qs_taper_*"))):
        name = os.path.basename(d)
        if ("long70" in name or "coulomb" in name or "nominal" in name or name.endswith("_c0")
                or "_g" in name):
            continue  # another scene or material, not a knob; _gN: qs_scatter's repeats
        w = work(d)
        win = window(d, 0.12, 0.14)
        k = knobs(d)
        if w is None or len(win) < 3:
            rows.append(dict(scene="taper", run=name, status="blew up or unfinished", **k))
            continue
        fit = float(np.mean([float(r["taper"]) for r in win]))
        tc = float(np.mean([toe_crest_slope(r, TAPER_YTOP) for r in win]))
        rows.append(dict(scene="taper", run=name, status="ok", particles=w[0], steps=w[1], wall_s=w[2],
                         a=fit, b=tc, thrusts=thrusts(d), vrms_over_V=vrms_ratio(d, k["V"]), **k))
    plain = [r for r in rows if r["status"] == "ok" and r["run"].startswith("taper_b0_dx")
             and r["run"][len("taper_b0_dx"):].replace(".", "", 1).isdigit()]
    ref = min(plain, key=lambda r: float(r["run"][len("taper_b0_dx"):]))["run"] if plain else None
    return rows, ref, ("fit 20-80 %", "toe-crest")


def spoint_rows(runs):
    rows = []
    for d in sorted(glob.glob(os.path.join(runs, "qs_spoint_*"))):
        name = os.path.basename(d)
        if "_g" in name:
            continue  # qs_scatter's repeats (benchmarks/accuracy/qs_scatter.py)
        w = work(d)
        win = [r for r in window(d, 0.08, 0.10) if r["alpha_p"] != "nan" and r["alpha_r"] != "nan"]
        k = knobs(d)
        if w is None or len(win) < 3:
            rows.append(dict(scene="spoint", run=name, status="blew up or unfinished", **k))
            continue
        rows.append(dict(scene="spoint", run=name, status="ok", particles=w[0], steps=w[1], wall_s=w[2],
                         a=float(np.mean([float(r["alpha_p"]) for r in win])),
                         b=float(np.mean([float(r["alpha_r"]) for r in win])),
                         thrusts=thrusts(d), vrms_over_V=vrms_ratio(d, k["V"]), **k))
    return rows, "qs_spoint_auto_dx0.00125", ("alpha_p", "alpha_r")


def errors(rows, ref, rate):
    refrow = next((r for r in rows if r["run"] == ref and r["status"] == "ok"), None)
    for r in rows:
        if r["status"] != "ok":
            continue
        r["work"] = r["particles"] * r["steps"]
        r["seconds_at_rate"] = r["work"] / rate
        if refrow is None:
            r["error"] = float("nan")
            continue
        r["error_a"] = abs(r["a"] - refrow["a"])
        r["error_b"] = abs(r["b"] - refrow["b"])
        r["error"] = max(r["error_a"], r["error_b"])
    return refrow


def pareto(rows):
    ok = sorted((r for r in rows if r["status"] == "ok" and not math.isnan(r["error"])),
                key=lambda r: (r["seconds_at_rate"], r["error"]))
    best = float("inf")
    for r in ok:
        r["pareto"] = r["error"] < best
        best = min(best, r["error"])
    return [r for r in ok if r["pareto"]]


def stable_rows():
    f = os.path.join(ROOT, "benchmarks", "accuracy_cost", "results", "accuracy_cost.csv")
    rows = []
    for r in csv.DictReader(open(f)):
        if r["study"] != "push":
            continue
        rows.append(dict(scene="stable_wedge", run=r["knob"], status="ok", particles=int(r["particles"]),
                         steps=int(r["steps"]), wall_s=float(r["wall_s"]), work=int(r["particles"]) * int(r["steps"]),
                         seconds_at_rate=float(r["wall_s"]), error=float(r["error"]), V=float(r["value"])))
    return rows


def label(r):
    n = r["run"].replace("taper_b0_", "").replace("qs_", "")
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", default=os.path.join(ROOT, "runs", "accuracy"))
    ap.add_argument("--rate", type=float, default=1.25e7)
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    panels = []
    allrows = []
    for rows, ref, names in (taper_rows(a.runs), spoint_rows(a.runs)):
        refrow = errors(rows, ref, a.rate)
        front = pareto(rows)
        panels.append((rows, ref, names, front))
        allrows += rows
        print("\n%s: reference %s (%s %.2f, %s %.2f deg)" % (
            rows[0]["scene"] if rows else "?", ref, names[0], refrow["a"] if refrow else float("nan"),
            names[1], refrow["b"] if refrow else float("nan")))
        print("| run | Δ mm | E MPa | V cm/s | CFL | AV | qs | work 10⁹ | s at rate | %s | %s | error ° | Pareto |" % names)
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in sorted(rows, key=lambda r: r.get("seconds_at_rate", 1e99)):
            if r["status"] != "ok":
                print("| %s | %.3g | %.3g | %.3g | %.2g | %.2g | %s | – | – | – | – | %s | |" % (
                    label(r), r["spacing"] * 1e3, r["E"] / 1e6, r["V"] * 100, r["cfl"], r["av"],
                    r["quasi_static"], r["status"]))
                continue
            print("| %s | %.3g | %.3g | %.3g | %.2g | %.2g | %s | %.2f | %.0f | %.1f | %.1f | %.1f | %s |" % (
                label(r), r["spacing"] * 1e3, r["E"] / 1e6, r["V"] * 100, r["cfl"], r["av"], r["quasi_static"],
                r["work"] / 1e9, r["seconds_at_rate"], r["a"], r["b"], r["error"],
                "yes" if r.get("pareto") else ""))
    st = stable_rows()
    front_st = pareto(st)
    allrows += st
    keys = ["scene", "run", "status", "spacing", "h_over_dx", "E", "V", "cfl", "av", "quasi_static",
            "particles", "steps", "work", "wall_s", "seconds_at_rate", "a", "b", "error_a", "error_b",
            "error", "pareto", "thrusts", "vrms_over_V"]
    with open(os.path.join(a.out, "speed_accuracy.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in allrows:
            w.writerow(r)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.2))
    titles = ("β = 0 taper, slope at 12–14 cm\nerror vs Δ = 0.625 mm", "S-point, α_p and α_r at 8–10 cm\nerror vs Δ = 1.25 mm (auto)",
              "stable wedge, 4 cm push\n|v_rms/V − 1|")
    for ax, (rows, ref, names, front), title in zip(axes, panels + [(st, None, None, front_st)], titles):
        ok = [r for r in rows if r["status"] == "ok" and not math.isnan(r["error"]) and r["run"] != ref]
        for r in ok:
            qs = r.get("quasi_static") == "auto"
            ax.plot(r["seconds_at_rate"], r["error"], "s" if qs else "o", ms=7,
                    color="C%d" % {0.0025: 0, 0.001875: 1, 0.00125: 2, 0.000833333333333: 3, 0.000625: 5}.get(r.get("spacing"), 4)
                    if r.get("spacing") else "C0", mfc="none" if not r.get("pareto") else None)
            ax.annotate(label(r), (r["seconds_at_rate"], r["error"]), fontsize=7, xytext=(4, 3),
                        textcoords="offset points")
        refrow = next((r for r in rows if r["run"] == ref and r["status"] == "ok"), None)
        if refrow is not None:
            ax.plot(refrow["seconds_at_rate"], 0.0, "k*", ms=11, label="reference (error 0)")
            ax.annotate(label(refrow), (refrow["seconds_at_rate"], 0.0), fontsize=7, xytext=(4, 3),
                        textcoords="offset points")
        fr = [r for r in front if r["run"] != ref]
        if fr:
            ax.plot([r["seconds_at_rate"] for r in fr], [r["error"] for r in fr], "k--", lw=0.8,
                    label="Pareto front (filled)")
        ax.set_xscale("log")
        ax.set_xlabel("cost: seconds on one core at %.3g particle-steps/s" % a.rate if ax is not axes[2]
                      else "wall time, s (1 core)")
        ax.set_ylabel("error, degrees" if ax is not axes[2] else "error")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower left")
        ax.set_ylim(bottom=-0.05 * ax.get_ylim()[1])
    fig.text(0.01, 0.01, "colour: Δ 2.5 (blue), 1.875 (orange), 1.25 (green), 0.83 (red), 0.625 mm (brown); squares: "
             "quasi_static = auto; filled: on the Pareto front", fontsize=8)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    fig.savefig(os.path.join(a.out, "speed_accuracy.png"), dpi=110)
    print("\nwrote %s/speed_accuracy.csv and speed_accuracy.png" % a.out)


if __name__ == "__main__":
    main()
