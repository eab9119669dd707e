"""Extension and the analysis of any scene (issue 27) on synthetic data
with known answers:

- the predicted normal-fault dips (sigma_1 vertical): Coulomb 45 + phi/2,
  Roscoe 45 + psi/2, Arthur 45 + (phi + psi)/4, exact;
- the dip direction against the receding wall, the throw of a surface
  step (exact: two lattice rows, 5 mm), the graben between conjugate faults;
- a polygon backstop (no box wall moves) gets a pusher and a slope in its
  summary; a scene where no wall moves says why nothing is measured;
- scene_info: the pusher among every wall kind (polygon, segment, circle),
  named by [analysis] pusher, the experiment (shortening / extension) from
  the pusher's motion relative to the sand, a Coulomb base's phi_b and a
  weak basal material recognised without the name weak_base;
- a synthetic extension run (the sheet scene's config, a flat layer with
  a graben of two straight bands of 55 and 50 deg, its floor two rows
  down): analyze finds mode 'extension', both faults with the right dip
  direction within 3 deg (single bands are found within 2 deg,
  test_thrusts.py; two bands from one root share it in the split, which
  tilts each by up to 2.5 deg: 0.8 and 2.5 measured here), throws of 5 mm
  within 1 mm (the window beside the outcrop may catch half a spacing of
  the band), the graben width within 2 spacings (each outcrop is a band
  end, +-1 band width), and the summary table speaks of extension with no wedge
  lines; the field figure's title says "extension" and keeps the receding
  wall in view.
"""
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

import synth
import sandsph.read as sr
from sandsph.analysis import normal_faults as nf
from sandsph.analysis import scene as sc
from sandsph.analysis.analyze_run import analyze
import sandsph.analysis.summary as su

rep = synth.Report("extension")
D = 0.0025

# ---- predicted dips
p = nf.extension_dips(32.0, 0.0)
q = nf.extension_dips(30.0, 10.0)
rep.check(p == {"coulomb": 61.0, "roscoe": 45.0, "arthur": 53.0}
          and q == {"coulomb": 60.0, "roscoe": 50.0, "arthur": 55.0},
          "Coulomb / Roscoe / Arthur dips for phi 32, psi 0: %s; phi 30, psi 10: %s" % (p, q))

# ---- labels, throw, grabens
fw, bw = dict(vergence="forward", x_top=0.1), dict(vergence="backward", x_top=0.2)
rep.check(nf.dip_direction(fw, 1) == "towards" and nf.dip_direction(bw, 1) == "away"
          and nf.dip_direction(fw, -1) == "away" and nf.dip_direction(bw, -1) == "towards"
          and nf.dip_direction(dict(vergence="flat"), 1) == "flat",
          "a band descending towards the receding wall dips 'towards' it, the other 'away'")
xs = np.arange(0.0, 0.3, D) + 0.5 * D
ts = np.where(xs < 0.1, 0.045, 0.040)
rep.check(abs(nf.throw(fw, (xs, ts), D) - 0.005) < 1e-12
          and abs(nf.throw(dict(vergence="backward", x_top=0.1), (xs, ts), D) + 0.005) < 1e-12,
          "throw of a 5 mm surface step: %.4g m (footwall up), %.4g m for the wrong dip direction"
          % (nf.throw(fw, (xs, ts), D), nf.throw(dict(vergence="backward", x_top=0.1), (xs, ts), D)))
g = nf.grabens([dict(vergence="forward", x_top=0.05), dict(vergence="backward", x_top=0.12),
                dict(vergence="forward", x_top=0.2), dict(vergence="flat", x_top=0.25)])
rep.check(len(g) == 1 and abs(g[0]["width"] - 0.07) < 1e-12 and g[0]["left"] == 0,
          "one graben between the faults dipping towards each other, 7 cm wide: %s" % g)

# ---- scene_info on every wall kind
HEAD = """[run]\nname = t\nshortening = 0.05\n[domain]\nxmin = 0\nxmax = 0.5\nymin = 0\nymax = 0.2
[particles]\nspacing = 0.0025\n[material.sand]\nfriction = 30\n[material.glass]\nfriction = 20
[region.layer]\nmaterial = sand\nshape = box\nbox = 0.01 0.4 0.01 0.05
[wall.base]\nshape = box\nbox = 0 0.5 0 0.01\n"""
PUSHERS = {
    "polygon": "shape = polygon\nvertices = 0.4 0.01  0.45 0.01  0.45 0.08  0.42 0.08\n",
    "segment": "shape = segment\nsegment = 0.4 0.01  0.4 0.09\nside = right\n",
    "circle": "shape = circle\ncentre = 0.43 0.06\nradius = 0.03\n",
}
FACE = {"polygon": 0.4, "segment": 0.4, "circle": 0.4}
for kind, geo in PUSHERS.items():
    for vx, exp in ((-0.01, "shortening"), (0.01, "extension")):
        info = sc.scene_info(sr.parse_config(HEAD + "[wall.push]\n" + geo + "velocity = %g 0\n" % vx))
        rep.check(info["pusher"] == "push" and abs(info["wall_x0"] - FACE[kind]) < 1e-12
                  and info["experiment"] == exp and info["wall_side"] == 1
                  and sc.choose_mode(info, "auto") == ("extension" if exp == "extension" else "single"),
                  "%s pusher moving %+g m/s: found (%s), face x %.3g, %s, mode %s"
                  % (kind, vx, info["pusher_rule"], info["wall_x0"] or math.nan, info["experiment"],
                     sc.choose_mode(info, "auto")))
