#!/usr/bin/python3
"""The force of the first thrust by limit analysis (the Coulomb wedge: one
planar thrust ramp from the foot of the backstop, the upper-bound
mechanism of Souloumiac et al. 2009 with no decollement in front), for a
layer whose surface falls from the backstop at beta over a length, then is
flat; and the measured backstop force of a run (series.csv) beside it.

    tools/coulomb_wedge_force.py [--phi 26.87] [--delta 22.8] [--cohesion 10]
        [--rho 1561.8] [--height 0.052633] [--flat 0.035] [--slope 10]
        [--slope-length 0.10] [--run DIR --wall mobile]

F(theta) = [W(theta) + c L(theta) cos(phi) / sin(theta + phi)]
           / [cot(theta + phi) - tan(delta)],   F = min over theta,
W the wedge's weight per metre (rho g times its area between the ramp and
the surface), L the ramp's length, delta the backstop's friction. The
defaults: config/shortening_quick.ini (docs/results.md).
"""
import argparse
import math

import numpy as np

import _find_package  # noqa: F401  (python/ when the sandsph package is not installed)


def first_thrust_force(phi, delta, c, rho, H, H0, beta, Lw, g=9.81):
    """(F N/m, ramp dip deg, where it reaches the surface m) of the
    Coulomb wedge minimising F over the ramp dip (angles in degrees)."""
    ph, dl, b = math.radians(phi), math.radians(delta), math.radians(beta)
    best = (math.inf, float("nan"), float("nan"))
    for th in np.radians(np.arange(1.0, 85.0, 0.05)):
        t = math.tan(th)
        xs = H0 / t if Lw * t <= H0 else H / (t + math.tan(b))
        x = np.linspace(0.0, xs, 4001)
        top = np.where(x <= Lw, H - x * math.tan(b), H0)
        area = np.trapz(top - x * t, x)
        den = 1.0 / math.tan(th + ph) - math.tan(dl)
        if den <= 0:
            continue
        F = (rho * g * area + c * xs / math.cos(th) * math.cos(ph) / math.sin(th + ph)) / den
        if 0 < F < best[0]:
            best = (F, math.degrees(th), xs)
    return best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--phi", type=float, default=26.87, help="ramp friction (deg)")
    ap.add_argument("--delta", type=float, default=22.8, help="backstop friction (deg)")
    ap.add_argument("--cohesion", type=float, default=10.0, help="Pa")
    ap.add_argument("--rho", type=float, default=1561.8, help="kg/m^3")
    ap.add_argument("--height", type=float, default=0.060133 - 0.0075, help="at the backstop (m)")
    ap.add_argument("--flat", type=float, default=0.035, help="height beyond the slope (m)")
    ap.add_argument("--slope", type=float, default=10.0, help="surface slope (deg)")
    ap.add_argument("--slope-length", type=float, default=0.10, help="m")
    ap.add_argument("--run", help="a run directory: its backstop force beside it")
    ap.add_argument("--wall", default="mobile", help="the backstop's [wall.NAME]")
    a = ap.parse_args(argv)
    F, th, xs = first_thrust_force(a.phi, a.delta, a.cohesion, a.rho, a.height, a.flat,
                                   a.slope, a.slope_length)
    print("Coulomb wedge: F = %.1f N/m (ramp %.1f deg, at the surface %.1f cm from the backstop)"
          % (F, th, 100 * xs))
    if a.run:
        from sandsph.read import load_series
        s = load_series(a.run)
        p = s[s["stage"] == 1]
        for lo, hi in ((0.004, 0.01), (0.01, 0.02), (0.02, 0.03), (0.03, 0.04), (0.04, 0.05)):
            m = (p["shortening"] >= lo) & (p["shortening"] < hi)
            if m.any():
                fx = abs(p["F_x.%s" % a.wall][m]).mean()
                fy = p["F_y.%s" % a.wall][m].mean()
                print("shortening %.1f-%.1f cm: |F_x| %.1f N/m (%.2f of F), F_y %.1f N/m, "
                      "atan(F_y/|F_x|) %.1f deg" % (100 * lo, 100 * hi, fx, fx / F, fy,
                                                    math.degrees(math.atan2(fy, fx))))


if __name__ == "__main__":
    main()
