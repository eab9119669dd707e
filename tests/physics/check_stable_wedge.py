"""Stable wedge (paper 4.1, Buiter et al. 2016) at quick settings
(config/stable_wedge_quick.ini: 20 deg wedge, phi = 32, c = 10 Pa, E = 0.5
MPa, V = 1 cm/s, 2.5 mm spacing), pushed 1 cm. Critical taper theory says it
is stable (9.77 < 20 < 30.05 deg): it must slide on the base as a rigid
body. Asserted, each against the first snapshot (not the built 20 deg):
  - v_rms / V (paper eq. 16) averaged over the push after the ramp within
    5 % of 1 (measured 0.955; stick-slip range 0.932-0.995): the two rows
    next to the no-slip base shear and move at 0.65 and 0.95 V;
  - the particles above those two rows moved with the wall: the median of
    u_x / (wall's translation) within 1 % of 1 (measured 0.995), its 5th
    percentile above 0.95 (0.965), |u_y| / translation at the 95th
    percentile below 0.1 (0.053);
  - little plastic strain there: the increment of the accumulated plastic
    strain has median < 0.02 (measured 0.0047) and 95th percentile < 0.15
    (0.073), while the basal rows carry the slip (95th percentile ~2);
  - the surface keeps its slope: the line through the particles that
    formed the surface at the start (flank columns between 20 and 80 % of
    its length), fitted at the start and at the end, differ by < 0.3 deg
    (measured: see the printed values). (The toe-to-crest fit of
    tools/analyze_run.py reads 19.87 deg at the start and 19.34 deg at the
    end: the thin toe, mostly basal rows, lags the wedge.)
A too-weak sand (friction 20 deg: the wedge is subcritical and thickens)
or a fast push (V = 10 cm/s) fails these. Extra arguments after the
executable are --set overrides for such a run."""
import sys

import numpy as np

import scenelib
import sandsph.read as sr

exe = sys.argv[1]
extra = sys.argv[2:]
scene = scenelib.os.path.join(scenelib.ROOT, "config", "stable_wedge_quick.ini")
rep = scenelib.Report("stable-wedge")
push, dx, base = 0.01, 0.0025, 0.0075
V = 0.01
for s in extra:
    if s.startswith("wall.mobile.velocity="):
        V = abs(float(s.split("=")[1].split()[0]))
out = scenelib.run(exe, scene, sets=["run.shortening=%g" % push, "output.series_interval=100"] + extra,
                   threads=2)
series = sr.load_series(out)
push_rows = (series["stage"] == 1) & (series["shortening"] > 0.25 * push)
vrms = series["v_rms"][push_rows] / V
rep.check(abs(vrms.mean() - 1.0) < 0.05,
          "mean v_rms / V after %.2g cm: %.4f (1 +- 0.05; stick-slip range %.4f..%.4f, %d rows)"
          % (25 * push, vrms.mean(), vrms.min(), vrms.max(), len(vrms)))
snaps = scenelib.snapshots(out)
first, last = scenelib.load(snaps[0]), scenelib.load(snaps[-1])
soil = first["kind"] == 0
assert np.array_equal(first["gid"], last["gid"])
sh = float(last["attrs"]["shortening"]) - float(first["attrs"]["shortening"])
p0, p1 = first["position"][soil, :2], last["position"][soil, :2]
above = p0[:, 1] > base + 3.0 * dx  # above the three rows next to the base
ux, uy = -(p1[above, 0] - p0[above, 0]) / sh, np.abs(p1[above, 1] - p0[above, 1]) / sh
rep.check(abs(np.median(ux) - 1.0) < 0.01 and np.percentile(ux, 5) > 0.95 and np.percentile(uy, 95) < 0.1,
          "rigid motion above the basal rows (%d particles): u_x / wall's %.2f cm median %.4f (1 +- 0.01), "
          "5th percentile %.4f (> 0.95); |u_y| / it 95th percentile %.4f (< 0.1)"
          % (above.sum(), 100 * sh, np.median(ux), np.percentile(ux, 5), np.percentile(uy, 95)))
dep = (last["plastic_strain"] - first["plastic_strain"])[soil]
rep.check(np.median(dep[above]) < 0.02 and np.percentile(dep[above], 95) < 0.15,
          "plastic strain increment above the basal rows: median %.2e (< 0.02), 95th percentile %.2e "
          "(< 0.15); basal rows 95th percentile %.2f"
          % (np.median(dep[above]), np.percentile(dep[above], 95), np.percentile(dep[~above], 95)))
# the surface particles at the start: the top particle of each lattice column
col = np.round(p0[:, 0] / dx).astype(int)
tops = np.array([np.flatnonzero(col == c)[np.argmax(p0[col == c, 1])] for c in np.unique(col)])
xt = p0[tops, 0]
flank = tops[(xt > xt.min() + 0.2 * np.ptp(xt)) & (xt < xt.min() + 0.8 * np.ptp(xt))]
a0, a1 = (np.degrees(np.arctan(np.polyfit(p[flank, 0], p[flank, 1], 1)[0])) for p in (p0, p1))
rep.check(abs(a1 - a0) < 0.3,
          "slope of the initial surface particles (%d, flank 20-80 %%): %.3f deg at the start, %.3f deg "
          "after %.2f cm (|change| < 0.3 deg)" % (len(flank), a0, a1, 100 * sh))
rep.finish()
