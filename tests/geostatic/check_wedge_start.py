"""Stable wedge (config/stable_wedge_quick.ini): how quietly the push starts
after the geostatic stage, implicit against k0 (and damped as reference).

Asserted for method = implicit (defaults: up to 20 solves, 200 settle steps):
 - the explicit scheme at rest starts with an rms residual acceleration
   below 0.02 g (one evaluation of the explicit rates, printed by sandsph);
 - with the walls held at rest, 200 explicit steps after the stage stay
   below a kinetic energy of 1e-8 M g H (no stress wave; k0 gives about
   6e-8 and damped about 1e-9 here), and below k0 / 5;
 - with the push (the wall ramps up from rest), the kinetic energy after
   200 steps is within 10% of that after the damped stage: the motion is
   the push, not a wave.
The wedge is sand (phi = 32 deg, c = 10 Pa): its elastic solution is
outside the Drucker-Prager cone in two thirds of the particles, so the
implicit stage ends on the initial-stiffness corrections and the settle
(docs/geostatic.md)."""
import os
import sys

import geolib

exe = sys.argv[1]
scene = os.path.join(geolib.ROOT, "config", "stable_wedge_quick.ini")
rep = geolib.Report("geostatic-wedge-start")
common = ["output.series_interval=10", "output.snapshot_shortening=0",
          "output.snapshot_geostatic=false"]
at_rest = ["wall.mobile.velocity=0 0", "run.shortening=0", "run.max_steps=200"]


def kinetic(method, extra):
    out, log = geolib.run(exe, scene, sets=["geostatic.method=" + method] + common + extra,
                          max_steps=200)
    s = geolib.series(out)
    push = s["stage"] == 1
    mgh = s["mass"][push][0] * 9.81 * 0.04  # wedge height 4 cm
    return geolib.start_residual(log), s["kinetic"][push].max() / mgh, s["kinetic"][push][-1]


res = {}
for m in ("implicit", "k0", "damped"):
    res[m] = (kinetic(m, at_rest), kinetic(m, []))
    (_, wall, a_rms, a_max), ke_rest, _ = res[m][0]
    print("%s: stage %.2f s; push starts with rms %.3g g, max %.3g g; walls at rest: max "
          "kinetic %.3g M g H over 200 steps; with the push: kinetic %.4g J/m after 200 steps"
          % (m, wall, a_rms, a_max, ke_rest, res[m][1][2]))
(_, _, a_rms, a_max), ke_i, _ = res["implicit"][0]
ke_k0 = res["k0"][0][1]
rep.check(a_rms < 0.02, "implicit: rms residual acceleration at the start %.3g g (< 0.02 g; "
          "k0 %.3g g, damped %.3g g)" % (a_rms, res["k0"][0][0][2], res["damped"][0][0][2]))
rep.check(ke_i < 1e-8 and ke_i < ke_k0 / 5,
          "implicit, walls at rest: max kinetic energy over 200 steps %.3g M g H (< 1e-8 and "
          "< k0/5 = %.3g)" % (ke_i, ke_k0 / 5))
ke_push_i, ke_push_d = res["implicit"][1][2], res["damped"][1][2]
rep.check(abs(ke_push_i / ke_push_d - 1) < 0.1,
          "implicit, pushing: kinetic energy after 200 steps %.4g J/m, %+.1f%% of the damped "
          "start (within 10%%; k0 %+.1f%%)" % (ke_push_i, 100 * (ke_push_i / ke_push_d - 1),
                                              100 * (res["k0"][1][2] / ke_push_d - 1)))
rep.finish()
