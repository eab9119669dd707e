"""Lattice points on box faces (docs/scenes.md, "Regions").

tests/physics/determinism.ini at a spacing of 3 mm puts the 7.5 mm faces of
its walls (2.5 spacings) on lattice points, where (i + 1/2) dx rounds to
either side of the face. The particles of the scene must be exactly the
lattice points of the closed wall boxes (as walls) and of the closed soil
regions outside them (as soil), counted in exact rational arithmetic:
no point left empty (a gap beside a wall), none in both, none soil that
lies on a wall's face. At 2.5 mm (faces between lattice points) the same
count must hold too, as it always did.

The S-point of the paper (config/spoint_paper.ini) at 0.83 mm, whose
3.75 mm walls and 2.5 mm film put every wall face on lattice points: no
soil particle closer than 0.99 dx to a wall particle, none put back on a
box face, and the geostatic stage converges (before: soil in the film's
face column was put back every step and the stage stalled at 0.3-0.8 g).
"""
import os
import subprocess
import sys
import tempfile
from fractions import Fraction as F

import isolated  # tests/: a private Open MPI session directory per launch
import numpy as np

import scenelib

exe = sys.argv[1]
scene = os.path.join(scenelib.HERE, "determinism.ini")
rep = scenelib.Report("lattice-faces")
WALLS = [("0.0", "0.20", "0.0", "0.0075"), ("0.0", "0.0075", "0.0075", "0.07"),
         ("0.1925", "0.20", "0.0075", "0.07")]
REGIONS = [("0.0075", "0.1925", "0.0075", "0.0275"), ("0.06", "0.10", "0.0275", "0.0575")]


def inside(box, x, y):
    return F(box[0]) <= x <= F(box[1]) and F(box[2]) <= y <= F(box[3])


for dx in ("0.003", "0.0025"):
    d = F(dx)
    nx, ny = int(F("0.20") / d), int(F("0.08") / d)
    want = {}
    for j in range(ny):
        for i in range(nx):
            x, y = (i + F(1, 2)) * d, (j + F(1, 2)) * d
            if any(inside(b, x, y) for b in WALLS):
                want[(i, j)] = 1
            elif any(inside(r, x, y) for r in REGIONS):
                want[(i, j)] = 0
    out = scenelib.run(exe, scene, sets=["particles.spacing=" + dx, "geostatic.enabled=false",
                                         "output.snapshot_geostatic=true"], max_steps=1)
    s = scenelib.load(scenelib.snapshots(out)[0])
    ij = np.rint(s["position"][:, :2] / float(d) - 0.5).astype(int)
    got = {}
    for (i, j), k in zip(map(tuple, ij), s["kind"]):
        got[(i, j)] = got.get((i, j), 0) + 10 + int(k)  # 10 per particle: doubles show
    double = [p for p, v in got.items() if v >= 20]
    empty = sorted(set(want) - set(got))
    extra = sorted(set(got) - set(want))
    wrong = [p for p in want if p in got and got[p] % 10 != want[p]]
    rep.check(not (double or empty or extra or wrong),
              "dx = %s mm: %d particles on the %d lattice points of the walls and regions "
              "(%d walls); empty %s, outside %s, doubled %s, wrong kind %s"
              % (float(d) * 1e3, len(ij), len(want), sum(want.values()), empty[:6], extra[:6],
                 double[:6], wrong[:6]))

sp = os.path.join(scenelib.HERE, "..", "..", "config", "spoint_paper.ini")
out = tempfile.mkdtemp(prefix="sandsph-test-")
cmd = [exe, "run", sp, "--output", out, "--force", "--max-steps", "1",
       "--set", "particles.spacing=0.000833333333333", "--set", "geostatic.max_steps=8000",
       "--set", "geostatic.on_not_converged=stop", "--set", "output.snapshot_geostatic=true"]
r = isolated.run(cmd, env=dict(scenelib.ENV, OMP_NUM_THREADS="1"), stdout=subprocess.PIPE,
                 stderr=subprocess.STDOUT, text=True)
conv = [ln for ln in r.stdout.splitlines() if "geostatic converged" in ln]
rep.check(r.returncode == 0 and conv, "S-point at 0.83 mm: the geostatic stage converged "
          "(exit %d): %s" % (r.returncode, (conv or r.stdout.strip().splitlines()[-3:])[0]))
put = [ln for ln in r.stdout.splitlines() if "put back on a box wall face" in ln]
rep.check(put and put[0].startswith("walls: 0 times"), "S-point at 0.83 mm: %s"
          % (put[0] if put else "(no put-back count printed)"))
if r.returncode == 0:
    s = scenelib.load(scenelib.snapshots(out)[0])
    x, k = s["position"][:, :2], s["kind"]
    soil, wall = x[k == 0], x[k == 1]
    dmin = min(np.sqrt(((wall - p) ** 2).sum(1)).min() for p in soil[::1])
    rep.check(dmin > 0.99 * 0.000833333, "S-point at 0.83 mm: the nearest soil-wall pair is "
              "%.3f dx apart (> 0.99) after the geostatic stage" % (dmin / 0.000833333))
rep.finish()
