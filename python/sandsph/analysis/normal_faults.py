"""Normal faults of an extension experiment (docs/analysis.md,
"Extension"): the bands of detect_bands labelled by their dip direction
against the receding wall, their throws on the surface, the grabens
between conjugate faults, and the dips the Coulomb, Roscoe and Arthur
angles predict. numpy only.

Convention: a dip is the angle of the fault from the base (from the
horizontal on a level base), 0..90 deg. Under extension sigma_1 is
vertical (the weight) and sigma_3 horizontal, so a band at the angle
theta from sigma_1 dips 90 - theta: Coulomb theta = 45 - phi/2 gives the
dip 45 + phi/2, Roscoe 45 + psi/2, Arthur 45 + (phi + psi)/4 (the
complements of the thrust angles of critical_taper.thrust_angles)."""
import numpy as np

from .surface import surface_at


def extension_dips(phi, psi=0.0):
    """Predicted dips (deg from the base) of normal faults with sigma_1
    vertical: {'coulomb': 45 + phi/2, 'roscoe': 45 + psi/2,
    'arthur': 45 + (phi + psi)/4}."""
    return {"coulomb": 45.0 + phi / 2.0, "roscoe": 45.0 + psi / 2.0,
            "arthur": 45.0 + (phi + psi) / 4.0}


def descends(band):
    """+1 if a band descends towards +x (detect_bands' 'forward'), -1
    towards -x ('backward'), 0 for 'flat' / 'steep'."""
    return {"forward": 1, "backward": -1}.get(band.get("vergence"), 0)


def dip_direction(band, wall_side):
    """'towards' when the band dips towards the receding wall (wall_side
    +1: the wall at x max of the sand), 'away' otherwise; detect_bands'
    'flat' / 'steep' are kept."""
    d = descends(band)
    if d == 0:
        return band.get("vergence")
    return "towards" if d == wall_side else "away"


def throw(band, surface, spacing, near=2.0, far=6.0):
    """Vertical throw (m) of a normal fault on the surface: the mean
    surface height of the footwall minus that of the hanging wall (the
    side the fault dips towards), each over `near`..`far` spacings from
    the outcrop x_top; NaN where a side has no surface."""
    d = descends(band)
    if d == 0:
        return float("nan")
    xs, ts = surface
    off = np.linspace(near, far, 9) * spacing
    hang = surface_at(xs, ts, band["x_top"] + d * off)
    foot = surface_at(xs, ts, band["x_top"] - d * off)
    hang, foot = hang[np.isfinite(hang)], foot[np.isfinite(foot)]
    if not len(hang) or not len(foot):
        return float("nan")
    return float(foot.mean() - hang.mean())


def grabens(faults):
    """Grabens: each pair of neighbouring outcrops (in x) of a fault that
    descends towards +x followed by one that descends towards -x (they
    dip towards each other, the block between them is down). Returns a
    list of dicts (x_left, x_right, width, left, right: the indices in
    `faults`), narrowest first."""
    order = sorted((i for i, f in enumerate(faults) if descends(f) != 0),
                   key=lambda i: faults[i]["x_top"])
    out = []
    for a, b in zip(order, order[1:]):
        if descends(faults[a]) > 0 and descends(faults[b]) < 0:
            xl, xr = faults[a]["x_top"], faults[b]["x_top"]
            out.append(dict(x_left=xl, x_right=xr, width=xr - xl, left=a, right=b))
    out.sort(key=lambda g: g["width"])
    return out
