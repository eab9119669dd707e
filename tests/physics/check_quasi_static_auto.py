"""[run] quasi_static = auto (src/config/quasi_static.c): the loading chosen
from the scene's own scales, checked against the formulas computed here
from the INI's geometry (docs/performance.md#quasi-static-auto):

  H = soil thickness (the regions' vertical extent), p = rho g H,
  E = p / strain (never above the file's E),
  V = min(sqrt(kinetic) p / sqrt(rho E), inertial H sqrt(p / rho) / dx).

On the quick taper with the paper's E = 5 MPa: the printed choice, the
resolved config of a short run (young and the mobile wall's velocity
within 1e-12), the snapshot attribute that keeps it, the reload of that
config changing nothing (a restart needs the same bits), the inertial
bound when its target is the lower, a scene without a mobile wall (E
only), and the refusal without gravity (file:line message, exit 2)."""
import math
import os
import re
import sys
import tempfile

import h5py

import isolated
import scenelib

exe = sys.argv[1]
scene = os.path.join(scenelib.ROOT, "config", "taper_sand_quick.ini")
rep = scenelib.Report("quasi-static-auto")
paperE = ["--set", "run.quasi_static=auto", "--set", "material.quartz_sand.young=5e6"]


def sandsph(*args):
    r = isolated.run([exe] + list(args), env=dict(scenelib.ENV, OMP_NUM_THREADS="1"),
                     capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def number(pattern, text):
    m = re.search(pattern, text)
    return float(m.group(1)) if m else float("nan")


# the scene's scales, from taper_sand_quick.ini: sand box y 0.0075..0.0425,
# the wedge's top vertex at y 0.060133; Table 1 sand
rho, g, dx = 1560.0, 9.81, 0.0025
H = 0.060133 - 0.0075
p = rho * g * H
E = p / 0.004
V = min(math.sqrt(0.2) * p / math.sqrt(rho * E), 0.003 * H * math.sqrt(p / rho) / dx)

rc, text = sandsph("check", scene, *paperE)
print(text)
rep.check(rc == 0, "check exits 0 (%d)" % rc)
rep.check(abs(number(r"thickness H = ([0-9.e+-]+) m", text) / H - 1) < 1e-3,
          "H printed %.5g m (expected %.5g)" % (number(r"thickness H = ([0-9.e+-]+) m", text), H))
Ep = number(r"E 5e\+06 -> ([0-9.e+-]+) Pa", text)
Vp = number(r"V 0.02 -> ([0-9.e+-]+) m/s", text)
rep.check(abs(Ep / E - 1) < 1e-3, "E printed %.5g Pa (expected rho g H / 0.004 = %.5g)" % (Ep, E))
rep.check(abs(Vp / V - 1) < 1e-3 and "set by the kinetic target" in text,
          "V printed %.5g m/s, kinetic bound (expected %.5g)" % (Vp, V))

out = tempfile.mkdtemp(prefix="sandsph-test-")
rc, text = sandsph("run", scene, *paperE, "--set", "geostatic.enabled=false", "--max-steps", "20",
                   "--output", out, "--force", "--quiet")
rep.check(rc == 0, "a 20-step run exits 0 (%d)" % rc)
resolved = open(os.path.join(out, "config.ini")).read()
young = number(r"\nyoung = ([0-9.e+-]+)", resolved)
vel = re.findall(r"\nvelocity = (\S+) (\S+)", resolved)
vmob = max(abs(float(a)) for a, b in vel)
rep.check(abs(young / E - 1) < 1e-12 and abs(vmob / V - 1) < 1e-12,
          "resolved config: young %.12g (%.12g), mobile wall %.12g m/s (%.12g)" % (young, E, vmob, V))
with h5py.File(scenelib.snapshots(out)[0], "r") as f:
    attr = f.attrs["config"]
    attr = attr.decode() if isinstance(attr, bytes) else str(attr)
rep.check("; quasi_static = auto: soil thickness" in attr and "quasi_static = auto" in attr and ("young = %s" % resolved.split("\nyoung = ")[1].split()[0]) in attr,
          "the snapshot's config attribute keeps the choice")
rc, text = sandsph("check", os.path.join(out, "config.ini"))
rep.check(rc == 0 and text.count("(x 1)") == 2,
          "the resolved config reloads unchanged: E and V factors x 1 (%s)" %
          ", ".join(re.findall(r"\(x [^)]*\)", text)))

Vi = 0.0002 * H * math.sqrt(p / rho) / dx
rc, text = sandsph("check", scene, *paperE, "--set", "run.quasi_static_inertial=0.0002")
Vpi = number(r"V 0.02 -> ([0-9.e+-]+) m/s", text)
rep.check(rc == 0 and "set by the inertial target" in text and abs(Vpi / Vi - 1) < 1e-3,
          "inertial target 2e-4: V %.5g m/s, inertial bound (expected %.5g)" % (Vpi, Vi))

tilt = os.path.join(scenelib.HERE, "tilting_table.ini")
rc, text = sandsph("check", tilt, "--set", "run.quasi_static=auto")
rep.check(rc == 0 and "no mobile wall" in text, "no mobile wall: E chosen, speeds unchanged")

rc, text = sandsph("check", scene, *paperE, "--set", "gravity.magnitude=0")
print(text)
rep.check(rc == 2 and re.search(r"\[run\] quasi_static: auto .* needs gravity", text) is not None,
          "gravity 0: refused with a message, exit %d" % rc)
rep.finish()
