"""Circle walls (shape = circle, src/walls/shape_circle.c) in
tests/physics/indenter_circle.ini: a rigid disc pressed into a sand layer.

Geometry at set-up (geostatic stage off, the snapshot before any step),
with the disc moved off the lattice and half into the sand
(centre 0.101 0.031, radius 0.011 = 4.4 dx, so the centre particle is there):
- every disc particle within the rim, the outer ring exactly half a
  spacing inside it (as a box wall's first layer is behind its face);
- the rim covered: the largest angular gap of the outer ring at most
  1.05 dx / (r - dx/2) (the spacing along the ring);
- the count: sum over the rings r_k = r - (k + 1/2) dx >= dx/2 of
  round(2 pi r_k / dx), plus the centre when the last ring is >= 3/4 dx out;
- filled: no pair closer than 0.6 dx, no hole a particle fits in (the
  largest empty circle inside r - dx/2 below 0.9 dx; the bounds of the
  polygon wall's unit test, tests/unit/test_walls.c);
- the soil: exactly the region's lattice points at or beyond r + dx/2 from
  the centre (none nearer the rim than half a spacing, none else removed).

The push (1500 steps, the disc at 0.2 m/s down, ~0.93 cm into the sand):
- rigid: every disc particle's final position is its position at the
  start of the push plus V t (t the push time of the snapshot), bit for
  bit (walls/motion.c: x = x0 + V t, the same double operations);
- the soil displaced: no soil particle inside the rim at the end (measured
  nearest 1.17 r), the sand under the disc (within 2 dx of its bottom)
  pushed down by 1 mm (0.4 dx) more than the surface far from it settles
  (measured 3.54 mm against -0.02 mm, the disc 6.8 mm into the sand), and
  the surface beside it heaved by > 1 mm (measured 4.15 mm);
- nothing blew up: every value finite, the fastest soil particle below
  10 V (measured 0.95 V);
- 2 ranks give the 1-rank final state bit for bit (every dataset, by
  global id) and the same series.csv.
"""
import math
import os
import sys

import numpy as np

import scenelib

exe = sys.argv[1]
scene = os.path.join(scenelib.HERE, "indenter_circle.ini")
rep = scenelib.Report("circle-wall")
DX = 0.0025
LAYER = (0.0075, 0.1925, 0.0075, 0.0375)  # [region.layer] box
V = np.array([0.0, -0.2])  # [wall.disc] velocity


def disc_of(s, c, r):
    """Indices of the wall particles within r of c (the disc's, at set-up)."""
    d = np.hypot(s["position"][:, 0] - c[0], s["position"][:, 1] - c[1])
    return np.where((s["kind"] == 1) & (d <= r + 1e-9))[0], d


# ---- geometry at set-up ----------------------------------------------------
C, R = (0.101, 0.031), 0.011
out = scenelib.run(exe, scene, sets=["geostatic.enabled=false", "output.snapshot_geostatic=true",
                                     "wall.disc.centre=%g %g" % C, "wall.disc.radius=%g" % R],
                   max_steps=1)
s = scenelib.load(scenelib.snapshots(out)[0])
disc, dist = disc_of(s, C, R)
xy = s["position"][disc, :2]
rho = dist[disc]
rep.check(abs(rho.max() - (R - 0.5 * DX)) < 1e-12 and rho.max() <= R,
          "every disc particle within the rim, the outer ring at r - dx/2 (max %.6f dx below r)"
          % ((R - rho.max()) / DX))
outer = xy[rho > R - DX]
ang = np.sort(np.arctan2(outer[:, 1] - C[1], outer[:, 0] - C[0]))
gap = np.max(np.diff(np.concatenate([ang, [ang[0] + 2 * math.pi]])))
rep.check(gap <= 1.05 * DX / (R - 0.5 * DX),
          "rim covered: %d particles on the outer ring, largest angular gap %.4f rad "
          "(spacing dx / (r - dx/2) = %.4f)" % (len(outer), gap, DX / (R - 0.5 * DX)))
rings = [R - (k + 0.5) * DX for k in range(int(R / DX + 1e-6)) if R - (k + 0.5) * DX >= 0.5 * DX - 1e-9]
want = sum(max(1, round(2 * math.pi * rk / DX)) for rk in rings) + (rings[-1] >= 0.75 * DX - 1e-9)
rep.check(len(disc) == want, "%d disc particles, %d expected (%d rings%s)"
          % (len(disc), want, len(rings), " and the centre" if rings[-1] >= 0.75 * DX else ""))
