"""Critical taper (Dahlen 1984, dry and cohesionless) and the thrust
orientations of Roscoe, Arthur and Coulomb. The command line front end is
tools/critical_taper.py.

    import sandsph.critical_taper as ct
    amin, amax = ct.critical_taper(32, 25.3)          # 9.77, 30.05
    ct.psi_b(32, 25.3)                                 # 14.23 (sigma_1 to base)
    ct.thrust_angles(32, 0)                            # Roscoe/Arthur/Coulomb
    ct.thrust_dips(32, 0, psi_b=14.23)                 # dips from the base

Dahlen's relations (no pore fluid):

    alpha + beta = Psi_b - Psi_0
    sin(2 Psi_b + phi_b) = sin(phi_b) / sin(phi)
    sin(2 Psi_0 + alpha) = sin(alpha) / sin(phi)

Psi_b, Psi_0: angles of sigma_1 with the base and with the surface. The
principal arcsin gives Psi = 1/2 asin(..) - 1/2 angle, the other root
Psi = pi/2 - 1/2 asin(..) - 1/2 angle. The minimum (compressive) branch uses
the principal root of both; the maximum branch the supplementary root for
Psi_b while Psi_0 passes continuously from one root to the other at
alpha = phi. As in src/critical_taper.c alpha is eliminated: with
A = Psi_b - beta,

    tan Psi_0 = tan(A) (1 - sin phi) / (1 + sin phi),   alpha = A - Psi_0,

and atan2 picks the root continuous in A. `dahlen_residual` evaluates the
original relations (either root) so the closed form can be checked.
"""
import math

import numpy as np

DEG = math.pi / 180.0


def _psib_roots(phi, phi_b):
    """(principal, supplementary) Psi_b in radians."""
    f, fb = phi * DEG, phi_b * DEG
    r = min(1.0, math.sin(fb) / math.sin(f))
    ab = math.asin(r)
    return 0.5 * ab - 0.5 * fb, 0.5 * math.pi - 0.5 * ab - 0.5 * fb


def psi_b(phi, phi_b, branch="min"):
    """Angle (deg) of sigma_1 with the base: the compressive ('min') or the
    extensional ('max') root. psi_b(32, 25.3) = 14.23."""
    lo, hi = _psib_roots(phi, phi_b)
    return (lo if branch == "min" else hi) / DEG


def _branch(phi, A):
    s = math.sin(phi * DEG)
    psi0 = math.atan2((1.0 - s) * math.sin(A), (1.0 + s) * math.cos(A))
    return A - psi0, psi0


def critical_taper(phi, phi_b, beta=0.0):
    """(alpha_min, alpha_max) in degrees for internal friction phi, basal
    friction phi_b and basal dip beta (deg, positive = base dipping towards
    the backstop). Raises ValueError where there is no solution (phi_b > phi,
    |alpha| > phi)."""
    if not (0.0 < phi < 90.0) or not (0.0 <= phi_b <= phi) or not (-90.0 < beta < 90.0):
        raise ValueError("critical_taper: need 0 < phi < 90, 0 <= phi_b <= phi, |beta| < 90 "
                         "(got phi=%g phi_b=%g beta=%g)" % (phi, phi_b, beta))
    lo, hi = _psib_roots(phi, phi_b)
    b = beta * DEG
    out = []
    for psib in (lo, hi):
        a, _ = _branch(phi, psib - b)
        if abs(a) > phi * DEG * (1.0 + 1e-12):
            raise ValueError("critical_taper: |alpha| > phi for phi=%g phi_b=%g beta=%g"
                             % (phi, phi_b, beta))
        out.append(a / DEG)
    return out[0], out[1]


def psi_0(phi, alpha, root=0):
    """Angle (deg) of sigma_1 with the surface for a surface slope alpha:
    root 0 principal, 1 supplementary."""
    f, a = phi * DEG, alpha * DEG
    x = max(-1.0, min(1.0, math.sin(a) / math.sin(f)))
    a0 = math.asin(x)
    v = 0.5 * a0 - 0.5 * a if root == 0 else 0.5 * math.pi - 0.5 * a0 - 0.5 * a
    return v / DEG


