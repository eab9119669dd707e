"""Dilatancy of the Drucker-Prager sand in a scene: the tilting table of
check_tilting_table.py (tilting_table.ini: periodic 2 cm layer, phi = 32,
c = 0, no-slip base, gravity turned from 20 deg at 40 deg/s), the smallest
scene with steady plastic shear, with psi = 11 deg (the appendix's value)
and psi = 0, to t = 0.35 s (the layer slides from tilt ~30 deg).

Theory (docs/theory.md, "What the model delivers"): the flow rule
d^p = lambda (n + alpha_psi/3 I) with alpha_psi = sqrt(6) sin(psi)/sqrt(3 +
sin^2 psi) gives in plane strain (d_zz^p = 0) the in-plane dilatancy
(d1 + d3)/(d1 - d3) = sin(psi) (tests/unit/test_drucker_prager.c checks
the return mapping). The periodic layer shears in simple shear, v_x(y),
v_y(y), d_xx = 0: then sin(psi) = d_yy/sqrt(d_yy^2 + (dv_x/dy)^2), i.e.
dv_y/dy = tan(psi) dv_x/dy. Integrated over the layer (elastic strains
~1e-4 of the plastic ones here): the layer thickens by tan(psi) times the
slip, and its volume grows by dV = L tan(psi) u (L the width, u the slip of
the top against the base).
Checks, over the snapshots with u >= 0.5 mm (u up to 1.5 mm; later the
rows next to the base, which shear most, dilate more than the layer's
mean and the ratio drifts past 5 %):
  - volume (sum of m/rho, the measure of docs/results.md's "+38 %"):
    dV/(L u) within 5 % of tan(psi) = 0.1944 (measured 0.1954-0.1984);
  - the top row's rise over the bottom row against their relative slip
    within 2 % of tan(psi) (measured 0.1933-0.1940);
  - psi = 0: |dV/(L u)| < 0.005 (no plastic volume change; measured 8e-5).
The compression cone's alpha_psi would be 24 % too large, psi read as 0
fails the first check outright."""
import math
import sys

import numpy as np

import scenelib

exe = sys.argv[1]
scene = scenelib.os.path.join(scenelib.HERE, "tilting_table.ini")
rep = scenelib.Report("dilatancy")
d, L = 0.0025, 0.05


def shear_series(out):
    """Per push snapshot: slip u of the top row against the fixed base and
    of the top row against the bottom row (x unwrapped across the period),
    the top row's rise over the bottom row, and the soil volume sum(1/rho)
    relative to the first snapshot (equal masses)."""
    snaps = [scenelib.load(p) for p in scenelib.snapshots(out)]
    snaps = [s for s in snaps if int(s["attrs"].get("stage", 1)) == 1]
    soil = snaps[0]["kind"] == 0
    y0 = snaps[0]["position"][soil, 1]
    top, bot = y0 > y0.max() - 0.5 * d, y0 < y0.min() + 0.5 * d
    v0 = np.sum(1.0 / snaps[0]["density"][soil])
    prev, ux = snaps[0]["position"][soil, 0], np.zeros(int(soil.sum()))
    acc = {k: [] for k in ("u", "u_rel", "rise_rel", "dvol")}
    for s in snaps:
        x, y = s["position"][soil, 0], s["position"][soil, 1]
        step = x - prev
        ux += step - L * np.round(step / L)
        prev = x
        acc["u"].append(ux[top].mean())
        acc["u_rel"].append(ux[top].mean() - ux[bot].mean())
        acc["rise_rel"].append((y[top].mean() - y[bot].mean()) - (y0[top].mean() - y0[bot].mean()))
        acc["dvol"].append(np.sum(1.0 / s["density"][soil]) / v0 - 1.0)
    return {k: np.array(v) for k, v in acc.items()}


H0 = 0.0275 - 0.0075  # the layer's thickness (region.layer box): V0 = L H0
for psi in (11.0, 0.0):
    out = scenelib.run(exe, scene, sets=["material.sand.dilation=%g" % psi, "run.end_time=0.35"])
    ts = shear_series(out)
    sl = ts["u"] >= 5e-4
    if sl.sum() < 5:
        rep.check(False, "psi = %g: the layer slides (%d snapshots with u >= 0.5 mm, max u %.2e m)"
                  % (psi, sl.sum(), ts["u"].max()))
        continue
    dil = ts["dvol"][sl] * H0 / ts["u"][sl]  # dV / (L u)
    tp = math.tan(math.radians(psi))
    if psi > 0.0:
        err = np.abs(dil / tp - 1.0).max()
        rep.check(err < 0.05,
                  "psi = %g: volume change dV/(L u) %.4f..%.4f over %d snapshots (u %.1f..%.1f mm, "
                  "dV/V up to %.2f %%) vs tan(psi) %.4f: max rel. diff %.3f (< 0.05)"
                  % (psi, dil.min(), dil.max(), sl.sum(), 1e3 * ts["u"][sl].min(),
                     1e3 * ts["u"][sl].max(), 100 * ts["dvol"][sl].max(), tp, err))
        rel = ts["rise_rel"][sl] / ts["u_rel"][sl]
        err = np.abs(rel / tp - 1.0).max()
        rep.check(err < 0.02,
                  "psi = %g: top row's rise / slip against the bottom row %.4f..%.4f vs tan(psi) "
                  "%.4f: max rel. diff %.3f (< 0.02)" % (psi, rel.min(), rel.max(), tp, err))
    else:
        rep.check(np.abs(dil).max() < 0.005,
                  "psi = 0: |dV/(L u)| max %.1e over %d snapshots (u up to %.1f mm) (< 0.005: "
                  "no plastic volume change)" % (np.abs(dil).max(), sl.sum(), 1e3 * ts["u"][sl].max()))
rep.finish()
