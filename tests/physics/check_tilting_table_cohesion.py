"""Tilting table with cohesion: the scene of check_tilting_table.py
(tilting_table.ini: periodic 2 cm layer, phi = 32, psi = 0, no-slip base,
gravity turned from 20 deg at 40 deg/s) with c = 10 Pa (Table 1) and 30 Pa.

Theory (docs/theory.md, "What the model delivers"): once the layer slides it
flows on a band along the base in steady simple shear with psi = 0, so
s_zz = 0, ||s|| = sqrt(2) R and F = 0 gives the band's shear stress
R = k/sqrt(2) + (alpha_phi/sqrt(2)) N. With the plane-strain match
(alpha_phi, k from phi and c) the base carries

    T = c_b + N tan(phi_b),  tan(phi_b) = sqrt(3) tan(phi)/sqrt(3 + 4 tan^2 phi),
                             c_b = k/sqrt(2) = sqrt(3) c/sqrt(3 + 4 tan^2 phi),

i.e. the limit friction T/N = tan(phi_b) + c_b/N: c_b = 0.811 c at
phi = 32, not c (docs/results.md said "about c/N").
Checks, on every snapshot of the sliding run that tilt_ramp_friction picks
(N falls there with cos(tilt), so c_b/N is seen at several N):
  - atan(T/N) within 0.15 deg of atan(tan(phi_b) + c_b/N) (measured:
    0.01 deg at c = 10 and 30 Pa; a cohesion term 1.15x off moves it by
    0.3 deg at c = 10 Pa and 0.8 deg at c = 30 Pa);
  - the intercept of a straight-line fit T(N) over those snapshots within
    5 % of c_b, its slope within 0.005 of tan(phi_b) (measured: 1.6 % and
    0.0012 at c = 10 Pa, 0.9 % and 0.0012 at 30 Pa);
  - the limit itself rose above the c = 0 value 26.87 deg by more than half
    the prediction (the layer did not slide before the cohesion was felt)."""
import math
import sys

import numpy as np

import scenelib
from sandsph.analysis.basal_friction import tilt_ramp_friction

exe = sys.argv[1]
scene = scenelib.os.path.join(scenelib.HERE, "tilting_table.ini")
rep = scenelib.Report("tilting-table-cohesion")
d, base_top, phi = 0.0025, 0.0075, 32.0
t = math.tan(math.radians(phi))
tan_b = math.sqrt(3.0) * t / math.sqrt(3.0 + 4.0 * t * t)
for c in (10.0, 30.0):
    c_b = math.sqrt(3.0) * c / math.sqrt(3.0 + 4.0 * t * t)
    out = scenelib.run(exe, scene, sets=["material.sand.cohesion=%g" % c])
    ts = scenelib.tilting_table_series(out, d, base_top)
    A, N, T = ts["alpha"], ts["N"], np.abs(ts["T"])
    n_ref = N[0] * np.cos(np.radians(A)) / math.cos(math.radians(A[0]))
    # only snapshots where the layer slides (mean v_x > 1 mm/s): at c = 30 Pa
    # the layer creeps at tilt 24-28 deg (v < 0.3 mm/s) with T/N below
    # tan(tilt), a run that is not the limit
    moving = ts["v_mean"] > 1e-3
    A, N, T, n_ref = A[moving], N[moving], T[moving], n_ref[moving]
    fb, onset, n = tilt_ramp_friction(A, N, T, n_ref)
    if not (np.isfinite(fb) and n >= 5):
        rep.check(False, "c = %g Pa: the layer slides (%d sliding snapshots)" % (c, n))
        continue
    i0 = int(np.flatnonzero(A == onset)[0])
    run = slice(i0, i0 + n)
    meas = np.degrees(np.arctan2(T[run], N[run]))
    pred = np.degrees(np.arctan(tan_b + c_b / N[run]))
    err = np.abs(meas - pred).max()
    rep.check(err < 0.15,
              "c = %g Pa: limit atan(T/N) %.2f..%.2f deg over %d snapshots (N %.0f..%.0f Pa) "
              "vs atan(tan phi_b + c_b/N), c_b = %.2f Pa: max |diff| %.3f deg (< 0.15)"
              % (c, meas.min(), meas.max(), n, N[run].max(), N[run].min(), c_b, err))
    slope, icpt = np.polyfit(N[run], T[run], 1)
    rep.check(abs(icpt / c_b - 1.0) < 0.05 and abs(slope - tan_b) < 0.005,
              "c = %g Pa: fit T = %.2f Pa + %.4f N; theory c_b = %.2f Pa (5 %%), "
              "tan phi_b = %.4f (0.005)" % (c, icpt, slope, c_b, tan_b))
    rise = fb - math.degrees(math.atan(tan_b))
    want = float(np.median(pred)) - math.degrees(math.atan(tan_b))
    rep.check(rise > 0.5 * want,
              "c = %g Pa: limit %.2f deg, %.2f deg above c = 0 (predicted +%.2f)"
              % (c, fb, rise, want))
rep.finish()
