"""The extension scenes run and their summaries report normal faults
(issue 27): config/extension_quick.ini (a receding wall) and
config/extension_sheet_quick.ini (a basal sheet pulled from under part of
the sand) on 2 ranks, 2 cm of extension, then tools/summary.py.

Windows (phi 32, psi 0: Coulomb 61, Arthur 53, Roscoe 45 deg, sigma_1
vertical; sandsph.analysis.normal_faults):
- every fault dips, when it first reaches the surface, between Roscoe
  - 5 deg (a band on a 2.5 mm lattice through a 3 cm pack is fitted
  within about 2-5 deg) and Coulomb: [40, 61]. Measured (d7dc393 + this
  change, 2 ranks): receding wall 45.4; sheet 48.9 (away) and 50.1
  (towards), the issue's 49-50 found by hand;
- the fault pattern of the accumulated plastic strain at the end has
  flattened (the hanging walls rotate, the collapse slope by the receding
  wall is part of it): dips in [25, 50]; measured 34 (receding wall),
  38 and 34 (sheet), the issue's 30-35;
- every fault at the end has its hanging wall down: throw > 1 mm
  (measured 5-6 mm after 2 cm);
- the sheet scene: a fault dipping towards and one away from the
  receding wall bound a graben whose width lies between 2 H / tan(Coulomb)
  = 4.2 cm (H = 3.75 cm, the sand on the sheet) and 2 H / tan(40) + the
  extension = 10.9 cm; measured 8.2 cm;
- the summary table says why the wedge measures do not apply and prints
  no wedge height or thrust lines.

    check_extension_scenes.py SANDSPH_EXE CONFIG_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import synth
import scenelib

exe, cfg_dir = sys.argv[1], sys.argv[2]
rep = synth.Report("extension-scenes")
tmp = tempfile.mkdtemp(prefix="sandsph-extension-scenes-")
FIRST, FINAL = (40.0, 61.0), (25.0, 50.0)
H = 0.0375

for name in ("extension_quick", "extension_sheet_quick"):
    t0 = time.time()
    out = scenelib.run(exe, os.path.join(cfg_dir, name + ".ini"), ranks=2,
                       out=os.path.join(tmp, name))
    r = subprocess.run([sys.executable, os.path.join(synth.ROOT, "tools", "summary.py"), out],
                       capture_output=True, text=True)
    print(r.stdout, r.stderr)
    with open(os.path.join(out, "summary.json")) as fh:
        res = json.load(fh).get("result", {})
    formed, faults = res.get("faults_formed") or [], res.get("faults") or []
    rep.check(r.returncode == 0 and res.get("mode") == "extension" and formed and faults,
              "%s: run and summary in %.0f s: mode %s, %d faults formed, %d at the end"
              % (name, time.time() - t0, res.get("mode"), len(formed), len(faults)))
    first = [f["dip_top"] for f in formed if f["extension"] < 0.01]
    rep.check(first and all(FIRST[0] <= d <= FIRST[1] for d in first),
              "%s: first dips %s within [%g, %g] (Roscoe - 5, Coulomb)" % (name, first, *FIRST))
    rep.check(all(FINAL[0] <= f["dip"] <= FINAL[1] for f in faults),
              "%s: dips at the end %s within [%g, %g]" % (name, [f["dip"] for f in faults], *FINAL))
    rep.check(all(f["throw"] > 0.001 for f in faults),
              "%s: throws %s mm, hanging walls down" % (name, [round(1e3 * f["throw"], 1)
                                                            for f in faults]))
    text = r.stdout
    rep.check("not measured because the pusher moves away" in text and "wedge height" not in text
              and "forward thrusts" not in text and "61° / 53° / 45°" in text,
              "%s: the table speaks of extension (no wedge lines)" % name)
    if name == "extension_quick":
        rep.check(any(f["direction"] == "towards" for f in formed),
                  "%s: the first fault dips towards the receding wall" % name)
    else:
        dirs = {f["direction"] for f in faults}
        w = res.get("graben_width") or float("nan")
        lo, hi = 2 * H / 1.804, 2 * H / 0.8391 + 0.02   # tan 61, tan 40
        rep.check(dirs == {"towards", "away"} and lo <= w <= hi,
                  "%s: conjugate faults %s bound a graben %.1f cm wide (window %.1f-%.1f cm)"
                  % (name, sorted(dirs), 100 * w, 100 * lo, 100 * hi))
shutil.rmtree(tmp, ignore_errors=True)
rep.finish()