two = HEAD + "[wall.tall]\nshape = box\nbox = 0.4 0.41 0 0.15\nvelocity = -0.01 0\n" \
    "[wall.short]\nshape = box\nbox = 0.0 0.01 0.01 0.06\nvelocity = 0.01 0\n"
a = sc.scene_info(sr.parse_config(two))
b = sc.scene_info(sr.parse_config(two + "[analysis]\npusher = wall.short\n"))
rep.check(a["pusher"] == "tall" and b["pusher"] == "short" and b["pusher_rule"].startswith("named")
          and b["wall_side"] == -1 and abs(b["wall_x0"] - 0.01) < 1e-12
          and b["experiment"] == "shortening",
          "the tallest mobile wall by default (%s); [analysis] pusher = wall.short names the other "
          "(at x min, face %.3g, moving +x: shortening)" % (a["pusher"], b["wall_x0"]))
for name in ("extension_quick.ini", "extension_sheet_quick.ini"):
    info = sc.scene_info(sr.parse_config(synth.scene_text(name)))
    rep.check(info["experiment"] == "extension" and info["pusher"] == "mobile"
              and sc.choose_mode(info, "auto") == "extension",
              "config/%s: %s by wall.%s, mode %s" % (name, info["experiment"], info["pusher"],
                                                    sc.choose_mode(info, "auto")))
sh = sc.scene_info(sr.parse_config(synth.scene_text("shortening_quick.ini")))
rep.check(sh["experiment"] == "shortening" and sh["pusher"] == "mobile"
          and abs(sh["wall_x0"] - 0.3575) < 1e-12,
          "config/shortening_quick.ini: shortening, wall.mobile, face x 0.3575 (as before)")

# ---- phi_b: a Coulomb base, a weak basal material not called weak_base
cb = sc.scene_info(sr.parse_config(HEAD.replace(
    "box = 0 0.5 0 0.01\n", "box = 0 0.5 0 0.01\nslip = coulomb\nfriction_angle = 15\n"
    "friction_cohesion = 0\n") + "[wall.push]\nshape = box\nbox = 0.4 0.41 0 0.1\nvelocity = -0.01 0\n"))
pb, rule = sc.assumed_phi_b(cb, 30.0)
rep.check(cb["base_wall"] == "base" and pb == 15.0 and "Coulomb base" in rule
          and sc.delivered_phi_b(cb, "sand") == 15.0,
          "Coulomb base wall with friction_angle 15: phi_b %g (%s), delivered %g"
          % (pb, rule, sc.delivered_phi_b(cb, "sand")))
wb = dict(cb, base_material="glass", main_material="sand", walls=[])
pb, rule = sc.assumed_phi_b(wb, 30.0)
rep.check(pb == 20.0 and "glass" in rule,
          "a weaker material on the base (glass, phi 20) sets phi_b %g (%s)" % (pb, rule))

# ---- a synthetic extension run: the sheet scene's config, a graben
tmp = tempfile.mkdtemp(prefix="sandsph-extension-")
cfg = synth.scene_text("extension_sheet_quick.ini")
run = synth.make_run(os.path.join(tmp, "sheet"), cfg)
B, TOP, ROOT_X, DF, DB = 0.0075, 0.045, 0.09, 55.0, 50.0
X, Y = synth.lattice(0.0075, 0.1675, B, TOP, D)
xl = ROOT_X - (TOP - B) / math.tan(math.radians(DF))
xr = ROOT_X + (TOP - B) / math.tan(math.radians(DB))
rng = np.random.default_rng(3)
for k, ext in enumerate((0.0, 0.01)):
    x, y = X.copy(), Y.copy()
    v = np.zeros(len(x))
    if ext > 0:   # the graben floor two rows down, two bands from one root
        keep = ~((x > xl) & (x < xr) & (y > TOP - 0.005))
        x, y = x[keep], y[keep]
        v = np.maximum(synth.band_value(x, y, *synth.band_to_surface(ROOT_X, B, DF, "forward", TOP),
                                        1.2 * D),
                       synth.band_value(x, y, *synth.band_to_surface(ROOT_X, B, DB, "backward", TOP),
                                        1.2 * D))
        v = v * (1 + 0.2 * rng.standard_normal(len(v))) + 0.05 * rng.random(len(v))
    synth.write_snapshot(os.path.join(run, "snap_%05d.h5" % k), x, y, cfg, time=ext / 0.01,
                         shortening=ext, plastic_rate=v, plastic_strain=v)
