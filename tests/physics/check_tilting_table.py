"""Tilting table (basal friction of the Adami wall, paper section 3): a
periodic sand layer (phi = 32, psi = 0, c = 0, E = 5 MPa) on the base, gravity
turned from 20 deg at 40 deg/s. While the layer holds, static equilibrium
of an infinite slope gives T/N = tan(alpha) at the base exactly: the
median error must be below 0.3 deg and every snapshot within 1.5 deg
(elastic waves excited by the ramp). Then the layer must slide, and the
limit T/N (sandsph.analysis.basal_friction.tilt_ramp_friction) must be within
0.5 deg of the steady simple-shear limit of the plane-strain
Drucker-Prager match with psi = 0: sigma_zz goes to the in-plane mean,
so tan(phi_b) = alpha_phi / sqrt(2) = sqrt(3) tan(phi) / sqrt(3 + 4 tan^2
phi) = 26.87 deg (measured: 26.87). The no-slip Adami base has no
friction of its own: the layer fails in the soil next to it. With the
Table 1 cohesion (10 Pa) the limit rises by c_b/N, c_b = k/sqrt(2) (check_tilting_table_cohesion.py).
The paper's 0.79 phi = 25.3 deg is not what this boundary gives.
A restart from a checkpoint in the middle of the ramp, into a fresh
directory, must resume there and end with every dataset of every snapshot
and series.csv bit-identical to the uninterrupted run (the tilt follows
the push time; tests/restartcheck.py), and a run on 2 ranks must end
bit-identical."""
import math
import sys

import numpy as np

import restartcheck
import scenelib
from sandsph.analysis.basal_friction import tilt_ramp_friction

exe = sys.argv[1]
scene = scenelib.os.path.join(scenelib.HERE, "tilting_table.ini")
rep = scenelib.Report("tilting-table")
d, base_top = 0.0025, 0.0075
tilt0, rate, tmax = 20.0, 40.0, 38.0
# the run writes checkpoints for the restart below (they change no result)
CK = ["checkpoint.every_steps=15000", "checkpoint.keep=10"]
out = scenelib.run(exe, scene, sets=CK)
ts = scenelib.tilting_table_series(out, d, base_top)
alpha, N, T, vx = ts["alpha"], ts["N"], ts["T"], ts["v_mean"]
# the tilt applied (snapshot attribute) must be the ramp of the config
tilt_err = float(np.max(np.abs(alpha - np.minimum(tilt0 + rate * ts["time"], tmax))))
rep.check(tilt_err < 1e-9, "snapshot gravity_tilt = tilt + tilt_rate t (capped at tilt_max) "
          "to %.1e deg" % tilt_err)
ang = np.degrees(np.arctan2(np.abs(T), N))
static = alpha <= 24.0
err = ang[static] - alpha[static]
rep.check(static.sum() >= 10 and abs(np.median(err)) < 0.3 and np.abs(err).max() < 1.5,
          "static: atan(T/N) - alpha median %.3f deg, max |.| %.3f deg over %d snapshots (< 0.3, < 1.5)"
          % (np.median(err), np.abs(err).max(), static.sum()))
n_ref = N[0] * np.cos(np.radians(alpha)) / math.cos(math.radians(alpha[0]))
rep.check(np.abs(N[static] / n_ref[static] - 1).max() < 0.05,
          "static: N = N0 cos(alpha) / cos(alpha0) within %.3f (< 0.05)"
          % np.abs(N[static] / n_ref[static] - 1).max())
fb, onset, n = tilt_ramp_friction(alpha, N, T, n_ref)
t = math.tan(math.radians(32.0))
lim = math.degrees(math.atan(math.sqrt(3.0) * t / math.sqrt(3.0 + 4.0 * t * t)))
rep.check(np.isfinite(fb) and n >= 5 and abs(fb - lim) < 0.5,
          "limit basal friction %.2f deg (%d sliding snapshots from alpha = %.2f) within 0.5 deg of %.2f"
          % (fb, n, onset, lim))
# a restart in the middle of the ramp resumes it (tests/restartcheck.py):
# every dataset of every snapshot and series.csv bit-identical
cks = scenelib.glob.glob(scenelib.os.path.join(out, "checkpoints", "ckpt_*.h5"))
mid = sorted(cks)[len(cks) // 2] if cks else out
restartcheck.check(rep, "restart in the middle of the ramp", exe,
                   ["run", scene] + [a for s in CK for a in ("--set", s)], out, mid)
a = scenelib.load(scenelib.snapshots(out)[-1])
# the turning gravity follows the push time, the same on every rank
two = scenelib.run(exe, scene, ranks=2)
b = scenelib.load(scenelib.snapshots(two)[-1])
rep.check(all(np.array_equal(a[k], b[k]) for k in ("position", "velocity", "stress")),
          "2 ranks end bit-identical to 1 rank")
rep.check(vx[-1] > 0.02, "the layer slides down the slope at the end: mean v_x %.3f m/s (> 0.02)" % vx[-1])
rep.finish()
