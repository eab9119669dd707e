"""Wedge geometry: the slopes, toes, crest, height and length of a single
wedge against a backstop and of a doubly vergent wedge, measured on the
surface envelope (docs/analysis.md, "Single wedge", "Doubly vergent
wedge"). Angles measured in the simulation frame are relative to the base
(tapers); alpha = taper -/+ tilt is relative to the horizontal. numpy
only."""
from collections import namedtuple

import numpy as np

from .line_fits import surface_line
from .surface import envelope


# The levels a run's wedges are measured from (reference_level).
Reference = namedtuple("Reference", "base_top y_ref layer threshold")


def reference_level(x, y, spacing, push_direction=-1, min_layer=1.5, end_bins=3):
    """The levels the wedges of a run are measured from, from the soil of
    its first snapshot at (x, y); a Reference(base_top, y_ref, layer,
    threshold):

      base_top   the lowest particle minus half a spacing
      layer      whether a layer covers the base ahead of the wedge: the
                 envelope at the foreland end of the soil (the end the
                 pusher moves towards, x min for push_direction = -1; the
                 lowest of its `end_bins` outermost bins) lies more than
                 `min_layer` spacings above base_top. A wedge on a bare
                 base thins out to one particle row at its toe.
      y_ref      on a layer its top: the median of the envelope (most of
                 the initial surface is the flat layer); on a bare base
                 base_top (the median would be halfway up the wedge)
      threshold  the toe threshold above y_ref for single_wedge and
                 doubly_vergent: 2 spacings above a layer (its surface is
                 never quite flat), half a spacing on a bare base (every
                 column of soil belongs to the wedge; the toe is the
                 outermost one)
    """
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    if len(x) == 0:
        return Reference(0.0, float("nan"), False, 2.0 * spacing)
    base_top = float(y.min() - 0.5 * spacing)
    xs, ts = envelope(x, y, spacing)
    ends = ts[:end_bins] if push_direction < 0 else ts[-end_bins:]
    layer = bool(float(ends.min()) - base_top > min_layer * spacing)
    if layer:
        return Reference(base_top, float(np.median(ts)), True, 2.0 * spacing)
    return Reference(base_top, base_top, False, 0.5 * spacing)


def _toe_from(xs, ts, k, level, step, spacing):
    """Walk from bin k in direction step (+1/-1) while the top stays above
    `level`; returns the index of the last bin above it (the toe bin) and
    whether the walk stopped by dropping below (True) or at the end."""
    n = len(xs)
    j = k
    while 0 <= j + step < n and ts[j + step] > level:
        # a gap in the bins wider than 3 spacings ends the wedge
        if abs(xs[j + step] - xs[j]) > 3.0 * spacing:
            break
        j += step
    dropped = 0 <= j + step < n
    return j, dropped


def _flank(xs, ts, i0, i1, lo, hi, spacing, x_start=None):
    """Robust fit over the part [lo, hi] of the flank from bin i0 (the toe,
    or from x_start) to bin i1 (the crest end); returns (slope in deg,
    positive rising towards the crest; n points; a, b of y = a x + b)."""
    xa, xb = (xs[i0] if x_start is None else x_start), xs[i1]
    L = xb - xa
    if abs(L) < 2 * spacing:
        return float("nan"), 0, float("nan"), float("nan")
    u = (xs - xa) / L
    w = (u >= lo) & (u <= hi)
    if np.count_nonzero(w) < 3:
        return float("nan"), int(np.count_nonzero(w)), float("nan"), float("nan")
    a, b, _ = surface_line(xs[w], ts[w], spacing)
    ang = float(np.degrees(np.arctan(a)))
    if L < 0:
        ang = -ang
    return ang, int(np.count_nonzero(w)), a, b


def _toe_on_line(a, b, level, fallback):
    """x where the line y = a x + b reaches `level` (the geometric toe)."""
    if not (np.isfinite(a) and np.isfinite(b)) or abs(a) < 1e-12:
        return float(fallback)
    return float((level - b) / a)


def crest_edge(ts, j, k, spacing):
    """The crest's edge on the side of flank end bin j: the bin nearest j,
    between j and the crest bin k, that comes within a spacing of the
    crest height (a broad flat crest would otherwise flatten a chord)."""
    step = 1 if k >= j else -1
    idx = np.arange(j, k + step, step)
    return int(idx[np.flatnonzero(ts[idx] >= ts[k] - spacing)[0]])


