"""Rotating walls and wall forces (issue 27 items 3 and 4) on
config/rotating_backstop_quick.ini: a 15 x 3 cm sand layer, a base, a
fixed right wall and a backstop turning clockwise at 0.2 rad/s (ramp
0.05 s) about its inner foot (0.0075, 0.0075), 0.6 s.

The scene passes `sandsph check`; without `pivot` it is refused with
file:line before any work.

At the end of the geostatic stage (its last series row, the sand at
rest: the damped relaxation converged, a_rms < force_tol g = 1e-3 g):
- momentum balance: the soil-soil pair terms cancel in pairs, so the
  force of the soil on all walls is M g - sum m a, |sum m a| <= M a_rms
  (Cauchy-Schwarz): sum_w F_y.w = -M g (M g from the row's `mass` column)
  to within 2 a_rms / g of the row (measured 3.8e-4 against 1.8e-3; twice
  the bound: the forces are of the state after the row's step, a_rms of
  the rates before it);
- the base carries the weight but for the side walls' shear (no-slip
  walls hold the layer's edges): F_y.base / (-M g) in [0.95, 1.0005]
  (measured 0.972);
- the horizontal thrust on the fixed right wall against K0 rho g H^2 / 2
  with K0 = nu / (1 - nu) = 0.4286 (nu = 0.3: the damped elastic stage's
  uniaxial-strain state), rho the mean soil density (mass / area), H the
  layer height 3 cm: within 7 % (measured -4.3 %: the no-slip walls'
  shear near the corners, the wall face half a spacing from the lattice's
  last row; a wall stress sigma_xx 10 % low reads -9.1 %), and
  F_x.backstop = -F_x.right within 2 % (the layer is symmetric but for
  the lattice's half-spacing offsets).

The push (walls/motion.c: x = pivot + d + R(theta) (x0 - pivot), theta =
omega (t - T/2) after the ramp):
- every backstop particle in each push snapshot is exactly the rigid
  rotation of its rest position (the geostatic snapshot) to 1e-12
  relative, and its velocity omega ez x r to 1e-12 relative; the base and
  the right wall do not move (bit for bit);
- the backstop loads the sand: at the end the soil pushes it back
  (F_x.backstop < 0, |F_x| more than 5 times its at-rest value: measured
  -36.0 against -2.83 N/m) and its torque about the pivot is > 0, against
  the clockwise turn; the forces on all walls still balance the weight
  (sum F_y = -M g within 3 %: the sand accelerates a little, a_rms up to
  0.2 m/s^2 = 2 % g);
- 2 ranks give the 1-rank final state and series.csv bit for bit;
- a checkpoint / restart in the middle of the rotation continues bit for
  bit (tests/restartcheck.py: every dataset of every snapshot, series.csv).
"""
import math
import os
import subprocess
import sys

import numpy as np

import isolated  # tests/: a private Open MPI session directory per launch
import restartcheck
import scenelib

sys.path.insert(0, os.path.join(scenelib.ROOT, "python"))
from sandsph.read import load_series  # noqa: E402

exe = sys.argv[1]
scene = os.path.join(scenelib.ROOT, "config", "rotating_backstop_quick.ini")
rep = scenelib.Report("rotating-wall")
OMEGA, RAMP, PIVOT = -0.2, 0.05, np.array([0.0075, 0.0075])
NU, H, G = 0.3, 0.03, 9.81

# ---- the scene is accepted, and refused without its pivot -----------------
r = isolated.run([exe, "check", scene], env=scenelib.ENV, stdout=subprocess.PIPE,
                 stderr=subprocess.STDOUT, text=True)
rep.check(r.returncode == 0, "sandsph check %s: exit %d" % (os.path.basename(scene), r.returncode))
bad = os.path.join(scenelib.tempfile.mkdtemp(prefix="sandsph-rot-"), "nopivot.ini")
with open(scene) as f:
    text = f.read()
with open(bad, "w") as f:
    f.write(text.replace("pivot = 0.0075 0.0075", ""))
line = [i + 1 for i, l in enumerate(text.splitlines()) if l.startswith("angular_velocity")][0]
r = isolated.run([exe, "check", bad], env=scenelib.ENV, stdout=subprocess.PIPE,
                 stderr=subprocess.STDOUT, text=True)
rep.check(r.returncode != 0 and ("nopivot.ini:%d:" % line) in r.stdout and "pivot" in r.stdout,
          "without pivot: refused at nopivot.ini:%d (exit %d: %s)"
          % (line, r.returncode, r.stdout.strip().splitlines()[0] if r.stdout.strip() else ""))

# ---- the run, with checkpoints for the restart (they change no result) ----
CK = ["checkpoint.every_time=0.25", "checkpoint.keep=10"]
out = scenelib.run(exe, scene, sets=CK)
ser = load_series(out)
walls = ("base", "backstop", "right")
rep.check(all("F_x.%s" % w in ser.dtype.names and "M.%s" % w in ser.dtype.names for w in walls),
          "series.csv has F_x, F_y, M of every wall")
rep.check(all(np.isfinite(ser["F_x.%s" % w]).all() for w in walls), "every force finite, every row")

