#!/usr/bin/python3
"""Where are the crowded soil particles? In the last snapshot of each run:
the soil pairs closer than 0.3 spacings, how many of them lie more than 3
spacings from any wall particle, the merged pairs (closer than 0.05
spacings), where those lie (height above the lowest soil row, distance
ahead of the mobile wall, whether the nearest wall particle moves), and
the plastic strain of the crowded particles away from walls against the
median of the soil away from walls, and the share of the crowded
particles whose least compressive in-plane principal stress is tensile
(where SPH's tensile instability pairs particles, and where the
Gray-Monaghan artificial stress acts) against that share over all the
soil (docs/results.md, backstops).
Needs scipy (Debian's python3-scipy).

    PYTHONPATH=python benchmarks/backstop_fill/crowding.py [--snapshot K] RUN_DIR [RUN_DIR ...]

--snapshot K reads snapshot K (snap_0000K.h5) of each run instead of the
last one, to compare a run still going with a finished one at the same
shortening.
"""
import csv
import os
import sys

import numpy as np
from scipy.spatial import cKDTree

import sandsph.read as sr

print("| run | soil | pairs < 0.3Δ | of them > 3Δ from a wall | merged < 0.05Δ | merged: next to "
      "a moving wall | merged: y above the lowest soil (Δ, median) | merged: x − wall_x (cm, "
      "median) | ε_p crowded / all, > 3Δ from walls | tensile σ₁: crowded / all soil |")
print("|---|---|---|---|---|---|---|---|---|---|")
args = sys.argv[1:]
pick = -1
if args[:1] == ["--snapshot"]:
    pick, args = int(args[1]), args[2:]
for run in args:
    snaps = sr.list_snapshots(run)
    path = snaps[pick].path if pick < 0 else next(sn.path for sn in snaps
                                                  if sn.path.endswith("snap_%05d.h5" % pick))
    s = sr.load_snapshot(path)
    d = float(s["config"]["particles"]["spacing"])
    soil = s["kind"] == 0
    p = s["position"][soil][:, :2]
    ep = s["plastic_strain"][soil]
    sig = s["stress"][soil]
    tensile = 0.5 * (sig[:, 0] + sig[:, 1]) + np.hypot(0.5 * (sig[:, 0] - sig[:, 1]), sig[:, 3]) > 0
    wall = s["position"][~soil][:, :2]
    wv = s["velocity"][~soil][:, :2]
    tw = cKDTree(wall)
    pairs = cKDTree(p).query_pairs(0.3 * d, output_type="ndarray")
    r = np.linalg.norm(p[pairs[:, 0]] - p[pairs[:, 1]], axis=1) / d if len(pairs) else np.zeros(0)
    dpair, _ = tw.query(p[pairs[:, 0]]) if len(pairs) else (np.zeros(0), None)
    merged = pairs[r < 0.05] if len(pairs) else pairs
    dall, _ = tw.query(p)
    crowded = np.unique(pairs.ravel()) if len(pairs) else np.zeros(0, int)
    inner = crowded[dall[crowded] > 3 * d]
    wall_x = float("nan")
    f = os.path.join(run, "analysis.csv")
    if os.path.exists(f):
        rows = list(csv.DictReader(open(f)))
        name = os.path.basename(path)
        row = next((r for r in rows if r["snapshot"] == name), rows[-1] if rows else None)
        if row is not None:
            wall_x = float(row["wall_x"])
    if len(merged):
        q = p[merged[:, 0]]
        _, iw = tw.query(q)
        moving = int(np.count_nonzero(np.abs(wv[iw, 0]) > 1e-9))
        yq = "%.1f" % np.median((q[:, 1] - p[:, 1].min()) / d)
        xq = "%.1f" % (100 * np.median(q[:, 0] - wall_x))
    else:
        moving, yq, xq = 0, "–", "–"
    epi = "%.2f / %.2f" % (np.median(ep[inner]), np.median(ep[dall > 3 * d])) if len(inner) else "–"
    ten = ("%.0f %% / %.1f %%" % (100 * tensile[crowded].mean(), 100 * tensile.mean())
           if len(crowded) else "–")
    print("| %s | %d | %d | %d | %d | %d | %s | %s | %s | %s |"
          % (os.path.basename(run.rstrip("/")), soil.sum(), len(pairs),
             int(np.count_nonzero(dpair > 3 * d)), len(merged), moving, yq, xq, epi, ten))
