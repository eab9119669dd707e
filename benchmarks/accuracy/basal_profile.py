"""Does the wedge slide on its base? The horizontal velocity of the soil,
row by row above the base, under the wedge (between the toe and the
mobile wall) and in front of it, as a fraction of the wall's speed; and
the friction each row mobilises on the horizontal plane under the wedge,
atan(|sigma_xy| / -sigma_yy) (median over the row), which on the row
where the décollement shears is the base friction the wedge feels
(ψ = 0: tan of it = sin φ_eff of the material that shears there).

    PYTHONPATH=python basal_profile.py RUN_DIR [--snapshot K] [--rows N]

A wedge that slides on a décollement at the base moves with the wall
(vx/V near 1) down to the first row; one that is stuck to the base has
vx/V near 0 in the first rows and a décollement higher up.
"""
import argparse
import glob
import json
import os

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("run")
ap.add_argument("--snapshot", type=int, default=-1)
ap.add_argument("--rows", type=int, default=8)
a = ap.parse_args()
snaps = sorted(glob.glob(os.path.join(a.run, "snap_*.h5")))
summ = json.load(open(os.path.join(a.run, "summary.json")))
with h5py.File(snaps[a.snapshot], "r") as f:
    x, v, kind = f["position"][:, :2], f["velocity"][:, :2], f["kind"][...]
    sig, mat = f["stress"][...], f["material"][...]
    sh = float(f.attrs["shortening"])
    import configparser
    cp = configparser.ConfigParser(inline_comment_prefixes=(";", "#"))
    cp.read_string(f.attrs["config"].decode() if isinstance(f.attrs["config"], bytes) else f.attrs["config"])
dx = float(cp["particles"]["spacing"])
V = abs(float(cp["wall.mobile"]["velocity"].split()[0]))
base = summ["base_top"]
rowsx = summ["final"]
soil = kind == 0
wall_x = rowsx["wall_x"]
toe = rowsx["toe_x"]
print("%s: %s, shortening %.1f cm, spacing %.3g mm, V %.3g m/s, toe %.3f m, wall %.3f m"
      % (a.run, os.path.basename(snaps[a.snapshot]), 100 * sh, 1e3 * dx, V, toe, wall_x))
print("row  y-base(mm)  vx/V under the wedge (median, 10-90%%)   vx/V in front of the toe (median)"
      "   under the wedge: atan|sxy/syy| (median), material")
for r in range(a.rows):
    y0 = base + r * dx
    m = soil & (x[:, 1] >= y0) & (x[:, 1] < y0 + dx)
    under = m & (x[:, 0] > toe + 0.25 * (wall_x - toe)) & (x[:, 0] < wall_x - 3 * dx)
    front = m & (x[:, 0] < toe - 5 * dx)
    vu = -v[under, 0] / V  # the wall moves towards -x
    vf = -v[front, 0] / V
    ratio = np.abs(sig[under, 3]) / np.maximum(-sig[under, 1], 1e-12)
    phim = np.degrees(np.arctan(np.median(ratio))) if ratio.size else np.nan
    mats = np.unique(mat[under]) if under.any() else []
    print("%3d  %9.2f   %6.3f  (%6.3f .. %6.3f)  n=%4d        %6.3f  n=%4d      %6.2f deg  %s"
          % (r, 1e3 * (y0 + 0.5 * dx - base), np.median(vu) if vu.size else np.nan,
             np.percentile(vu, 10) if vu.size else np.nan, np.percentile(vu, 90) if vu.size else np.nan,
             vu.size, np.median(vf) if vf.size else np.nan, vf.size, phim,
             ",".join(str(int(m)) for m in mats)))
