"""Measurements on sandsph snapshots: surface profile and slopes.

The surface is the upper envelope of the soil particles: the soil is cut
into vertical bins one particle spacing wide and the top of each bin is
its highest particle plus half a spacing. A slope is the least-squares line
through the envelope over a window of x, given as a fraction of the
wedge's extent so that the toe (a thin tail) and the crest next to the wall
are left out; docs/analysis.md explains the choice.
"""
import numpy as np


def surface_profile(x, y, spacing, xmin=None, xmax=None):
    """(bin centres, top heights) of the soil envelope."""
    xmin = x.min() if xmin is None else xmin
    xmax = x.max() if xmax is None else xmax
    nb = max(1, int(np.ceil((xmax - xmin) / spacing)))
    idx = np.clip(((x - xmin) / spacing).astype(int), 0, nb - 1)
    top = np.full(nb, np.nan)
    np.fmax.at(top, idx, y)
    xc = xmin + (np.arange(nb) + 0.5) * spacing
    ok = ~np.isnan(top)
    return xc[ok], top[ok] + 0.5 * spacing


def fit_slope_deg(xs, ys):
    """Angle (deg, positive when the surface rises with x) of the LSQ line."""
    if len(xs) < 2:
        return float("nan")
    a, _ = np.polyfit(xs, ys, 1)
    return float(np.degrees(np.arctan(a)))


def wedge_slope(x, y, spacing, base_top, x_wall, lo=0.2, hi=0.8, min_height=None):
    """Slope of a single wedge rising towards a wall at x_wall (left of it).

    The toe is the first bin (from the wall outwards) whose top is less than
    `min_height` (default 1.5 spacings) above the base; the fit window is
    [toe + lo L, toe + hi L] with L = x_wall - toe.
    """
    min_height = 1.5 * spacing if min_height is None else min_height
    xs, ts = surface_profile(x, y, spacing)
    inside = xs < x_wall
    xs, ts = xs[inside], ts[inside]
    high = ts - base_top > min_height
    if not high.any():
        return float("nan"), float("nan")
    # toe: leftmost bin of the contiguous high run ending at the wall
    order = np.argsort(xs)
    xs, ts, high = xs[order], ts[order], high[order]
    k = len(xs) - 1
    while k > 0 and high[k - 1]:
        k -= 1
    toe = xs[k]
    L = x_wall - toe
    w = (xs >= toe + lo * L) & (xs <= toe + hi * L)
    return fit_slope_deg(xs[w], ts[w]), toe
