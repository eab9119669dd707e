#!/usr/bin/python3
"""The critical-taper series at Δ = 1.25 mm (paper Fig. 9): the taper
α + β after 12–14 cm of shortening, by the analysis's 20–80 % fit and
from toe to crest, against Dahlen's minimum critical taper for the
nominal material and for the material the model delivers
(docs/theory.md). Sand base: study.sh taper_dx and taper_series_fine
(φ = 32°, φ_b = 25.3° nominal; φ_eff = 30.45°, no-slip φ_b = 26.87°
delivered). Weak base: study.sh taper_weak_fine (the 70 cm box with the
0.5 cm φ = 10° layer; φ_b = 10° nominal, the weak layer's band friction
delivered). Prints the tables and writes docs/figures/taper_series_dx1.25mm.png.

  PYTHONPATH=python benchmarks/accuracy/plot_series.py [RUNS_DIR]

"toe–crest" is (crest_y − layer top) / (crest_x − toe_x), the definition
of the sand-series table since it was first made; the analysis's chord
(alpha_mean, docs/analysis.md) runs from the toe bin's own height and
reads 0–0.5° lower on the sand series.
"""
import csv
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
from sandsph.critical_taper import critical_taper, delivered_friction  # noqa: E402
from sandsph.analysis.wedges import toe_crest_slope  # noqa: E402

runs = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "runs", "accuracy")
YTOP = 0.0425  # the layer's top in both scenes
PHI_EFF, BAND_SAND = delivered_friction(32.0, 0.0)
_, BAND_WEAK = delivered_friction(10.0, 0.0)
SERIES = (("sand", "taper_b%d_dx0.00125", (32.0, 25.3), (PHI_EFF, BAND_SAND)),
          ("weak", "taper_weak_long_b%d_dx0.00125", (32.0, 10.0), (PHI_EFF, BAND_WEAK)))


def measure(name):
    f = os.path.join(runs, name, "analysis.csv")
    if not (os.path.exists(f) and os.path.exists(os.path.join(runs, name, "timings.json"))):
        return None
    win = [r for r in csv.DictReader(open(f)) if 0.1199 <= float(r["shortening"]) <= 0.1401]
    if not win:
        return None
    fit = np.mean([float(r["taper"]) for r in win])
    tc = np.mean([toe_crest_slope(r, YTOP) for r in win])
    return fit, tc


data = {}
for base, pattern, nom, dlv in SERIES:
    rows = []
    for b in (-5, 0, 5, 10, 15, 20):
        m = measure(pattern % b)
        if m is not None:
            rows.append((b,) + m)
    data[base] = rows
    if not rows:
        continue
    print("\n%s base: nominal φ %.1f°, φ_b %.1f°; delivered φ_eff %.2f°, φ_b %.2f°\n"
          % (base, nom[0], nom[1], dlv[0], dlv[1]))
    print("| β | taper, 20–80 % fit | taper, toe–crest | α_min + β nominal | α_min + β delivered "
          "| toe–crest − delivered |")
    print("|---|---|---|---|---|---|")
    for b, fit, tc in rows:
        n, e = critical_taper(nom[0], nom[1], b)[0] + b, critical_taper(dlv[0], dlv[1], b)[0] + b
        print("| %+d° | %.1f° | %.1f° | %.1f° | %.1f° | %+.1f° |" % (b, fit, tc, n, e, tc - e))
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
bb = np.linspace(-6, 21, 55)
fig, ax = plt.subplots(figsize=(6.8, 4.6))
for base, _, nom, dlv in SERIES:
    if base == "weak" and not data["weak"]:
        continue
    col = "0.0" if base == "sand" else "tab:green"
    for (phi, pb), style, lab in ((nom, "--", "nominal"), (dlv, "-", "delivered")):
        lo = [critical_taper(phi, pb, b)[0] + b for b in bb]
        ax.plot(bb, lo, style, color=col, lw=1,
                label="α_min + β, %s base, %s: φ %.1f°, φ_b %.1f°" % (base, lab, phi, pb))
for base, mk in (("sand", "o"), ("weak", "^")):
    r = np.array(data[base]) if data[base] else None
    if r is None:
        continue
    ax.plot(r[:, 0], r[:, 1], mk, color="tab:orange", mfc="none",
            label="ours, %s base, 20–80 %% fit" % base)
    ax.plot(r[:, 0], r[:, 2], mk, color="tab:blue", label="ours, %s base, toe to crest" % base)
ax.set_xlabel("décollement dip β (°)")
ax.set_ylabel("taper α + β after 12–14 cm (°)")
ax.set_title("Critical taper series, Δ = 1.25 mm, quick E and V (paper Fig. 9)", fontsize=9)
ax.grid(alpha=0.3)
ax.legend(fontsize=6, loc="upper left")
fig.tight_layout()
out = os.path.join(ROOT, "docs", "figures", "taper_series_dx1.25mm.png")
fig.savefig(out, dpi=130)
print("wrote", out)
