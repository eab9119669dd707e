#!/usr/bin/python3
"""Convergence with the spacing (issue 15) of the beta = 0 all-sand taper
(--scene taper: the runs taper_b0_dx<D> of benchmarks/accuracy/study.sh
taper_dx, taper_dx_fine, taper_dx_finest) or of the shortening benchmark
(--scene shortening: shortening_dx<D> of shortening_dx, shortening_dx_fine,
shortening_dx_finest, which also prints its forward thrusts' dips): alpha
at 12-14 cm of shortening,
by the 20-80 % fit, the toe-crest slope ((crest_y - layer top) /
(crest_x - toe_x), the definition of the tables in docs/results.md) and
the analysis's chord, with the least-squares line alpha = alpha_0 + b D
over all spacings and over the finest three (alpha_0 +- its standard
error, the rms misfit). Prints markdown; with --figure PATH also draws
alpha against D with the lines and the delivered and nominal alpha_min.

  PYTHONPATH=python benchmarks/accuracy/convergence.py [RUNS_DIR] [--scene S] [--figure PNG]
      [--window FROM TO]   (cm of shortening; default 12 14)

The table also gives the toe's distance from the left wall's face at the
window's end: the shortening benchmark's toe reaches the 35 cm box's end
wall near 14 cm at the finer spacings.
"""
import argparse
import csv
import glob
import json
import math
import os
import re
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
from sandsph.critical_taper import critical_taper, delivered_friction  # noqa: E402
from sandsph.analysis.wedges import toe_crest_slope  # noqa: E402

YTOP = 0.0425   # the layer's top in config/taper_sand_quick.ini and shortening_quick.ini
PREFIX = {"taper": "taper_b0_dx", "shortening": "shortening_dx"}
TITLE = {"taper": "β = 0 taper, all-sand base", "shortening": "shortening benchmark"}
WINDOW = [0.1199, 0.1401]
XWALL = 0.0075  # the left wall's soil-facing face in both scenes


def measure(run):
    """(fit, toe-crest, chord) means over the window, wall s, the toe's
    distance from the left wall at the window's last snapshot (m); None if
    the run is not finished."""
    f = os.path.join(run, "analysis.csv")
    if not (os.path.exists(f) and os.path.exists(os.path.join(run, "timings.json"))):
        return None
    win = [r for r in csv.DictReader(open(f)) if WINDOW[0] <= float(r["shortening"]) <= WINDOW[1]]
    if not win:
        return None
    fit = np.mean([float(r["alpha"]) for r in win])
    tc = np.mean([toe_crest_slope(r, YTOP) for r in win])
    chord = np.nanmean([float(r["alpha_mean"]) for r in win])
    wall = json.load(open(os.path.join(run, "timings.json"))).get("wall_s", float("nan"))
    return (fit, tc, chord), wall, float(win[-1]["toe_x"]) - XWALL


def line(d, a):
    """Least squares a = a0 + b d: a0, its standard error, b, rms misfit."""
    d, a = np.asarray(d, float), np.asarray(a, float)
    A = np.c_[np.ones_like(d), d]
    coef, *_ = np.linalg.lstsq(A, a, rcond=None)
    res = a - A @ coef
    dof = max(len(d) - 2, 1)
    s2 = float(res @ res) / dof
    cov = s2 * np.linalg.inv(A.T @ A)
    return float(coef[0]), float(math.sqrt(cov[0, 0])), float(coef[1]), float(math.sqrt(np.mean(res ** 2)))


