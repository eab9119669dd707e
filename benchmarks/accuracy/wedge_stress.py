#!/usr/bin/python3
"""Is the wedge at critical failure, and in which stress state? In the last
snapshot of each taper run: the sand (material 0) of the wedge's rear three
quarters (toe + 1/4 of its length to 3 spacings before the mobile wall,
more than 6 spacings above the base), the share of it on the yield cone
(F = ||s|| + alpha_phi p - k within 2 % of alpha_phi |p|, the Table 1
sand's plane-strain alpha_phi = 0.717, k = 11.47 Pa), its in-plane
friction asin(r / -c) (r the radius and c the centre of the in-plane Mohr
circle), and the inclination of its most compressive in-plane principal
stress to the base (0 = parallel to it), against Dahlen's psi_b at the base
of a critical wedge of the delivered phi_eff and the given phi_b
(docs/results.md, the weak-base series). A second table gives the
signed angle (+: sigma_1 rising towards the mobile wall, as the surface
does) of the sand on the cone in five bins from the toe to the wall. A
third table gives, in the middle of the wedge (30-70 % of the way from the
toe to the wall), the sand's median in-plane friction and its share on the
cone in fifths of the local height of the surface above the base (Dahlen's wedge: phi_eff and
100 % at every height).

  PYTHONPATH=python benchmarks/accuracy/wedge_stress.py PHI_B RUN_DIR [RUN_DIR ...]
"""
import json
import math
import sys

import numpy as np

import sandsph.read as sr
from sandsph.critical_taper import delivered_friction

ALPHA_PHI, K = 0.717, 11.47   # phi = 32 deg, c = 10 Pa, dp_match = plane_strain

phi_b = float(sys.argv[1])
phi_eff, _ = delivered_friction(32.0, 0.0)
psi_b = 0.5 * math.degrees(math.asin(math.sin(math.radians(phi_b)) / math.sin(math.radians(phi_eff)))) \
    - 0.5 * phi_b
print("Dahlen psi_b (phi_eff %.2f, phi_b %.1f): %.1f deg\n" % (phi_eff, phi_b, psi_b))
along, depth = [], []
print("| run | wedge sand | on the cone | in-plane friction on the cone, median [10-90 %] | "
      "sigma_1 to the base, on the cone (median) | of it compressional (< 45 deg) |")
print("|---|---|---|---|---|---|")
for run in sys.argv[2:]:
    s = sr.load_snapshot(sr.list_snapshots(run)[-1].path)
    d = float(s["config"]["particles"]["spacing"])
    summ = json.load(open(run + "/summary.json"))
    fin = summ["final"]
    x, y, sig = s["position"][:, 0], s["position"][:, 1], s["stress"]
    sand = (s["kind"] == 0) & (s["material"] == 0)
    c = 0.5 * (sig[:, 0] + sig[:, 1])
    r = np.hypot(0.5 * (sig[:, 0] - sig[:, 1]), sig[:, 3])
    p = (sig[:, 0] + sig[:, 1] + sig[:, 2]) / 3
    norm = np.sqrt((sig[:, 0] - p) ** 2 + (sig[:, 1] - p) ** 2 + (sig[:, 2] - p) ** 2 + 2 * sig[:, 3] ** 2)
    F = norm + ALPHA_PHI * p - K
    toe, wall = fin["toe_x"], fin["wall_x"]
    wedge = sand & (x > toe + 0.25 * (wall - toe)) & (x < wall - 3 * d) & (y > summ["base_top"] + 6 * d)
    cone = wedge & (F > -0.02 * np.abs(ALPHA_PHI * p))
    phim = np.degrees(np.arcsin(np.clip(r / np.maximum(-c, 1e-9), 0, 1)))
    # the least compressive in-plane direction, and the most compressive perpendicular to it
    th = 0.5 * np.degrees(np.arctan2(2 * sig[:, 3], sig[:, 0] - sig[:, 1])) + 90.0
    signed = ((th + 90.0) % 180.0) - 90.0
    inc = np.abs(signed)
    high = sand & (F > -0.02 * np.abs(ALPHA_PHI * p)) & (y > summ["base_top"] + 6 * d)
    bins = []
    for a, b in ((0, 0.2), (0.2, 0.4), (0.4, 0.6), (0.6, 0.8), (0.8, 1.0)):
        m = high & (x > toe + a * (wall - toe)) & (x <= toe + b * (wall - toe))
        bins.append("%+.0f° (%d)" % (np.median(signed[m]), m.sum()) if m.any() else "–")
    along.append((run.rstrip("/").split("/")[-1], bins))
    col = sand & (x > toe + 0.3 * (wall - toe)) & (x < toe + 0.7 * (wall - toe)) & (y > summ["base_top"])
    # the height above the base relative to the local surface (the top sand of a 2-spacing column)
    ib = np.floor((x - toe) / (2 * d)).astype(int)
    top = np.full(ib.max() + 2 - min(ib.min(), 0), -np.inf)
    np.maximum.at(top, ib[col] - min(ib.min(), 0), y[col])
    zrel = (y - summ["base_top"]) / np.maximum(top[ib - min(ib.min(), 0)] - summ["base_top"], d)
    h = y[col].max() - summ["base_top"]
    on = F > -0.02 * np.abs(ALPHA_PHI * p)
    cells = []
    for k in range(5):
        m = col & (zrel >= 0.2 * k) & (zrel < 0.2 * (k + 1) + (k == 4) * 1e-9)
        cells.append("%.1f°, %.0f %%, %.2f" % (np.median(phim[m]), 100 * on[m].mean(),
                                               np.median(sig[m, 0] / sig[m, 1])) if m.any() else "–")
    depth.append((run.rstrip("/").split("/")[-1], 1e3 * h, cells))
    if not cone.any():
        print("| %s | %d | 0 | – | – | – |" % (run.rstrip("/").split("/")[-1], wedge.sum()))
        continue
    print("| %s | %d | %.0f %% | %.1f° [%.1f, %.1f] | %.0f° | %.0f %% |"
          % (run.rstrip("/").split("/")[-1], wedge.sum(), 100 * cone.sum() / wedge.sum(),
             np.median(phim[cone]), np.percentile(phim[cone], 10), np.percentile(phim[cone], 90),
             np.median(inc[cone]), 100 * np.mean(inc[cone] < 45)))
print("\nsigma_1 to the base on the cone (median, signed; particles), from the toe (0 %) to the wall (100 %)\n")
print("| run | 0–20 % | 20–40 % | 40–60 % | 60–80 % | 80–100 % |")
print("|---|---|---|---|---|---|")
for name, bins in along:
    print("| %s | %s |" % (name, " | ".join(bins)))
sp, c2 = math.sin(math.radians(phi_eff)), math.cos(math.radians(2 * psi_b))
print("\nIn-plane friction of the sand (median), its share on the cone and sigma_xx / sigma_yy (median;"
      " Rankine's passive state %.2f, Dahlen's critical wedge %.2f), 30-70 %% of the way from the toe to the"
      " wall, by height above the base (fifths of the local height of the surface)\n"
      % ((1 + sp) / (1 - sp), (1 + sp * c2) / (1 - sp * c2)))
print("| run | highest | 0–20 % | 20–40 % | 40–60 % | 60–80 % | 80–100 % |")
print("|---|---|---|---|---|---|---|")
for name, h, cells in depth:
    print("| %s | %.0f mm | %s |" % (name, h, " | ".join(cells)))