def dahlen_residual(phi, phi_b, beta, alpha, branch="min"):
    """|alpha + beta - Psi_b + Psi_0| (deg), the smallest over the Psi_0 roots
    on the maximum branch (only the principal root on the minimum one)."""
    pb = psi_b(phi, phi_b, branch)
    roots = (0,) if branch == "min" else (0, 1)
    return min(abs(alpha + beta - pb + psi_0(phi, alpha, r)) for r in roots)


def taper_curves(phi, phi_b, betas):
    """alpha_min(beta), alpha_max(beta) (deg) as numpy arrays (nan where
    there is no solution)."""
    amin, amax = [], []
    for b in np.atleast_1d(betas):
        try:
            lo, hi = critical_taper(phi, phi_b, float(b))
        except ValueError:
            lo = hi = float("nan")
        amin.append(lo)
        amax.append(hi)
    return np.array(amin), np.array(amax)


def thrust_angles(phi, psi=0.0):
    """Angles (deg) between a shear band and sigma_1 (passive, compressive
    loading): Roscoe 45 - psi/2, Arthur 45 - (phi + psi)/4, Coulomb
    45 - phi/2."""
    return {"roscoe": 45.0 - psi / 2.0,
            "arthur": 45.0 - (phi + psi) / 4.0,
            "coulomb": 45.0 - phi / 2.0}


def thrust_dips(phi, psi=0.0, psi_b=0.0):
    """Predicted dips (deg, from the base) of forward and backward thrusts
    where sigma_1 makes the angle psi_b with the base, rising towards the
    backstop as inside a compressive wedge (psi_b = 0: sigma_1 parallel to
    the base, as in front of the wedge). A forward thrust (dipping towards
    the backstop) dips theta - psi_b, a backthrust theta + psi_b (paper
    section 4.2: the predictions for thrusts inside the wedge are lower by
    Psi_b). Returns {'forward': {...}, 'backward': {...}}."""
    th = thrust_angles(phi, psi)
    return {"forward": {k: v - psi_b for k, v in th.items()},
            "backward": {k: v + psi_b for k, v in th.items()}}


def delivered_friction(phi, psi=0.0, match="plane_strain"):
    """What the Drucker-Prager sand of the code delivers for Mohr-Coulomb
    phi and psi (deg) and its [material] dp_match, in plane-strain plastic
    flow (docs/theory.md, tests/physics/check_dp_match.py):
    (phi_eff, phi_band): phi_eff the friction of the in-plane Mohr circle
    (what the critical taper sees), phi_band the friction mobilised on a
    shear band of dilatancy psi, tan(phi_band) = sin(phi_eff) cos(psi) /
    (1 - sin(phi_eff) sin(psi)) (Davis 1968): the no-slip base's phi_b.
    The paper's plane_strain match is exact for psi = phi only."""
    f, p = math.radians(phi), math.radians(psi)
    ap = math.sqrt(6.0) * math.sin(p) / math.sqrt(3.0 + math.sin(p) ** 2)
    S = math.sqrt(1.0 - ap * ap / 6.0)
    if match == "plane_strain":
        t = math.tan(f)
        af = math.sqrt(6.0) * t / math.sqrt(3.0 + 4.0 * t * t)
    elif match == "plane_strain_flow":
        af = math.sqrt(2.0) * math.sin(f) / (S + math.sqrt(2.0) * ap * math.sin(f) / 6.0)
    elif match == "compression_cone":
        af = 2.0 * math.sqrt(6.0) * math.sin(f) / (3.0 - math.sin(f))
    else:
        raise ValueError("unknown dp_match %r" % match)
    # F = ||s|| + af p - k with s_zz = -ap ||s|| / 3: R = -m sin(phi_eff) (c = 0)
    se = af * S / (math.sqrt(2.0) * (1.0 - af * ap / 6.0))
    phi_eff = math.degrees(math.asin(min(se, 1.0)))
    band = math.degrees(math.atan(se * math.cos(p) / (1.0 - se * math.sin(p))))
    return phi_eff, band
