#!/usr/bin/python3
"""The critical-taper series at Δ = 1.25 mm (study.sh taper_dx and
taper_series_fine): the taper α + β after 12–14 cm of shortening, by the
analysis's 20–80 % fit and from toe to crest, against Dahlen's minimum
and maximum critical tapers for the nominal sand (φ = 32°, φ_b = 25.3°)
and for the sand the model delivers (φ_eff = 30.45°, no-slip φ_b =
26.87°, docs/theory.md). Prints the table and writes
docs/figures/taper_series_dx1.25mm.png.

  PYTHONPATH=python benchmarks/accuracy/plot_series.py [RUNS_DIR]
"""
import csv
import math
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
from sandsph.critical_taper import critical_taper  # noqa: E402

runs = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "runs", "accuracy")
YTOP = 0.0425  # the layer's top in the scene
rows = []
for b in (-5, 0, 5, 10, 15, 20):
    d = os.path.join(runs, "taper_b%d_dx0.00125" % b)
    f = os.path.join(d, "analysis.csv")
    if not os.path.exists(f):
        continue
    win = [r for r in csv.DictReader(open(f)) if 0.1199 <= float(r["shortening"]) <= 0.1401]
    if not win:
        continue
    fit = np.mean([float(r["taper"]) for r in win])
    tc = np.mean([math.degrees(math.atan((float(r["crest_y"]) - YTOP) /
                                         (float(r["crest_x"]) - float(r["toe_x"])))) for r in win])
    rows.append((b, fit, tc))
print("| β | taper, 20–80 % fit | taper, toe–crest | α_min + β nominal | α_min + β delivered | toe–crest − delivered |")
print("|---|---|---|---|---|---|")
for b, fit, tc in rows:
    n, e = critical_taper(32.0, 25.3, b)[0] + b, critical_taper(30.45, 26.87, b)[0] + b
    print("| %+d° | %.1f° | %.1f° | %.1f° | %.1f° | %+.1f° |" % (b, fit, tc, n, e, tc - e))
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
bb = np.linspace(-6, 21, 55)
fig, ax = plt.subplots(figsize=(6.4, 4.2))
for (phi, pb, style, lab) in ((32.0, 25.3, "--", "nominal: φ 32°, φ_b 25.3°"),
                              (30.45, 26.87, "-", "delivered: φ_eff 30.45°, φ_b 26.87°")):
    lo = [critical_taper(phi, pb, b)[0] + b for b in bb]
    ax.plot(bb, lo, "k" + style, lw=1, label="α_min + β, " + lab)
if rows:
    r = np.array(rows)
    ax.plot(r[:, 0], r[:, 1], "o", color="tab:orange", label="ours, 20–80 % fit (12–14 cm)")
    ax.plot(r[:, 0], r[:, 2], "s", color="tab:blue", label="ours, toe to crest (12–14 cm)")
ax.set_xlabel("décollement dip β (°)")
ax.set_ylabel("taper α + β (°)")
ax.set_title("Critical taper series, Δ = 1.25 mm, quick E and V, no-slip base", fontsize=9)
ax.grid(alpha=0.3)
ax.legend(fontsize=7, loc="upper left")
fig.tight_layout()
out = os.path.join(ROOT, "docs", "figures", "taper_series_dx1.25mm.png")
fig.savefig(out, dpi=130)
print("wrote", out)
