"""Lattice jitter for replicas ([particles] jitter, jitter_seed; issue 29).

tests/physics/determinism.ini, built and written before its first step
(geostatic stage off, snapshot 0):
- jitter = 0 (the default) puts every particle exactly on its lattice point
  xmin + (i + 1/2) dx, as scenes were built before the key existed (the
  whole-run check of that is compare_builds.py against the reference build);
- jitter = 0.1: every soil particle moved, none by more than 0.1 dx (the
  disc the offset is drawn from; 1e-12 relative for the rounding of
  r cos t, r sin t), wall particles not moved, the same particle ids;
- the jittered scene on 2 ranks is the 1-rank scene bit for bit (the offset
  is a hash of the global id and the seed, not a random stream), and
  another seed gives other offsets.
"""
import sys

import numpy as np

import scenelib

exe = sys.argv[1]
scene = scenelib.os.path.join(scenelib.HERE, "determinism.ini")
rep = scenelib.Report("jitter")
DX, J = 0.0025, 0.1
BASE = ["geostatic.enabled=false", "output.snapshot_geostatic=true"]


def build(sets, ranks=1):
    out = scenelib.run(exe, scene, sets=BASE + sets, ranks=ranks, max_steps=1)
    return scenelib.load(scenelib.snapshots(out)[0])


s0 = build([])
x0 = s0["position"][:, :2]
ij = np.rint(x0 / DX - 0.5)
lattice = 0.0 + (ij + 0.5) * DX   # scene.c's dom[0] + (i + 0.5) * dx, xmin = ymin = 0
rep.check(np.array_equal(x0, lattice), "jitter 0: all %d particles exactly on their lattice "
          "points (largest offset %.3g m)" % (len(x0), np.abs(x0 - lattice).max()))

s1 = build(["particles.jitter=%g" % J, "particles.jitter_seed=3"])
x1 = s1["position"][:, :2]
same_ids = np.array_equal(s0["gid"], s1["gid"]) and np.array_equal(s0["kind"], s1["kind"])
rep.check(same_ids, "jitter %g: the same %d particle ids and kinds" % (J, len(x1)))
if same_ids:
    soil = s0["kind"] == 0
    d = np.hypot(*(x1 - x0).T)
    rep.check(d[soil].min() > 0 and d[soil].max() <= J * DX * (1 + 1e-12),
              "jitter %g: soil offsets %.4f..%.4f dx (in (0, %g]), mean %.4f (disc: %.4f)"
              % (J, d[soil].min() / DX, d[soil].max() / DX, J, d[soil].mean() / DX, 2 * J / 3))
    rep.check(not d[~soil].any(), "jitter %g: the %d wall particles on the lattice (largest "
              "offset %.3g m)" % (J, (~soil).sum(), d[~soil].max()))

s2 = build(["particles.jitter=%g" % J, "particles.jitter_seed=3"], ranks=2)
rep.check(np.array_equal(s2["gid"], s1["gid"]) and np.array_equal(s2["position"], s1["position"]),
          "jitter %g: 2 ranks build the 1-rank scene bit for bit" % J)
s3 = build(["particles.jitter=%g" % J, "particles.jitter_seed=4"])
soil = s0["kind"] == 0
rep.check(not np.any(np.all(s3["position"][soil] == s1["position"][soil], axis=1)),
          "jitter %g: seed 4 moves every soil particle elsewhere than seed 3" % J)
rep.finish()