pair = min(np.min(np.hypot(*(xy[i + 1:] - xy[i]).T)) for i in range(len(xy) - 1))
g = np.arange(-R, R, 0.1 * DX)
probe = np.array([(C[0] + a, C[1] + b) for a in g for b in g if math.hypot(a, b) < R - 0.5 * DX])
hole = max(np.min(np.hypot(*(xy - p).T)) for p in probe)
rep.check(pair >= 0.6 * DX and hole < 0.9 * DX,
          "filled: closest pair %.3f dx (>= 0.6), largest empty radius %.3f dx (< 0.9)"
          % (pair / DX, hole / DX))
soil = s["kind"] == 0
i, j = np.meshgrid(np.arange(int(0.2 / DX)), np.arange(int(0.08 / DX)))
lx, ly = ((i + 0.5) * DX).ravel(), ((j + 0.5) * DX).ravel()
inlayer = (lx >= LAYER[0]) & (lx <= LAYER[1]) & (ly >= LAYER[2]) & (ly <= LAYER[3])
keep = inlayer & (np.hypot(lx - C[0], ly - C[1]) >= R + 0.5 * DX)
nearest = dist[soil].min()
rep.check(soil.sum() == keep.sum() and nearest >= R + 0.5 * DX,
          "soil: %d particles = the %d lattice points of the layer at or beyond r + dx/2 "
          "(%d removed); nearest %.3f dx beyond the rim"
          % (soil.sum(), keep.sum(), inlayer.sum() - keep.sum(), (nearest - R) / DX))

# ---- the push --------------------------------------------------------------
C, R = (0.10, 0.05), 0.01
push = ["output.snapshot_geostatic=true"]
d1 = scenelib.run(exe, scene, sets=push)
snaps = scenelib.snapshots(d1)
s0, s1 = scenelib.load(snaps[0]), scenelib.load(snaps[-1])
disc, _ = disc_of(s0, C, R)
t = float(s1["attrs"]["time"])
x0, x1 = s0["position"][disc, :2], s1["position"][disc, :2]
moved = x1 - x0
rep.check(len(disc) > 0 and np.array_equal(x1, x0 + V * t),
          "rigid: all %d disc particles at start + V t bit for bit (t = %.5f s, V t %.3f mm "
          "down; moved %.3f mm, spread %.1e m)" % (len(disc), t, -1e3 * V[1] * t,
                                                  -1e3 * moved[:, 1].mean(), np.ptp(moved, axis=0).max()))
cy = C[1] + V[1] * t
soil0, soil1 = s0["kind"] == 0, s1["kind"] == 0
top0 = s0["position"][soil0, 1].max()
p1 = s1["position"][:, :2]
inside = np.hypot(p1[soil1, 0] - C[0], p1[soil1, 1] - cy).min()
rep.check(inside >= R, "no soil inside the rim at the end (nearest %.2f r from the centre)" % (inside / R))
under = soil1 & (np.abs(p1[:, 0] - C[0]) < 0.5 * R) & (p1[:, 1] < cy - R) & (p1[:, 1] > cy - R - 2 * DX)
far = soil1 & (np.abs(p1[:, 0] - C[0]) > 5 * R) & (s0["position"][:, 1] > top0 - 2 * DX)
down = -(p1[under, 1] - s0["position"][under, 1]).mean()
settle = -(p1[far, 1] - s0["position"][far, 1]).mean()
rep.check(under.sum() > 0 and down - settle > 1e-3,
          "the sand below the disc pushed down by %.2f mm (%d particles; the surface far from it "
          "%.2f mm; difference > 1 mm)" % (1e3 * down, under.sum(), 1e3 * settle))
beside = soil1 & (np.abs(p1[:, 0] - C[0]) > R) & (np.abs(p1[:, 0] - C[0]) < 3 * R)
heave = p1[beside, 1].max() - top0
rep.check(heave > 1e-3, "the surface beside the disc heaved by %.2f mm (> 1)" % (1e3 * heave))
finite = all(np.all(np.isfinite(s1[k])) for k in s1 if k != "attrs")
vmax = np.hypot(*s1["velocity"][soil1, :2].T).max()
rep.check(finite and vmax < 10 * abs(V[1]),
          "nothing blew up: all finite, fastest soil %.2f V (< 10)" % (vmax / abs(V[1])))
d2 = scenelib.run(exe, scene, sets=push, ranks=2)
s2 = scenelib.load(scenelib.snapshots(d2)[-1])
diff = [k for k in s1 if k != "attrs" and not np.array_equal(s1[k], s2[k])]
same = open(os.path.join(d1, "series.csv")).read() == open(os.path.join(d2, "series.csv")).read()
rep.check(not diff and same, "2 ranks: final state bit-identical to 1 rank over %d datasets, series.csv "
          "identical%s" % (len(s1) - 1, "" if not diff else " (differ: %s)" % ", ".join(diff)))
rep.finish()