def _chord_and_tangent(xs, ts, j, k, spacing, min_run=0.25):
    """Two whole-flank slopes (deg, positive rising towards the crest),
    both from the flank's end bin j (the toe bin, just above the toe
    threshold, or the last bin where a backstop cuts the flank off above
    the layer) towards the crest's edge on that side (crest_edge):

      chord    to the crest's edge, each end at its own envelope height, so
               exact for a plane flank (the mean slope);
      tangent  the envelope's tangent from the toe: the steepest line from
               j to a bin at least `min_run` of the run (and 2 spacings)
               away, the line through the toe that the envelope touches
               from below there. Never below the chord; equal to it on a
               plane flank or one that steepens upwards; on a flank steep
               at its toe that flattens upwards (a frontal thrust sheet, a
               heap) it reads the toe part.

    Both NaN for a flank shorter than 2 spacings."""
    top = crest_edge(ts, j, k, spacing)
    run = abs(float(xs[top] - xs[j]))
    if run < 2.0 * spacing:
        return float("nan"), float("nan")
    chord = float(np.degrees(np.arctan2(float(ts[top] - ts[j]), run)))
    step = 1 if top >= j else -1
    idx = np.arange(j + step, top + step, step)
    dx = np.abs(xs[idx] - xs[j])
    far = dx >= max(min_run * run, 2.0 * spacing)   # always holds at top
    return chord, float(np.degrees(np.arctan2(ts[idx][far] - ts[j], dx[far])).max())


def toe_crest_slope(row, y_top):
    """The toe–crest slope (deg) of an analysis.csv row of a single wedge:
    atan((crest_y - y_top) / (crest_x - toe_x)), y_top the layer's top.
    The reading of the taper tables in docs/results.md since they were
    first made (the benchmark scripts share it); the chord (alpha_mean)
    runs from the toe bin's own height instead and reads 0-0.5 deg lower
    on the sand series."""
    return float(np.degrees(np.arctan((float(row["crest_y"]) - y_top) /
                                      (float(row["crest_x"]) - float(row["toe_x"])))))


def _fit_flank(xs, ts, j, k, lo, hi, spacing, y_ref):
    """Two-pass flank fit: the window [lo, hi] of toe bin j .. crest-end
    bin k, then again from the geometric toe (the first line at y_ref)
    when that lies beyond the threshold toe, so that the threshold does not
    shorten a gentle flank. Returns (angle, n, toe_fit_x)."""
    ang, n, a, b = _flank(xs, ts, j, k, lo, hi, spacing)
    toe_fit = _toe_on_line(a, b, y_ref, xs[j])
    step = 1 if k > j else -1
    lo_x, hi_x = min(xs[0], xs[-1]) - spacing, max(xs[0], xs[-1]) + spacing
    beyond = (toe_fit - xs[j]) * step < 0
    if np.isfinite(toe_fit) and beyond and lo_x <= toe_fit <= hi_x:
        ang2, n2, a2, b2 = _flank(xs, ts, j, k, lo, hi, spacing, x_start=toe_fit)
        if np.isfinite(ang2):
            ang, n = ang2, n2
            toe_fit = _toe_on_line(a2, b2, y_ref, toe_fit)
    return ang, n, toe_fit


