"""Sand heap: a cohesionless pile (phi = 32, psi = 0, plane-strain match)
built at 45 degrees on a rough base collapses (undamped, 0.5 s). Each
flank must end between 23 and 27 deg:
  - upper bound: a cohesionless slope of this material cannot stand
    steeper than its band friction phi* = atan(sqrt(3) tan(phi)/sqrt(3 +
    4 tan^2 phi)) = 26.87 deg (docs/theory.md, "What the model delivers";
    check_tilting_table.py measures it on the tilting table);
  - lower bound: the dynamic runout flattens the flanks below phi*:
    measured 25.13 (left) / 24.82 (right) deg (2026-12-22, this scene),
    so 25 +- 2 deg.
A friction of 40 deg gives 29.24 / 31.80 deg and fails, so does 35 deg
(28.43 / 27.76); the scatter of one flank is a few degrees (friction 30:
30.01 / 21.41, friction 28: 24.75 / 26.11), so the method does not resolve
phi better than that. Known weakness, measured and asserted loosely: the
surface layer (about the top 2h) keeps creeping down the flank at 1-2 cm/s
after 0.5 s (docs/validation.md), so "settled" is rms |v| < 1 cm/s.
The flank slope is the least-squares line through the surface envelope
between 25% and 75% of the heap height, on each side of the crest."""
import sys

import numpy as np

import scenelib
from sandsph.analysis.surface import column_tops

exe = sys.argv[1]
scene = scenelib.os.path.join(scenelib.HERE, "heap.ini")
rep = scenelib.Report("heap")
phi, dx, base = 32.0, 0.0025, 0.0075
out = scenelib.run(exe, scene)
snaps = scenelib.snapshots(out)
first, last = scenelib.load(snaps[0]), scenelib.load(snaps[-1])
soil = last["kind"] == 0
x, y = last["position"][soil, 0], last["position"][soil, 1]
xs, ts = column_tops(x, y, dx)
H = ts.max() - base
crest = xs[np.argmax(ts)]
t = np.tan(np.radians(phi))
phi_star = np.degrees(np.arctan(np.sqrt(3.0) * t / np.sqrt(3.0 + 4.0 * t * t)))
lo, hi = 23.0, 27.0  # measured 25.13 / 24.82 +- 2; hi is phi* = 26.87 rounded up
for side, sel in (("left", xs < crest), ("right", xs > crest)):
    w = sel & (ts - base > 0.25 * H) & (ts - base < 0.75 * H)
    a = abs(np.degrees(np.arctan(np.polyfit(xs[w], ts[w], 1)[0]))) if w.sum() >= 2 else np.nan
    rep.check(w.sum() >= 3 and lo <= a <= hi,
              "%s flank slope %.2f deg in [%.0f, %.0f] deg (band friction phi* %.2f; %d surface bins)"
              % (side, a, lo, hi, phi_star, w.sum()))
v = np.sqrt((last["velocity"][soil] ** 2).sum(1).mean())
rep.check(v < 1e-2, "the heap has (nearly) settled: rms |v| = %.3g m/s (< 1e-2)" % v)
rep.finish()