s = analyze(run, quiet=True)
e = s.get("extension") or {}
f = {x_["direction"]: x_ for x_ in e.get("faults", [])}
print("faults:", e.get("faults"), "grabens:", e.get("grabens"))
rep.check(s["mode"] == "extension" and set(f) == {"towards", "away"},
          "synthetic sheet run: mode %s, faults dipping %s" % (s["mode"], sorted(f)))
if set(f) == {"towards", "away"}:
    rep.check(abs(f["towards"]["dip"] - DF) <= 3.0 and abs(f["away"]["dip"] - DB) <= 3.0,
              "dips %.1f (towards the wall, drawn %g) and %.1f (away, drawn %g)"
              % (f["towards"]["dip"], DF, f["away"]["dip"], DB))
    rep.check(all(abs(f[k_]["throw"] - 0.005) <= 0.001 for k_ in f),
              "throws %.2f / %.2f mm (the graben floor 5 mm down)"
              % (1e3 * f["towards"]["throw"], 1e3 * f["away"]["throw"]))
    gw = (e.get("grabens") or [{}])[0].get("width", math.nan)
    rep.check(abs(gw - (xr - xl)) <= 2 * D, "graben width %.2f cm (drawn %.2f cm)"
              % (100 * gw, 100 * (xr - xl)))
res = su.summarize(run)
text = su.table(res)
print(text)
rep.check("not measured because the pusher moves away" in text and "graben width at the surface" in text
          and "wedge height" not in text and "forward thrusts" not in text
          and "Coulomb / Arthur / Roscoe dips" in text and "61° / 53° / 45°" in text,
          "the summary table speaks of extension: faults, graben, the three dips; no wedge lines")

# ---- a polygon backstop (no box moves): the summary has a pusher and a slope
cfg = synth.scene_text("taper_sand_quick.ini").replace(
    "shape = box\nbox = 0.3575 0.365 0.0 0.12     ; down into the base: no gap at the corner",
    "shape = polygon\nvertices = 0.3575 0.0075  0.365 0.0075  0.365 0.12  0.3575 0.12")
run_p = synth.make_run(os.path.join(tmp, "polygon"), cfg)
for k, alpha in enumerate([20.0, 16.0, 12.0]):
    x, y, _ = synth.single_wedge_particles(alpha, D, wall=0.3575 - 0.01 * k, length=0.2)
    synth.write_snapshot(os.path.join(run_p, "snap_%05d.h5" % k), x, y, cfg, time=0.5 * k,
                         shortening=0.01 * k, plastic_rate=0.01 * np.ones(len(x)))
res = su.summarize(run_p)
text = su.table(res)
rep.check("shape = polygon" in cfg and res.get("pusher") == "mobile"
          and abs(res.get("alpha", 0.0) - 12.0) < 1.0 and "wall.mobile" in text,
          "a polygon backstop: pusher %s (%s), slope %.2f deg (drawn 12 at the end)"
          % (res.get("pusher"), res.get("pusher_rule"), res.get("alpha", math.nan)))
rm = synth.make_run(os.path.join(tmp, "nopusher"), cfg.replace("velocity = -0.02 0", "velocity = 0 0"))
x, y, _ = synth.single_wedge_particles(20.0, D, length=0.2)
synth.write_snapshot(os.path.join(rm, "snap_00000.h5"), x, y, cfg, plastic_rate=np.zeros(len(x)))
text = su.table(su.summarize(rm))
rep.check("not measured because no wall moves" in text,
          "no wall moves: the table says why the slope is not measured")

# ---- the figure: title and crop
import matplotlib  # noqa: E402
matplotlib.use("Agg")
import sandsph.plots.fields as pf  # noqa: E402
snap = sr.load_snapshot(os.path.join(run, "snap_00001.h5"))
lo, hi = pf.view_limits(snap, D)
face = pf.pusher_face_of(snap)
rep.check(pf.experiment_word(snap) == "extension" and face is not None
          and abs(face - 0.1775) < 1e-9 and hi[0] > face,
          "figure: 'after ... of extension', the receding wall's face x %.2f cm in view (to %.2f cm)"
          % (100 * (face or math.nan), 100 * hi[0]))
fig_dir = os.path.join(tmp, "fig")
r = subprocess.run([sys.executable, os.path.join(synth.ROOT, "tools", "plot_run.py"), run, "--all",
                    "--fields", "markers,material", "--no-series", "--out", fig_dir],
                   capture_output=True, text=True)
rep.check(r.returncode == 0 and len(os.listdir(fig_dir)) == 4,
          "plot_run.py --fields markers,material draws the layers and the materials: %s"
          % (r.stderr.strip()[-200:] or sorted(os.listdir(fig_dir))))
rep.finish()