def _fit_flank_by_height(xs, ts, j, k, lo, hi, spacing, y_ref):
    """Flank fit of a doubly vergent wedge: the robust line (surface_line)
    through the envelope bins between the toe bin j and the crest bin k
    whose height above y_ref lies in [lo H, hi H], H the crest height. A
    window in height, not in x, keeps a broad flat crest and the part of
    a flank cut off by a backstop out of the fit. Returns (angle, positive
    rising towards the crest; n; toe_fit_x where the line meets y_ref)."""
    a0, b0 = (j, k) if j <= k else (k, j)
    H = ts[k] - y_ref
    w = np.zeros(len(xs), bool)
    w[a0:b0 + 1] = True
    w &= (ts - y_ref >= lo * H) & (ts - y_ref <= hi * H)
    n = int(np.count_nonzero(w))
    if n < 3 or np.ptp(xs[w]) < 2 * spacing:
        return float("nan"), n, float(xs[j])
    a, b, _ = surface_line(xs[w], ts[w], spacing)
    # second pass in x between where that line crosses lo H and hi H:
    # selecting lattice bins by height biases the ends of the window
    if np.isfinite(a) and abs(a) > 1e-12:
        xa, xb = sorted(((y_ref + lo * H - b) / a, (y_ref + hi * H - b) / a))
        w2 = np.zeros(len(xs), bool)
        w2[a0:b0 + 1] = True
        w2 &= (xs >= xa) & (xs <= xb)
        if np.count_nonzero(w2) >= 3 and np.ptp(xs[w2]) >= 2 * spacing:
            a2, b2, _ = surface_line(xs[w2], ts[w2], spacing)
            if np.isfinite(a2):
                a, b, n = a2, b2, int(np.count_nonzero(w2))
    ang = float(np.degrees(np.arctan(a)))
    if k < j:
        ang = -ang
    return ang, n, _toe_on_line(a, b, y_ref, xs[j])


def single_wedge(x, y, spacing, y_ref, x_wall, tilt=0.0, lo=0.2, hi=0.8, threshold=None,
                 start_zone=5):
    """Slope of a single wedge rising towards a backstop at x_wall (the soil
    lies at x < x_wall).

    y_ref: the initial layer top, or the base top for a wedge on a bare
    base (reference_level gives both it and the threshold). The walk
    starts at the highest of the envelope bins within `start_zone`
    spacings of the soil's end next to the wall (bin k0) and goes away
    from the wall while the top stays more than `threshold` (default 2
    spacings, for a layer; half a spacing on a bare base) above y_ref; the
    last bin above it is the toe bin (toe_x). The slope is the robust line (surface_line:
    least trimmed squares, then least squares on the bins within about a
    spacing of it) through the envelope bins between toe + lo L and
    toe + hi L, L = x(k0) - toe; then once more with the toe replaced by
    the geometric toe (where that line meets y_ref, toe_fit_x) when that
    lies further out. Returns a dict (m, deg): taper (angle to the base =
    the simulation frame), alpha = taper - tilt (to the horizontal),
    toe_x, toe_fit_x, crest_x, crest_y (highest bin between toe and wall),
    height = crest_y - y_ref, length = x(k0) - toe_x, n_fit; taper_mean,
    alpha_mean: the mean slope, the chord from the toe bin to the crest
    (_chord_and_tangent; the fit reads the steeper front of a wedge with a frontal
    thrust sheet, the chord the whole flank)."""
    thr = 2.0 * spacing if threshold is None else threshold
    nan = float("nan")
    out = dict(taper=nan, alpha=nan, taper_mean=nan, alpha_mean=nan, taper_tangent=nan,
               alpha_tangent=nan, toe_x=nan, toe_fit_x=nan,
               crest_x=nan, crest_y=nan, height=nan, length=nan, n_fit=0)
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    inside = x < x_wall
    xs, ts = envelope(x[inside], y[inside], spacing)
    if len(xs) < 4:
        return out
    near = np.flatnonzero(xs > xs[-1] - start_zone * spacing)
    k0 = int(near[np.argmax(ts[near])])
    if ts[k0] <= y_ref + thr:
        k = int(np.argmax(ts))
        out.update(crest_x=float(xs[k]), crest_y=float(ts[k]), height=float(ts[k] - y_ref))
        return out
    j, _ = _toe_from(xs, ts, k0, y_ref + thr, -1, spacing)
    k = j + int(np.argmax(ts[j:k0 + 1]))
    ang, n, toe_fit = _fit_flank(xs, ts, j, k0, lo, hi, spacing, y_ref)
    mean, tan = _chord_and_tangent(xs, ts, j, k, spacing)
    out.update(crest_x=float(xs[k]), crest_y=float(ts[k]), height=float(ts[k] - y_ref),
               toe_x=float(xs[j]), toe_fit_x=toe_fit, length=float(xs[k0] - xs[j]),
               taper=ang, alpha=ang - tilt, taper_mean=mean, alpha_mean=mean - tilt,
               taper_tangent=tan, alpha_tangent=tan - tilt, n_fit=n)
    return out


