"""[geostatic] method = k0 on the flat layer of implicit_layer.ini
(E = 5 MPa, nu = 0.3, rho0 = 1560, c = 1000 Pa: nothing reaches the cone).

The K0 state is a formula (docs/geostatic.md#k0): depth = top + dx/2 - y,
sigma_yy = -rho0 g depth, sigma_xx = sigma_zz = K0 sigma_yy, sigma_xy = 0,
rho = rho0 (1 - tr sigma / (3 K)), K = E / (3 (1 - 2 nu)). With
settle_steps = 0 the snapshot of the stage is that formula, so it is checked
on every soil particle to 1e-12 (round-off; measured: 0 exactly):
  k0 = jaky, friction 30:   K0 = 1 - sin 30 = 0.5 (not 1 - cos 30 = 0.134,
                            not nu/(1-nu): a mixed-up formula shows)
  k0 = elastic:             K0 = nu / (1 - nu) = 0.4286
  jaky on 2 ranks:          bit-identical to 1 rank (the surface is an
                            exact MPI_MAX over strips)
After the default 200 settle steps (damped explicit SPH) the interior, more
than 2 h from the walls, the base and the free surface, keeps the state:
sigma_yy / (rho0 g depth) within 5% (measured 3.1%; the Wendland C2 lattice
moment sum is 0.974, so the discrete equilibrium has a 2.6% steeper
gradient, tests/geostatic/check_implicit_layer.py) and sigma_xx / sigma_yy
within 2% of K0 (measured 0.61%), 1 rank, friction 30, jaky (this build,
2026-12-22, `meson test geostatic-k0-stress`).
"""
import math
import os
import shutil
import sys

import numpy as np

import geolib

exe = sys.argv[1]
scene = os.path.join(geolib.HERE, "implicit_layer.ini")
rep = geolib.Report("geostatic-k0-stress")
rho0, g, young, nu, dx, h = 1560.0, 9.81, 5e6, 0.3, 0.0025, 1.3 * 0.0025
bulk = young / (3 * (1 - 2 * nu))
base_top, wall_in = 0.0075, (0.0075, 0.1425)  # implicit_layer.ini: base and side walls
JAKY = ["geostatic.k0=jaky", "material.elastic.friction=30"]


dirs = []


def stage(sets, ranks=1):
    out, _ = geolib.run(exe, scene, sets=["geostatic.method=k0"] + sets, ranks=ranks)
    dirs.append(out)
    return geolib.load(geolib.snapshots(out)[0])  # the snapshot of the geostatic stage


def errors(s, k0, interior):
    """max relative errors of sigma_yy, sigma_xx/K0, sigma_zz/K0 against
    the K0 column, max |sigma_xy| / max |sigma_yy| and the density error."""
    soil = s["kind"] == 0
    x = s["position"]
    top = x[soil, 1].max() + 0.5 * dx
    m = soil
    if interior:
        m = m & (x[:, 0] > wall_in[0] + 2 * h) & (x[:, 0] < wall_in[1] - 2 * h) & \
            (x[:, 1] > base_top + 2 * h) & (x[:, 1] < top - 2 * h)
    sv = -rho0 * g * (top - x[m, 1])
    sig = s["stress"][m]
    tr = sig[:, 0] + sig[:, 1] + sig[:, 2]
    return (m.sum(), np.abs(sig[:, 1] / sv - 1).max(), np.abs(sig[:, 0] / (k0 * sig[:, 1]) - 1).max(),
            np.abs(sig[:, 2] / (k0 * sig[:, 1]) - 1).max(), np.abs(sig[:, 3]).max() / np.abs(sv).max(),
            np.abs(s["density"][m] / (rho0 * (1 - tr / (3 * bulk))) - 1).max())


exact = {}
for name, sets, k0 in (("jaky (friction 30)", JAKY, 1 - math.sin(math.radians(30))),
                       ("elastic", ["geostatic.k0=elastic"], nu / (1 - nu))):
    s = stage(sets + ["geostatic.settle_steps=0"])
    exact[name] = s
    n, e_v, e_x, e_z, e_xy, e_rho = errors(s, k0, interior=False)
    worst = max(e_v, e_x, e_z, e_xy, e_rho)
    rep.check(n > 600 and worst < 1e-12,
              "k0 = %s, settle_steps = 0, all %d soil particles: sigma_yy = -rho0 g depth (err %.2g), "
              "sigma_xx = sigma_zz = %.4f sigma_yy (err %.2g, %.2g), sigma_xy = 0 (%.2g of sigma_v), "
              "rho = rho0 (1 - tr sigma/3K) (err %.2g); tol 1e-12" % (name, n, e_v, k0, e_x, e_z, e_xy, e_rho))

two = stage(JAKY + ["geostatic.settle_steps=0"], ranks=2)
one = exact["jaky (friction 30)"]
diff = [k for k in ("stress", "density", "position") if not np.array_equal(one[k], two[k])]
rep.check(one["gid"].size == two["gid"].size and not diff,
          "k0 = jaky on 2 ranks: stress, density, position bit-identical to 1 rank%s"
          % ("" if not diff else " (differ: %s)" % ", ".join(diff)))

k0 = 1 - math.sin(math.radians(30))
s = stage(JAKY + ["geostatic.settle_steps=200"])  # the default (the .ini has 0)
n, e_v, e_x, e_z, e_xy, e_rho = errors(s, k0, interior=True)
rep.check(n > 150 and e_v < 0.05 and e_x < 0.02,
          "k0 = jaky, after the default 200 settle steps, %d interior particles (> 2h from walls, "
          "base, surface): |sigma_yy/(rho0 g depth) - 1| = %.4f (tol 0.05), |sigma_xx/(K0 sigma_yy) - 1| "
          "= %.4f (tol 0.02)" % (n, e_v, e_x))
if rep.failed == 0:
    for d in dirs:
        shutil.rmtree(d, ignore_errors=True)
rep.finish()