def print_thrusts(spacings, runs, pre):
    """The forward thrusts of the analysis (summary.json) at each spacing:
    how many, and the mean dip at the top of the first three and of the
    later ones (the paper: 22.8 and 37 deg, Arthur's angle)."""
    print("\n| Δ | forward thrusts | dip at the top, thrusts 1–3 | dip at the top, later thrusts (mean, range) |")
    print("|---|---|---|---|")
    for d in spacings:
        run = os.path.join(runs, pre + next(n[len(pre):] for n in os.listdir(runs)
                                            if n.startswith(pre) and float(n[len(pre):]) == d))
        th = [t for t in json.load(open(os.path.join(run, "summary.json"))).get("thrusts", [])
              if t["vergence"] == "forward"]
        th.sort(key=lambda t: t["order"])
        early = [t["dip_top"] for t in th[:3]]
        late = [t["dip_top"] for t in th[3:]]
        print("| %.3g mm | %d | %s | %s |" % (
            1e3 * d, len(th), "%.1f°" % np.mean(early) if early else "–",
            "%.1f° (%.1f–%.1f°)" % (np.mean(late), min(late), max(late)) if late else "–"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="?", default=os.path.join(ROOT, "runs", "accuracy"))
    ap.add_argument("--scene", choices=sorted(PREFIX), default="taper")
    ap.add_argument("--figure")
    ap.add_argument("--window", nargs=2, type=float, metavar=("FROM", "TO"), default=(12, 14))
    a = ap.parse_args()
    WINDOW[:] = [a.window[0] / 100 - 1e-4, a.window[1] / 100 + 1e-4]
    pre = PREFIX[a.scene]
    pts = []
    for run in glob.glob(os.path.join(a.runs, pre + "*")):
        m = re.fullmatch(pre + r"([0-9.]+)", os.path.basename(run))
        if not m:
            continue
        r = measure(run)
        if r is not None:
            pts.append((float(m.group(1)),) + r)
    pts.sort()
    if len(pts) < 2:
        sys.exit("convergence.py: fewer than two finished %s* runs in %s" % (pre, a.runs))
    phi_eff, band = delivered_friction(32.0, 0.0)
    base = "no-slip φ_b"
    if a.scene == "shortening":   # its décollement is in the microbeads (phi 21): their band friction
        band, base = delivered_friction(21.0, 0.0)[1], "microbead band friction"
    amin_dlv, amin_nom = critical_taper(phi_eff, band, 0.0)[0], critical_taper(32.0, 25.3, 0.0)[0]
    names = ("20–80 % fit", "toe–crest", "chord")
    print("α at %g–%g cm of shortening\n" % tuple(a.window))
    print("| Δ | %s | toe to left wall at %g cm | wall time |" % (" | ".join(names), a.window[1]))
    print("|---|---|---|---|---|---|")
    for d, al, wall, toe in pts:
        print("| %.3g mm | %s | %.1f cm | %.0f s |" % (1e3 * d, " | ".join("%.1f°" % v for v in al),
                                                      100 * toe, wall))
    D = np.array([p[0] for p in pts]) * 1e3
    fits = []
    # pts run from the finest spacing to the coarsest
    for sub, label in ((slice(None), "all %d" % len(pts)), (slice(0, -1) if len(pts) > 3 else None,
                                                            "the finest %d" % (len(pts) - 1))):
        if sub is None:
            continue
        cells = []
        for k in range(3):
            A = np.array([p[1][k] for p in pts])
            a0, se, b, rms = line(D[sub], A[sub])
            cells.append("%.1f ± %.1f° (%.2f°/mm, rms %.1f°)" % (a0, se, b, rms))
            if label.startswith("all"):
                fits.append((a0, b))
        print("| Δ → 0, α = α₀ + bΔ over %s | %s | | |" % (label, " | ".join(cells)))
    print("\ndelivered α_min (φ_eff %.2f°, %s %.2f°): %.1f°; nominal (32°, 25.3°, the paper's): %.1f°"
          % (phi_eff, base, band, amin_dlv, amin_nom))
    if a.scene == "shortening":
        print_thrusts([p[0] for p in pts], a.runs, pre)
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        xs = np.linspace(0, D.max() * 1.05, 50)
        for k, (name, mk) in enumerate(zip(names, "osd")):
            A = np.array([p[1][k] for p in pts])
            h = ax.plot(D, A, mk, label=name)[0]
            ax.plot(xs, fits[k][0] + fits[k][1] * xs, "-", color=h.get_color(), lw=0.8)
        ax.axhline(amin_dlv, color="k", ls="--", lw=0.8, label="α_min, delivered (%s)" % base)
        ax.axhline(amin_nom, color="k", ls=":", lw=0.8, label="α_min, nominal sand")
        ax.set_xlabel("spacing Δ (mm)")
        ax.set_ylabel("α at %g–%g cm (deg)" % tuple(a.window))
        ax.set_xlim(0, None)
        ax.set_title("%s (lines: least squares over all spacings)" % TITLE[a.scene], fontsize=9)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=120)
        print("wrote", a.figure)


if __name__ == "__main__":
    main()
