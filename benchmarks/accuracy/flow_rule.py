#!/usr/bin/python3
"""Issue 29 item 2: the beta = 0 taper with psi = 0 and psi = phi on a
Coulomb base (benchmarks/accuracy/flow_rule.sh). Rows of
benchmarks/accuracy/results/flow_rule.csv, one per run.

  flow_rule.py --row RUN --point P --seed N [--csv CSV]   append one run's row
  flow_rule.py [--csv CSV]                                table (markdown)

Each point's alpha_min is the minimum critical taper (Dahlen 1984, beta =
0; sandsph.critical_taper) of what its sand delivers in plane-strain flow
(sandsph.critical_taper.delivered_friction: phi_eff) on the 25.3 deg
Coulomb base (phi_b = 25.3: the base slides, so no band friction enters).
Slopes are read as in h_separation.py (chord, toe-crest and the 20-80 %
fit), as the mean over the snapshots in two windows of the 4.5 cm push:
2-3 cm and 3-4 cm (an associated sand's volume grows without bound: 62 %
by 7.5 cm, when its wedge stood above the walls). The excess is alpha - alpha_min; a point's +- is the
sd of its replicas."""
import argparse
import csv
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from h_separation import ROOT, append_row, decollement, window  # noqa: E402
from sandsph.critical_taper import critical_taper, delivered_friction  # noqa: E402

CSV = os.path.join(ROOT, "benchmarks", "accuracy", "results", "flow_rule.csv")
PHI, PHI_B = 32.0, 25.3
# point: (psi, dp_match, what it is)
POINTS = {"N0": (0.0, "plane_strain", "ψ = 0, the paper's plane_strain match"),
          "NF": (0.0, "plane_strain_flow", "ψ = 0, plane_strain_flow match (φ 32° in flow)"),
          "A": (32.0, "plane_strain", "ψ = φ = 32° (associated)")}
WINDOWS = ((0.02, 0.03), (0.03, 0.04))
FIELDS = ["point", "seed", "psi", "dp_match", "phi_eff", "alpha_min",
          "chord_2_3", "toe_crest_2_3", "fit_2_3", "chord_3_4", "toe_crest_3_4", "fit_3_4",
          "thrusts_forward", "decollement_mm", "dilatation_pct", "particles", "steps", "wall_s"]


def alpha_min(point):
    psi, match, _ = POINTS[point]
    phi_eff = delivered_friction(PHI, psi, match)[0]
    return phi_eff, critical_taper(phi_eff, PHI_B, 0.0)[0]


def dilatation(run):
    """The sand's mean density change from the first snapshot to the one at
    the end of the last window (%; negative = it dilated): what an
    associated flow rule does over the push."""
    import h5py
    rows = list(csv.DictReader(open(os.path.join(run, "analysis.csv"))))
    end = min(rows, key=lambda r: abs(float(r["shortening"]) - WINDOWS[-1][1]))["snapshot"]
    rho = []
    for s in (rows[0]["snapshot"], end):
        with h5py.File(os.path.join(run, s), "r") as f:
            k, r = f["kind"][...], f["density"][...]
            rho.append(float(np.mean(r[k == 0])))
    return 100.0 * (rho[1] / rho[0] - 1.0)


def row(run, point, seed, path):
    rows = list(csv.DictReader(open(os.path.join(run, "analysis.csv"))))
    summ = json.load(open(os.path.join(run, "summary.json")))
    tim = json.load(open(os.path.join(run, "timings.json")))
    psi, match, _ = POINTS[point]
    phi_eff, amin = alpha_min(point)
    out = dict(point=point, seed=seed, psi=psi, dp_match=match, phi_eff="%.2f" % phi_eff,
               alpha_min="%.2f" % amin)
    for (lo, hi) in WINDOWS:
        c, t, f = window(rows, lo, hi)
        tag = "%d_%d" % (round(100 * lo), round(100 * hi))
        out["chord_" + tag], out["toe_crest_" + tag], out["fit_" + tag] = (
            "%.3f" % c, "%.3f" % t, "%.3f" % f)
    th = summ.get("thrusts", [])
    out.update(thrusts_forward=sum(t.get("vergence") == "forward" for t in th),
               decollement_mm="%.2f" % decollement(run)[0],
               dilatation_pct="%.2f" % dilatation(run),
               particles=tim.get("particles"), steps=tim.get("steps"),
               wall_s="%.0f" % tim.get("wall_s", float("nan")))
    append_row(path, FIELDS, out)


def table(path):
    by = {}
    for r in csv.DictReader(open(path)):
        by.setdefault(r["point"], []).append(r)
    ms = lambda v: ("%.2f ± %.2f°" % (np.mean(v), np.std(v, ddof=1)) if len(v) > 1
                    else "%.2f° (1 run)" % v[0])
    print("| point | delivered φ_eff | α_min | replicas | chord 2–3 cm | chord 3–4 cm | "
          "toe–crest 3–4 cm | fit 3–4 cm | chord 3–4 cm − α_min | forward thrusts | "
          "décollement | density change 0–4 cm | wall time |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for p in POINTS:
        rs = by.get(p, [])
        if not rs:
            continue
        g = lambda k: [float(r[k]) for r in rs]
        amin = float(rs[0]["alpha_min"])
        print("| %s: %s | %s° | %.2f° | %d | %s | %s | %s | %s | %s | %s | %.1f mm | %.1f %% | %s s |" % (
            p, POINTS[p][2], rs[0]["phi_eff"], amin, len(rs), ms(g("chord_2_3")), ms(g("chord_3_4")),
            ms(g("toe_crest_3_4")), ms(g("fit_3_4")), ms([v - amin for v in g("chord_3_4")]),
            "–".join(str(v) for v in sorted({min(g("thrusts_forward")), max(g("thrusts_forward"))})),
            np.mean(g("decollement_mm")), np.mean(g("dilatation_pct")),
            "%.0f–%.0f" % (min(g("wall_s")), max(g("wall_s")))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--csv", default=CSV)
    ap.add_argument("--row", metavar="RUN")
    ap.add_argument("--point", choices=sorted(POINTS))
    ap.add_argument("--seed")
    a = ap.parse_args()
    if a.row:
        row(a.row, a.point, a.seed, a.csv)
    else:
        table(a.csv)


if __name__ == "__main__":
    main()
