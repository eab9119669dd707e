"""Flat elastic layer, [geostatic] method = implicit, on 1 and 2 ranks.

The implicit stage solves the discrete elastic equilibrium of the explicit
SPH scheme, so right after it: sigma_yy = rho g depth and sigma_xx/sigma_yy
= nu/(1-nu) away from the walls and the free surface (and sigma_zz =
nu (sigma_xx + sigma_yy), plane strain), the explicit scheme
starts at rest (tiny residual acceleration, nothing moves in 200 push
steps), and 1 and 2 ranks give the same stresses to the solver tolerance.

sigma_yy: 1% at h = 1.5 spacing. At the default h = 1.3 spacing the
Wendland C2 lattice moment sum V x_ba (x) gradW is 0.974 instead of 1
(tests/physics/check_elastic_layer.py), so the discrete equilibrium has a
2.6% steeper stress gradient: there 3.5% is asserted and the value printed.
"""
import os
import sys

import numpy as np

import geolib

exe = sys.argv[1]
scene = os.path.join(geolib.HERE, "implicit_layer.ini")
rep = geolib.Report("geostatic-implicit-layer")
rho, g, nu, dx = 1560.0, 9.81, 0.3, 0.0025
k0 = nu / (1 - nu)
for h_ratio, tol in ((1.5, 0.01), (1.3, 0.035)):
    sets = ["kernel.h_over_spacing=%g" % h_ratio]
    res = {}
    for ranks in (1, 2):
        out, log = geolib.run(exe, scene, sets=sets, ranks=ranks, max_steps=200)
        snaps = geolib.snapshots(out)
        res[ranks] = (geolib.load(snaps[0]), geolib.load(snaps[-1]), geolib.start_residual(log))
    first, last, (_, wall, a_rms, a_max) = res[1]
    soil = first["kind"] == 0
    x = first["position"]
    top = x[soil, 1].max() + 0.5 * dx
    m = soil & (x[:, 0] > 0.03) & (x[:, 0] < 0.12) & (x[:, 1] < top - 2 * 1.3 * dx)
    depth = top - x[m, 1]
    syy, sxx = first["stress"][m, 1], first["stress"][m, 0]
    err = np.abs(syy / (-rho * g * depth) - 1).max()
    kerr = np.abs(sxx / syy / k0 - 1).max()
    rep.check(err < tol, "h=%.1f dx: max |sigma_yy/(rho g d) - 1| = %.4f (tol %.3f) over %d "
              "particles" % (h_ratio, err, tol, m.sum()))
    rep.check(kerr < 0.02, "h=%.1f dx: max |(sxx/syy)/(nu/(1-nu)) - 1| = %.4f (tol 0.02)"
              % (h_ratio, kerr))
    # plane strain, eps_zz = 0: sigma_zz = nu (sigma_xx + sigma_yy), which the stage's
    # update keeps exactly from the zero start (up to rounding; 1e-6 relative asserted)
    szz = first["stress"][m, 2]
    zerr = np.abs(szz / (nu * (sxx + syy)) - 1).max()
    rep.check(zerr < 1e-6, "h=%.1f dx: max |sigma_zz/(nu (sxx + syy)) - 1| = %.2g (tol 1e-6)"
              % (h_ratio, zerr))
    rep.check(a_rms < 1e-6 and a_max < 1e-5,
              "h=%.1f dx: residual acceleration at the start of the push rms %.3g g (< 1e-6), "
              "max %.3g g (< 1e-5); implicit stage %.2f s" % (h_ratio, a_rms, a_max, wall))
    disp = np.abs(last["position"][soil] - first["position"][soil]).max()
    vmax = np.abs(last["velocity"][soil]).max()
    rep.check(disp < 1e-6 * dx and vmax < 1e-6,
              "h=%.1f dx: at rest after %d push steps: max displacement %.3g spacing "
              "(< 1e-6), max |v| %.3g m/s (< 1e-6)" % (h_ratio, last["attrs"]["step"] -
                                                      first["attrs"]["step"], disp / dx, vmax))
    two = res[2][0]
    scale = np.abs(first["stress"][soil]).max()
    diff = np.abs(two["stress"][soil] - first["stress"][soil]).max() / scale
    rep.check(two["gid"].size == first["gid"].size and diff < 1e-5,
              "h=%.1f dx: 1 and 2 ranks: max stress difference %.3g of max |sigma| "
              "(< 1e-5; each solve stops at a relative residual <= 1e-7 x g/|a|)"
              % (h_ratio, diff))
rep.finish()
