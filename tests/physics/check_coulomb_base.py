"""Coulomb base (walls/condition_coulomb.c) on the tilting table of
check_tilting_table.py: the periodic 2 cm sand layer (phi = 32, psi = 0,
c = 0) on a base with slip = coulomb, gravity turned at 40 deg/s.

Theory: an infinite layer on a base of friction phi_b holds while
tan(alpha) < tan(phi_b) (static equilibrium: T/N = tan(alpha) at the
base); past it the layer slides as a rigid block, with T/N = tan(phi_b) at
every depth (a = g (sin alpha - tan(phi_b) cos alpha) and tau(z) = tan(phi_b)
sigma_n(z)), and it keeps sliding on the base at any tilt, also past the
soil's own band friction (26.87 deg for the paper's Drucker-Prager match,
check_tilting_table.py), because the soil is never loaded beyond tan(phi_b).

Checked, for phi_b = 20 deg (tilt 14 -> 24 deg at 20 deg/s) and 25.3 deg
(the paper's phi_b, tilt 15 -> 33 deg at 40 deg/s):
  - static: atan(T/N) - alpha median below 0.3 deg, every snapshot within
    1.5 deg (as for the no-slip base);
  - limit: the sliding friction within 0.5 deg of phi_b;
  - block slide: at the end the bottom row moves at > 0.9 of the top's
    speed (the no-slip base: the bottom rows stay, the layer shears inside);
and the 25.3 deg run on 2 ranks ends bit-identical to 1 rank.
The slower ramp at 20 deg: at 40 deg/s the onset of sliding, 7 deg below
the soil's band friction, rings the layer, whose upper rows reach their
own yield for ~0.1 s and lift the sliding friction to 21.4 deg; at 20 deg/s
the rows carry 19-21 deg (alternating by row, a lattice effect)."""
import sys

import numpy as np

import scenelib
from sandsph.analysis.basal_friction import tilt_ramp_friction

exe = sys.argv[1]
scene = scenelib.os.path.join(scenelib.HERE, "tilting_table.ini")
rep = scenelib.Report("coulomb-base")
d, base_top = 0.0025, 0.0075


def measure(out):
    ts = scenelib.tilting_table_series(out, d, base_top)
    return ts["alpha"], ts["N"], ts["T"], ts["v_bottom"], ts["v_top"]


last = {}
for phib, tilt0, rate, end in ((20.0, 14.0, 20.0, 0.5), (25.3, 15.0, 40.0, 0.45)):
    sets = ["wall.base.slip=coulomb", "wall.base.friction_angle=%g" % phib,
            "gravity.tilt=%g" % tilt0, "gravity.tilt_rate=%g" % rate, "run.end_time=%g" % end]
    out = scenelib.run(exe, scene, sets=sets)
    alpha, N, T, bot, top = measure(out)
    ang = np.degrees(np.arctan2(np.abs(T), N))
    static = alpha <= phib - 1.0
    err = ang[static] - alpha[static]
    rep.check(static.sum() >= 10 and abs(np.median(err)) < 0.3 and np.abs(err).max() < 1.5,
              "phi_b %.1f: static atan(T/N) - alpha median %.3f deg, max |.| %.3f deg over %d "
              "snapshots (< 0.3, < 1.5)" % (phib, np.median(err), np.abs(err).max(), static.sum()))
    n_ref = N[0] * np.cos(np.radians(alpha)) / np.cos(np.radians(alpha[0]))
    fb, onset, n = tilt_ramp_friction(alpha, N, T, n_ref)
    rep.check(np.isfinite(fb) and n >= 5 and abs(fb - phib) < 0.5,
              "phi_b %.1f: sliding friction %.2f deg (%d snapshots from alpha = %.2f) within 0.5 deg"
              % (phib, fb, n, onset))
    rep.check(top[-1] > 0.02 and bot[-1] > 0.9 * top[-1],
              "phi_b %.1f: block slide at alpha = %.1f: bottom row %.4f m/s, top %.4f m/s (> 0.9)"
              % (phib, alpha[-1], bot[-1], top[-1]))
    last = {"sets": sets, "out": out}
two = scenelib.run(exe, scene, sets=last["sets"], ranks=2)
a, b = (scenelib.load(scenelib.snapshots(o)[-1]) for o in (last["out"], two))
rep.check(all(np.array_equal(a[k], b[k]) for k in ("position", "velocity", "stress")),
          "phi_b 25.3: 2 ranks end bit-identical to 1 rank")
rep.finish()
