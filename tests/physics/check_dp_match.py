"""Element test of the discrete material: what the Drucker-Prager sand
delivers against what is set, on the tilting table (check_tilting_table.py's
periodic 2 cm layer, phi = 32, c = 0, no-slip base, gravity turned at
40 deg/s). Once the layer fails it flows on a band along the base, and
T/N there is the band's friction (tilt_ramp_friction).

Theory (docs/theory.md, "What the model delivers"): plastic flow in plane
strain with d_zz = 0 sets s_zz = -alpha_psi ||s|| / 3; the in-plane Mohr
circle then touches a line of friction phi_eff, and on a band of dilatancy
psi the mobilised friction is tan(phi*) = sin(phi_eff) cos(psi) /
(1 - sin(phi_eff) sin(psi)) (Davis 1968): phi* = phi_eff for psi = phi_eff,
atan(sin phi_eff) for psi = 0.
  - dp_match = plane_strain (the paper's), psi = phi: exact for associated
    flow, phi_eff = 32: phi* = 32.00 deg;
  - plane_strain, psi = 0: phi_eff = asin(alpha_phi / sqrt 2) = 30.48:
    phi* = 26.87 (check_tilting_table.py; here at h/dx = 1.5 too);
  - plane_strain_flow, psi = 0: phi_eff = 32: phi* = atan(sin 32) = 27.92,
    at dx = 2.5 mm and at 1.25 mm.
Each within 0.5 deg."""
import math
import sys

import numpy as np

import scenelib
from sandsph.analysis.basal_friction import tilt_ramp_friction

exe = sys.argv[1]
scene = scenelib.os.path.join(scenelib.HERE, "tilting_table.ini")
rep = scenelib.Report("dp-match")
base_top = 0.0075
t32 = math.tan(math.radians(32.0))
ps_eff = math.degrees(math.asin(math.sqrt(3.0) * t32 / math.sqrt(3.0 + 4.0 * t32 * t32)))
cases = [  # (what, sets, spacing, expected band friction)
    ("plane_strain, psi = phi", ["material.sand.dilation=32"], 0.0025, 32.0),
    ("plane_strain, psi = 0, h/dx 1.5", ["kernel.h_over_spacing=1.5"], 0.0025,
     math.degrees(math.atan(math.sin(math.radians(ps_eff))))),
    ("plane_strain_flow, psi = 0", ["material.sand.dp_match=plane_strain_flow"], 0.0025,
     math.degrees(math.atan(math.sin(math.radians(32.0))))),
    ("plane_strain_flow, psi = 0, dx 1.25 mm", ["material.sand.dp_match=plane_strain_flow",
                                               "particles.spacing=0.00125"], 0.00125,
     math.degrees(math.atan(math.sin(math.radians(32.0))))),
]
for what, sets, d, want in cases:
    out = scenelib.run(exe, scene, sets=sets + ["run.end_time=0.45"])
    ts = scenelib.tilting_table_series(out, d, base_top)
    A, N, T = ts["alpha"], ts["N"], ts["T"]
    n_ref = N[0] * np.cos(np.radians(A)) / math.cos(math.radians(A[0]))
    fb, onset, n = tilt_ramp_friction(A, N, T, n_ref)
    rep.check(np.isfinite(fb) and n >= 5 and abs(fb - want) < 0.5,
              "%s: band friction %.2f deg (%d sliding snapshots from alpha = %.2f), theory %.2f"
              % (what, fb, n, onset, want))
rep.finish()