def doubly_vergent(x, y, spacing, y_ref, x_min=None, x_max=None, tilt=0.0, lo=0.2, hi=0.8,
                   threshold=None, push_direction=-1):
    """Prowedge and retrowedge slopes of a doubly vergent wedge.

    The crest is the highest bin of the envelope of the soil between x_min
    and x_max. The prowedge is the flank on the side the backstop pushes
    towards (push_direction = -1: the mobile backstop moves towards -x, the
    prowedge is the flank at x < crest_x), the retrowedge the other one.
    y_ref and threshold as for single_wedge (reference_level). Each toe is
    found as in single_wedge, walking from the crest while the top stays
    `threshold` (default 2 spacings) above y_ref (the retro walk
    also ends at the last bin before x_max: retro_reached_end); each slope
    is the robust line through the bins of its flank (toe to crest) whose
    height lies in [lo, hi] of the crest height (_fit_flank_by_height: a
    broad crest and a flank cut off by the backstop stay out of it). Angles are positive for a flank rising towards the
    crest: taper_p, taper_r relative to the base (simulation frame),
    alpha_p = taper_p - tilt, alpha_r = taper_r + tilt relative to the
    horizontal (push_direction = -1). Also toe_p_x, toe_r_x (threshold
    toes), toe_p_fit_x, toe_r_fit_x (geometric toes), crest_x, crest_y,
    height = crest_y - y_ref, length = |toe_r_x - toe_p_x|."""
    thr = 2.0 * spacing if threshold is None else threshold
    nan = float("nan")
    out = dict(alpha_p=nan, alpha_r=nan, taper_p=nan, taper_r=nan, alpha_p_mean=nan,
               alpha_r_mean=nan, taper_p_mean=nan, taper_r_mean=nan, alpha_p_tangent=nan,
               alpha_r_tangent=nan, taper_p_tangent=nan, taper_r_tangent=nan, toe_p_x=nan,
               toe_r_x=nan,
               toe_p_fit_x=nan, toe_r_fit_x=nan, crest_x=nan, crest_y=nan, height=nan,
               length=nan, n_fit_p=0, n_fit_r=0, retro_reached_end=False)
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    sel = np.ones(len(x), bool)
    if x_min is not None:
        sel &= x > x_min
    if x_max is not None:
        sel &= x < x_max
    xs, ts = envelope(x[sel], y[sel], spacing)
    if len(xs) < 4:
        return out
    k = int(np.argmax(ts))
    out.update(crest_x=float(xs[k]), crest_y=float(ts[k]), height=float(ts[k] - y_ref))
    if ts[k] <= y_ref + thr:
        return out
    pro, retro = (-1, +1) if push_direction < 0 else (+1, -1)
    jp, _ = _toe_from(xs, ts, k, y_ref + thr, pro, spacing)
    jr, dropped = _toe_from(xs, ts, k, y_ref + thr, retro, spacing)
    ap, nfp, tpf = _fit_flank_by_height(xs, ts, jp, k, lo, hi, spacing, y_ref)
    ar, nfr, trf = _fit_flank_by_height(xs, ts, jr, k, lo, hi, spacing, y_ref)
    mp, tp = _chord_and_tangent(xs, ts, jp, k, spacing)
    mr, tr = _chord_and_tangent(xs, ts, jr, k, spacing)
    sgn = 1.0 if push_direction < 0 else -1.0
    out.update(taper_p=ap, taper_r=ar, alpha_p=ap - sgn * tilt, alpha_r=ar + sgn * tilt,
               taper_p_mean=mp, taper_r_mean=mr, alpha_p_mean=mp - sgn * tilt,
               alpha_r_mean=mr + sgn * tilt, taper_p_tangent=tp, taper_r_tangent=tr,
               alpha_p_tangent=tp - sgn * tilt, alpha_r_tangent=tr + sgn * tilt,
               toe_p_x=float(xs[jp]), toe_r_x=float(xs[jr]), toe_p_fit_x=tpf, toe_r_fit_x=trf,
               length=float(abs(xs[jr] - xs[jp])), n_fit_p=nfp, n_fit_r=nfr,
               retro_reached_end=not dropped)
    return out