# ---- the forces at rest, after the geostatic stage -------------------------
row = ser[(ser["stage"] == 0)][-1]  # the geostatic stage's last row
Mg = row["mass"] * G
fy = sum(row["F_y.%s" % w] for w in walls)
tol = 2 * row["a_rms"] / G
rep.check(row["a_rms"] < 1e-3 * G and abs(fy / -Mg - 1) < tol,
          "at rest: sum of F_y over the walls = %.5f N/m = %.6f (-M g), M g = %.5f N/m "
          "(tolerance 2 a_rms/g = %.2e)" % (fy, fy / -Mg, Mg, tol))
base = row["F_y.base"] / -Mg
rep.check(0.95 <= base <= 1.0005, "at rest: F_y.base = %.6f (-M g) (in [0.95, 1.0005]: the side walls' "
          "shear holds the rest)" % base)
rho = row["mass"] / row["area"]
K0 = NU / (1 - NU)
ref = K0 * rho * G * H * H / 2
fx = row["F_x.right"]
rep.check(abs(fx / ref - 1) < 0.07, "at rest: F_x.right = %.4f N/m against K0 rho g H^2/2 = %.4f N/m "
          "(K0 = nu/(1-nu) = %.4f, rho %.1f): %+.1f %% (< 7 %%)"
          % (fx, ref, K0, rho, 100 * (fx / ref - 1)))
rep.check(abs(row["F_x.backstop"] / -fx - 1) < 0.02, "at rest: F_x.backstop = %.4f N/m = -%.4f F_x.right "
          "(within 2 %%)" % (row["F_x.backstop"], row["F_x.backstop"] / -fx))

# ---- the rigid rotation -----------------------------------------------------
snaps = scenelib.snapshots(out)
rest = scenelib.load(snaps[0])
rx, ry = rest["position"][:, 0], rest["position"][:, 1]
wall = rest["kind"] == 1
bs = wall & (rx < 0.0075) & (ry > 0.0075)
others = wall & ~bs
worst_x = worst_v = 0.0
moved_others = 0
npush = 0
for path in snaps[1:]:
    s = scenelib.load(path)
    if int(s["attrs"].get("stage", 1)) != 1:
        continue
    npush += 1
    t = float(s["attrs"]["time"])
    th = 0.5 * OMEGA * t * t / RAMP if t < RAMP else OMEGA * (t - 0.5 * RAMP)
    om = OMEGA * t / RAMP if t < RAMP else OMEGA
    r0 = rest["position"][bs, :2] - PIVOT
    c, sn = math.cos(th), math.sin(th)
    r_ = np.stack([c * r0[:, 0] - sn * r0[:, 1], sn * r0[:, 0] + c * r0[:, 1]], axis=1)
    x = PIVOT + r_
    v = np.stack([-om * r_[:, 1], om * r_[:, 0]], axis=1)
    worst_x = max(worst_x, np.max(np.abs(s["position"][bs, :2] - x)) / np.max(np.abs(x)))
    worst_v = max(worst_v, np.max(np.abs(s["velocity"][bs, :2] - v)) / np.max(np.abs(v)))
    moved_others += int(np.count_nonzero(s["position"][others] != rest["position"][others]))
rep.check(npush >= 3 and worst_x < 1e-12, "%d backstop particles in %d push snapshots: positions the "
          "rigid rotation of the rest ones to %.1e relative (< 1e-12)" % (bs.sum(), npush, worst_x))
rep.check(npush >= 3 and worst_v < 1e-12, "velocities omega ez x r to %.1e relative (< 1e-12)" % worst_v)
rep.check(moved_others == 0, "base and right wall particles did not move (%d coordinates moved)"
          % moved_others)
push = ser[ser["stage"] == 1]
M = push["M.backstop"]
F = push["F_x.backstop"]
rep.check(M[-1] > 0 and F[-1] < 0 and abs(F[-1]) > 5 * abs(F[0]),
          "the turning backstop loads the sand: at the end F_x.backstop = %.3f N/m (< 0, |.| > 5 x "
          "%.3f at the push start), M.backstop = %.4f N m/m (> 0, against the clockwise turn)"
          % (F[-1], abs(F[0]), M[-1]))
fy_end = sum(push[-1]["F_y.%s" % w] for w in walls) / -Mg
rep.check(abs(fy_end - 1) < 0.03, "at the end the walls still carry the weight: sum F_y = %.4f (-M g) "
          "(within 3 %%)" % fy_end)

# ---- 2 ranks: the same bits, the wall forces of every row included ----------
two = scenelib.run(exe, scene, ranks=2)
a, b = scenelib.load(snaps[-1]), scenelib.load(scenelib.snapshots(two)[-1])
diff = [k for k in a if k != "attrs" and not np.array_equal(a[k], b[k])]
same = open(os.path.join(out, "series.csv")).read() == open(os.path.join(two, "series.csv")).read()
rep.check(not diff and same, "2x1 ranks: final state and series.csv (forces, torques) bit-identical "
          "to 1x1%s" % ("" if not diff else " (differ: %s)" % ", ".join(diff)))

# ---- a restart in the middle of the rotation --------------------------------
cks = scenelib.glob.glob(os.path.join(out, "checkpoints", "ckpt_*.h5"))
mid = sorted(cks)[len(cks) // 2] if cks else out
restartcheck.check(rep, "restart in the middle of the rotation", exe,
                   ["run", scene] + [a for s in CK for a in ("--set", s)], out, mid)
rep.finish()
