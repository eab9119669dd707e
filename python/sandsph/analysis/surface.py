"""The surface envelope of the soil: the soil is cut into vertical bins one
particle spacing wide and the top of each bin is its highest particle plus
half a spacing (docs/analysis.md, "Surface envelope"). All coordinates are
in the simulation frame (x along the base, y up from it). numpy only."""
import numpy as np


def column_tops(x, y, spacing, xmin=None, xmax=None):
    """The raw envelope: (bin centres, tops) of the bins one spacing wide
    from xmin (default the leftmost particle) to xmax that hold particles;
    the top of a bin is its highest particle plus half a spacing. envelope()
    is this on bins aligned with the lattice, despiked."""
    xmin = x.min() if xmin is None else xmin
    xmax = x.max() if xmax is None else xmax
    nb = max(1, int(np.ceil((xmax - xmin) / spacing)))
    idx = np.clip(((x - xmin) / spacing).astype(int), 0, nb - 1)
    top = np.full(nb, np.nan)
    np.fmax.at(top, idx, y)
    xc = xmin + (np.arange(nb) + 0.5) * spacing
    ok = ~np.isnan(top)
    return xc[ok], top[ok] + 0.5 * spacing


def envelope(x, y, spacing, xmin=None, xmax=None, despike=True):
    """Upper envelope (bin centres, tops) of the soil at x, y, on bins
    aligned with xmin (default: the soil's leftmost particle minus half a
    spacing, so that lattice columns fall in the middle of the bins). With
    `despike` a bin more than 1.5 spacings above both neighbours (a lone
    particle thrown up) is lowered to the higher neighbour, and an end bin
    more than 1.5 spacings below its neighbour is dropped: a partial column
    of a few particles squeezed against a wall, which would otherwise be
    the end of a flank cut off by that wall (at 0.83 mm it read 2.3 cm
    below the flank and put the retro chord at 38 deg, its tangent at 63)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    if len(x) == 0:
        return np.zeros(0), np.zeros(0)
    xmin = x.min() - 0.5 * spacing if xmin is None else xmin
    xmax = x.max() + 0.5 * spacing if xmax is None else xmax
    sel = (x >= xmin) & (x < xmax)
    xs, ts = column_tops(x[sel], y[sel], spacing, xmin, xmax) if sel.any() else (np.zeros(0), np.zeros(0))
    if despike and len(ts) >= 3:
        ts = ts.copy()
        for i in range(len(ts)):
            nb = []
            if i > 0:
                nb.append(ts[i - 1])
            if i + 1 < len(ts):
                nb.append(ts[i + 1])
            m = max(nb)
            if ts[i] > m + 1.5 * spacing:
                ts[i] = m
        lo, hi = 0, len(ts)
        if ts[0] < ts[1] - 1.5 * spacing:
            lo = 1
        if ts[-1] < ts[-2] - 1.5 * spacing:
            hi -= 1
        xs, ts = xs[lo:hi], ts[lo:hi]
    return xs, ts


def surface_at(xs, ts, xq):
    """Envelope height interpolated at xq (nan outside)."""
    if len(xs) == 0:
        return np.full(np.shape(xq), np.nan)
    return np.interp(xq, xs, ts, left=np.nan, right=np.nan)
