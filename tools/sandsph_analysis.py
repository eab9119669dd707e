"""Measurements on sandsph snapshots: surface envelope, wedge slopes, basal
friction and thrust (shear band) detection. numpy only.

The surface is the upper envelope of the soil particles: the soil is cut
into vertical bins one particle spacing wide and the top of each bin is
its highest particle plus half a spacing. All coordinates are in the
simulation frame, where the base is horizontal and gravity is rotated by
[gravity] tilt = beta; angles measured in that frame are relative to the
base (tapers). docs/analysis.md defines every measure.

The three original helpers (surface_profile, fit_slope_deg, wedge_slope)
keep their signatures and behaviour (the physics tests use them); the
robust measures are envelope, surface_line (least trimmed squares),
single_wedge, doubly_vergent, basal_friction, detect_bands and
ThrustTracker.
"""
import math

import numpy as np

# the near-surface dip (dip_top) uses the part of a band above this fraction
# of its length from its lower end (0: all of it, 0.4: the upper 60 %)
TOP_FRACTION_START = 0.4


# --------------------------------------------------------------------------
# original helpers (unchanged behaviour)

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


# --------------------------------------------------------------------------
# envelope and robust line fits

def envelope(x, y, spacing, xmin=None, xmax=None, despike=True):
    """Upper envelope (bin centres, tops) like surface_profile, on bins
    aligned with xmin (default: the soil's leftmost particle minus half a
    spacing, so that lattice columns fall in the middle of the bins). With
    `despike` a bin more than 1.5 spacings above both neighbours (a lone
    particle thrown up) is lowered to the higher neighbour."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    if len(x) == 0:
        return np.zeros(0), np.zeros(0)
    xmin = x.min() - 0.5 * spacing if xmin is None else xmin
    xmax = x.max() + 0.5 * spacing if xmax is None else xmax
    sel = (x >= xmin) & (x < xmax)
    xs, ts = surface_profile(x[sel], y[sel], spacing, xmin, xmax) if sel.any() else (np.zeros(0), np.zeros(0))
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
    return xs, ts


def theil_sen(xs, ys):
    """(slope, intercept) of the Theil-Sen line: median of the pairwise
    slopes, intercept the median of y - slope x."""
    xs = np.asarray(xs, float)
    ys = np.asarray(ys, float)
    n = len(xs)
    if n < 2:
        return float("nan"), float("nan")
    i, j = np.triu_indices(n, 1)
    dx = xs[j] - xs[i]
    ok = dx != 0
    if not ok.any():
        return float("nan"), float("nan")
    s = float(np.median((ys[j] - ys[i])[ok] / dx[ok]))
    return s, float(np.median(ys - s * xs))


def robust_line(xs, ys, scale_floor=0.0, c=4.685, iterations=30, start=None):
    """(slope, intercept, weights): Tukey-bisquare iteratively reweighted
    least squares, started from `start` = (slope, intercept) or else from
    Theil-Sen. The residual scale is 1.4826 MAD, at least `scale_floor`
    (so that an almost perfect fit does not reject the points of a
    staircase); points with |r| > c scale get weight 0. The result is the
    ordinary least-squares line through the points with non-zero weight
    (equal weights: unequal ones would bias the fit of a staircase)."""
    xs = np.asarray(xs, float)
    ys = np.asarray(ys, float)
    if len(xs) < 2:
        return float("nan"), float("nan"), np.zeros(len(xs))
    a, b = theil_sen(xs, ys) if start is None else start
    w = np.ones(len(xs))
    for _ in range(iterations):
        r = ys - (a * xs + b)
        s = max(1.4826 * float(np.median(np.abs(r - np.median(r)))), scale_floor,
                1e-9 * (float(np.abs(ys).max()) + 1e-300))
        u = r / (c * s)
        w = np.where(np.abs(u) < 1.0, (1.0 - u * u) ** 2, 0.0)
        if np.count_nonzero(w) < 2:
            break
        sw = w.sum()
        xm, ym = (w * xs).sum() / sw, (w * ys).sum() / sw
        sxx = (w * (xs - xm) ** 2).sum()
        if sxx <= 0:
            break
        a_new = (w * (xs - xm) * (ys - ym)).sum() / sxx
        b_new = ym - a_new * xm
        done = abs(a_new - a) < 1e-10 and abs(b_new - b) < 1e-12
        a, b = a_new, b_new
        if done:
            break
    keep = w > 0
    if np.count_nonzero(keep) >= 2 and np.ptp(xs[keep]) > 0:
        a, b = np.polyfit(xs[keep], ys[keep], 1)
        w = keep.astype(float)
    return float(a), float(b), w


def lts_line(xs, ys, keep=0.6, max_pairs=20000, seed=0):
    """(slope, intercept, mask of the kept points): least trimmed squares,
    the line minimising the sum of the smallest `keep` fraction of the
    squared residuals. Candidates: the lines through all pairs of points
    (or `max_pairs` random ones); the best few are refined by
    concentration steps (least squares on the h points nearest the line,
    repeated). Breakdown point 1 - keep: up to 40 % of the points (a
    protruding thrust sheet, a slump) may lie off the line."""
    xs = np.asarray(xs, float)
    ys = np.asarray(ys, float)
    n = len(xs)
    if n < 3:
        if n == 2 and xs[1] != xs[0]:
            a = (ys[1] - ys[0]) / (xs[1] - xs[0])
            return float(a), float(ys[0] - a * xs[0]), np.ones(2, bool)
        return float("nan"), float("nan"), np.zeros(n, bool)
    h = max(2, int(math.ceil(keep * n)))
    i, j = np.triu_indices(n, 1)
    if len(i) > max_pairs:
        pick = np.random.default_rng(seed).choice(len(i), max_pairs, replace=False)
        i, j = i[pick], j[pick]
    ok = xs[j] != xs[i]
    i, j = i[ok], j[ok]
    if len(i) == 0:
        return float("nan"), float("nan"), np.zeros(n, bool)
    a = (ys[j] - ys[i]) / (xs[j] - xs[i])
    b = ys[i] - a * xs[i]
    crit = np.empty(len(a))
    chunk = max(1, 2000000 // n)
    for s0 in range(0, len(a), chunk):
        r = ys[None, :] - (a[s0:s0 + chunk, None] * xs[None, :] + b[s0:s0 + chunk, None])
        r2 = np.partition(r * r, h - 1, axis=1)[:, :h]
        crit[s0:s0 + chunk] = r2.sum(axis=1)
    best = (float("inf"), float("nan"), float("nan"), None)
    for k in np.argsort(crit)[:10]:
        a0, b0 = a[k], b[k]
        prev = None
        for _ in range(50):
            r2 = (ys - (a0 * xs + b0)) ** 2
            idx = np.argsort(r2, kind="stable")[:h]
            if prev is not None and np.array_equal(np.sort(idx), prev):
                break
            prev = np.sort(idx)
            if np.ptp(xs[idx]) == 0:
                break
            a0, b0 = np.polyfit(xs[idx], ys[idx], 1)
        r2 = np.sort((ys - (a0 * xs + b0)) ** 2)[:h].sum()
        if r2 < best[0]:
            m = np.zeros(n, bool)
            m[prev if prev is not None else idx] = True
            best = (r2, float(a0), float(b0), m)
    return best[1], best[2], best[3]


def surface_line(xs, ys, spacing):
    """The slope fit used for wedge flanks: least trimmed squares
    (lts_line, 60 % kept) for the line most envelope bins lie close to -
    a protruding thrust sheet or a slump covering a minority of the window
    is ignored - then least squares on every bin within
    tol = max(spacing, 2.5 sigma) of it, sigma the rms residual of the
    kept bins. Returns (slope, intercept, inlier mask)."""
    xs = np.asarray(xs, float)
    ys = np.asarray(ys, float)
    a, b, m = lts_line(xs, ys)
    if not np.isfinite(a):
        return a, b, m
    sig = float(np.sqrt(np.mean((ys[m] - (a * xs[m] + b)) ** 2)))
    tol = max(1.0 * spacing, 2.5 * sig)
    for _ in range(5):
        inl = np.abs(ys - (a * xs + b)) <= tol
        if inl.sum() < 2 or np.ptp(xs[inl]) == 0:
            break
        a2, b2 = np.polyfit(xs[inl], ys[inl], 1)
        if abs(a2 - a) < 1e-12:
            a, b = float(a2), float(b2)
            break
        a, b = float(a2), float(b2)
    m = np.abs(ys - (a * xs + b)) <= tol
    return a, b, m


def robust_slope_deg(xs, ys, scale_floor=0.0):
    """Angle (deg, positive rising with x) of robust_line."""
    a, _, _ = robust_line(xs, ys, scale_floor)
    return float(np.degrees(np.arctan(a)))


# --------------------------------------------------------------------------
# wedges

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

    y_ref: the initial layer top. The walk starts at the highest of the
    envelope bins within `start_zone` spacings of the soil's end next to
    the wall (bin k0) and goes away from the wall while the top stays more
    than `threshold` (default 2 spacings) above y_ref; the last bin above
    it is the toe bin (toe_x). The slope is the robust line (surface_line:
    least trimmed squares, then least squares on the bins within about a
    spacing of it) through the envelope bins between toe + lo L and
    toe + hi L, L = x(k0) - toe; then once more with the toe replaced by
    the geometric toe (where that line meets y_ref, toe_fit_x) when that
    lies further out. Returns a dict (m, deg): taper (angle to the base =
    the simulation frame), alpha = taper - tilt (to the horizontal),
    toe_x, toe_fit_x, crest_x, crest_y (highest bin between toe and wall),
    height = crest_y - y_ref, length = x(k0) - toe_x, n_fit."""
    thr = 2.0 * spacing if threshold is None else threshold
    nan = float("nan")
    out = dict(taper=nan, alpha=nan, toe_x=nan, toe_fit_x=nan, crest_x=nan, crest_y=nan,
               height=nan, length=nan, n_fit=0)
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
    out.update(crest_x=float(xs[k]), crest_y=float(ts[k]), height=float(ts[k] - y_ref),
               toe_x=float(xs[j]), toe_fit_x=toe_fit, length=float(xs[k0] - xs[j]),
               taper=ang, alpha=ang - tilt, n_fit=n)
    return out


def doubly_vergent(x, y, spacing, y_ref, x_min=None, x_max=None, tilt=0.0, lo=0.2, hi=0.8,
                   threshold=None, push_direction=-1):
    """Prowedge and retrowedge slopes of a doubly vergent wedge.

    The crest is the highest bin of the envelope of the soil between x_min
    and x_max. The prowedge is the flank on the side the backstop pushes
    towards (push_direction = -1: the mobile backstop moves towards -x, the
    prowedge is the flank at x < crest_x), the retrowedge the other one.
    Each toe is found as in single_wedge, walking from the crest while the
    top stays `threshold` (default 2 spacings) above y_ref (the retro walk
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
    out = dict(alpha_p=nan, alpha_r=nan, taper_p=nan, taper_r=nan, toe_p_x=nan, toe_r_x=nan,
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
    sgn = 1.0 if push_direction < 0 else -1.0
    out.update(taper_p=ap, taper_r=ar, alpha_p=ap - sgn * tilt, alpha_r=ar + sgn * tilt,
               toe_p_x=float(xs[jp]), toe_r_x=float(xs[jr]), toe_p_fit_x=tpf, toe_r_fit_x=trf,
               length=float(abs(xs[jr] - xs[jp])), n_fit_p=nfp, n_fit_r=nfr,
               retro_reached_end=not dropped)
    return out


# --------------------------------------------------------------------------
# basal friction (infinite slope calibration, paper eqs. 10-12)

def basal_friction(y, stress, spacing, base_top, rows=2):
    """Basal friction angle phi_b = atan(|T| / N) (deg) from the mean
    stress of the soil particles less than `rows` spacings above the base
    (y < base_top + rows spacing). In the simulation frame the base normal
    is n = (0, 1) and the tangent n_t = (1, 0): N = -sigma_yy (compression
    positive), T = sigma_xy. stress: n x 6 (xx yy zz xy yz xz), tension
    positive. Returns (phi_b, N, T, n_particles)."""
    y = np.asarray(y, float)
    sel = y < base_top + rows * spacing
    if not sel.any():
        return float("nan"), float("nan"), float("nan"), 0
    s = np.asarray(stress, float)[sel]
    N = -float(s[:, 1].mean())
    T = float(s[:, 3].mean())
    phib = float(np.degrees(np.arctan2(abs(T), N))) if N > 0 else float("nan")
    return phib, N, T, int(sel.sum())


def tilt_ramp_friction(alpha, N, T, N_ref, slide_margin=1.0, contact=0.8, min_run=3):
    """Static basal friction of a tilting-table run (gravity turned
    slowly; alpha per snapshot, deg). While the layer holds, the base
    carries T/N = tan(alpha); once tan(alpha) has passed the base's
    strength the layer slides and T/N stays at that limit. Sliding
    snapshots: alpha - atan(|T|/N) > slide_margin (deg), with the base
    still loaded, N >= contact * N_ref (N_ref: the static normal stress
    expected at that tilt; a flowing layer sheds its particle stress
    later, docs/analysis.md). Returns (phi_b = median limit angle over
    the longest contiguous run of sliding snapshots, alpha at its first,
    its length), nan when the layer never slid (no run of min_run)."""
    a = np.asarray(alpha, float)
    N = np.asarray(N, float)
    T = np.asarray(T, float)
    Nr = np.asarray(N_ref, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        ang = np.where(N > 0, np.degrees(np.arctan2(np.abs(T), N)), np.nan)
        ok = np.isfinite(ang) & (N >= contact * Nr) & (a - ang > slide_margin)
    if not ok.any():
        return float("nan"), float("nan"), 0
    # the longest contiguous run of sliding snapshots: a static layer's
    # wave noise passes the margin for a snapshot or two; later snapshots
    # may be a flow that has lost its stress
    first, end, k = 0, 0, 0
    while k < len(ok):
        if ok[k]:
            j = k
            while j < len(ok) and ok[j]:
                j += 1
            if j - k > end - first:
                first, end = k, j
            k = j
        else:
            k += 1
    if end - first < min_run:
        return float("nan"), float("nan"), 0
    return float(np.median(ang[first:end])), float(a[first]), end - first


# --------------------------------------------------------------------------
# effective indenter (paper section 5.2, Fig. 18)

def effective_indenter(pos_a, pos_b, soil, indenter, spacing, y_lo, y_hi, tol=0.15,
                       link=1.5, push_direction=-1):
    """The sand that moves with a rigid indenter between two snapshots, and
    the inclination of the front of indenter + that sand.

    pos_a, pos_b: (n, 2) positions of the same particles at two snapshots;
    soil, indenter: masks (soil particles; wall particles of the indenter).
    A soil particle is rigid when its displacement differs from the
    indenter's (median over its particles) by less than `tol` of the
    indenter's; the effective indenter is the rigid sand connected
    (neighbours closer than `link` spacings at pos_b) to the indenter. Per
    row of one spacing between y_lo and y_hi, the front is the leading
    particle of indenter + effective indenter (the smallest x when the push
    is towards -x); a robust line x(y) through the fronts gives the
    inclination, measured from the base on the side of the sediment: the
    face angle A of a type I indenter when no sand sticks to it, above 90
    degrees for an overhang. Returns dict(angle, area (m^2 of sand),
    n (sand particles), front_y, front_x, mask)."""
    pos_a = np.asarray(pos_a, float)
    pos_b = np.asarray(pos_b, float)
    nan = float("nan")
    out = dict(angle=nan, area=nan, n=0, front_y=np.zeros(0), front_x=np.zeros(0),
               mask=np.zeros(len(pos_b), bool))
    if not indenter.any():
        return out
    disp = pos_b - pos_a
    d_ind = np.median(disp[indenter], axis=0)
    mag = float(np.hypot(*d_ind))
    if mag <= 0:
        return out
    rel = np.hypot(*(disp - d_ind).T) / mag
    rigid = soil & (rel < tol)
    nodes = np.flatnonzero(rigid | indenter)
    labels = _components(pos_b[nodes], link * spacing)
    attached = set(labels[indenter[nodes]].tolist())
    body = np.zeros(len(pos_b), bool)
    body[nodes[np.isin(labels, list(attached))]] = True
    ei = body & soil
    out.update(mask=ei, n=int(ei.sum()), area=float(ei.sum()) * spacing * spacing)
    fy, fx = [], []
    sgn = 1.0 if push_direction < 0 else -1.0
    for y0 in np.arange(y_lo, y_hi - 0.5 * spacing, spacing):
        row = body & (pos_b[:, 1] >= y0) & (pos_b[:, 1] < y0 + spacing)
        if row.any():
            fy.append(y0 + 0.5 * spacing)
            fx.append(sgn * float((sgn * pos_b[row, 0]).min()))
    fy, fx = np.array(fy), np.array(fx)
    out.update(front_y=fy, front_x=fx)
    if len(fy) >= 3:
        # x = b y + c; in push direction -x the sediment lies at smaller x,
        # so a front leaning back over the indenter has b > 0
        b, _, _ = robust_line(fy, fx, scale_floor=spacing)
        out["angle"] = float(np.degrees(np.arctan2(1.0, sgn * b)))
    return out


# --------------------------------------------------------------------------
# shear bands / thrusts

def _components(xy, radius):
    """Connected components (label per point) of the graph linking points
    closer than `radius` (cell hashing + union-find; numpy + python)."""
    n = len(xy)
    parent = np.arange(n)

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    if n == 0:
        return parent
    cells = {}
    key = np.floor(xy / radius).astype(np.int64)
    for i, (cx, cy) in enumerate(key):
        cells.setdefault((int(cx), int(cy)), []).append(i)
    r2 = radius * radius
    for (cx, cy), members in cells.items():
        cand = []
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                cand.extend(cells.get((cx + dx, cy + dy), ()))
        cand = np.array(cand)
        for i in members:
            d2 = ((xy[cand] - xy[i]) ** 2).sum(axis=1)
            for j in cand[d2 < r2]:
                if j > i:
                    ri, rj = find(i), find(int(j))
                    if ri != rj:
                        parent[rj] = ri
    return np.array([find(i) for i in range(n)])


def _pca(xy, w=None):
    """(centroid, unit direction with dx >= 0, sqrt eigenvalues (major,
    minor)) of a point set (optionally weighted)."""
    if w is None:
        w = np.ones(len(xy))
    w = w / w.sum()
    c = (xy * w[:, None]).sum(axis=0)
    d = xy - c
    cov = (d * w[:, None]).T @ d
    ev, evec = np.linalg.eigh(cov)
    u = evec[:, 1]
    if u[0] < 0 or (u[0] == 0 and u[1] < 0):
        u = -u
    return c, u, np.sqrt(np.maximum(ev[::-1], 0.0))


def _slice_axis(P, w, u, spacing):
    """Direction of a band's axis near u: the points are cut into slices
    one spacing long across the axis, the weighted centroid of each slice
    taken, and a weighted line fitted through the centroids (less noisy
    than a PCA of a short band whose edges are ragged). Returns the unit
    direction with dx >= 0."""
    nrm = np.array([-u[1], u[0]])
    c = (P * w[:, None]).sum(axis=0) / w.sum()
    t = (P - c) @ u
    q = (P - c) @ nrm
    k = np.floor(t / spacing).astype(int)
    ts, qs, ws = [], [], []
    for b in np.unique(k):
        m = k == b
        sw = w[m].sum()
        if sw <= 0:
            continue
        ts.append((w[m] * t[m]).sum() / sw)
        qs.append((w[m] * q[m]).sum() / sw)
        ws.append(sw)
    if len(ts) < 3:
        return u
    ts, qs, ws = np.array(ts), np.array(qs), np.array(ws)
    tm = (ws * ts).sum() / ws.sum()
    qm = (ws * qs).sum() / ws.sum()
    stt = (ws * (ts - tm) ** 2).sum()
    if stt <= 0:
        return u
    slope = (ws * (ts - tm) * (qs - qm)).sum() / stt
    v = u + slope * nrm
    v = v / np.hypot(v[0], v[1])
    if v[0] < 0 or (v[0] == 0 and v[1] < 0):
        v = -v
    return v


def _split_lines(xy, spacing, min_size, width, rng, max_lines=6):
    """Point sets of the straight bands in one cluster: the whole cluster
    if it is thin, else sequential RANSAC (the line with most inliers
    within `width`, refined by PCA, its largest connected run kept),
    repeated on what is left."""
    out = []
    idx = np.arange(len(xy))
    _, _, sd = _pca(xy)
    if sd[1] <= 0.6 * width or len(xy) < 2 * min_size:
        return [idx]
    remaining = idx
    for _ in range(max_lines):
        if len(remaining) < min_size:
            break
        P = xy[remaining]
        best, best_n = None, 0
        ntry = min(400, len(P) * (len(P) - 1) // 2)
        for _ in range(ntry):
            i, j = rng.integers(0, len(P), 2)
            d = P[j] - P[i]
            L = math.hypot(d[0], d[1])
            if L < 4 * spacing:
                continue
            nrm = np.array([-d[1], d[0]]) / L
            inl = np.abs((P - P[i]) @ nrm) <= width
            cnt = int(inl.sum())
            if cnt > best_n:
                best, best_n = inl, cnt
        if best is None or best_n < min_size:
            break
        inl = best
        for _ in range(3):  # refine by PCA on the inliers
            c, u, _ = _pca(P[inl])
            nrm = np.array([-u[1], u[0]])
            inl = np.abs((P - c) @ nrm) <= width
        if inl.sum() < min_size:
            break
        # keep the largest connected run of the inliers
        sub = np.flatnonzero(inl)
        lab = _components(P[sub], 2.0 * spacing)
        vals, cnts = np.unique(lab, return_counts=True)
        keep = sub[lab == vals[np.argmax(cnts)]]
        if len(keep) < min_size:
            # drop the inliers anyway so that the loop advances
            remaining = remaining[~inl]
            continue
        out.append(remaining[keep])
        mask = np.ones(len(remaining), bool)
        mask[keep] = False
        remaining = remaining[mask]
    return out


def surface_at(xs, ts, xq):
    """Envelope height interpolated at xq (nan outside)."""
    if len(xs) == 0:
        return np.full(np.shape(xq), np.nan)
    return np.interp(xq, xs, ts, left=np.nan, right=np.nan)


def detect_bands(x, y, value, spacing, surface=None, frac=0.3, quantile=99.0, link=1.6,
                 min_size=10, min_elongation=3.0, width=None, min_dip=5.0, max_dip=85.0,
                 surface_tol=3.0, contrast=3.0, seed=0):
    """Localised shear bands in a snapshot.

    value: per-particle activity (plastic_rate, or the increment of
    plastic_strain since the previous snapshot) of the soil particles at
    (x, y). Active particles: value > frac * (the `quantile` percentile of
    the positive values) and > contrast * (the median of |value|), so
    that a field without localisation (noise, or uniform flow) has none.
    They are linked into clusters (distance <
    link spacings); a cluster that is not thin is split into straight
    bands by sequential RANSAC (inlier half-width `width`, default 2
    spacings). Each band of at least min_size particles with a PCA
    elongation (major/minor standard deviation) >= min_elongation is
    kept. Per band (angles in deg, in the simulation frame = from the
    base):

      dip        angle of the band axis from the base (0..90): PCA of the
                 band, then PCA weighted by value^2 without a stretch of
                 2 widths cos/sin(dip) + 1 spacing at each end (the ends
                 are cut at a slant by the surface and the base, which
                 would tilt the axis towards the horizontal)
      dip_top    the near-surface dip (the paper measures dips at the top
                 of the band): the axis through the value^2-weighted
                 centroids of one-spacing slices across the band, over the
                 upper 60 % of its length (TOP_FRACTION_START), its top end
                 trimmed the same way
      vergence   'forward' if the band descends towards +x (dips towards
                 the backstop when the backstop is at x max: a forethrust),
                 'backward' if it descends towards -x (a backthrust);
                 'flat' if dip < min_dip (a detachment), 'steep' if
                 dip > max_dip (slip along a vertical wall)
      x_top, y_top, x_bottom, y_bottom   ends of the band on its axis
      depth_top  surface height at x_top minus y_top (m), surface given
      reaches_surface  depth_top <= surface_tol spacings
      n, length, width (rms distance from the axis)

    surface: (xs, ts) envelope for depth_top (None: computed from x, y).
    Returns a list of dicts, longest first."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    v = np.asarray(value, float)
    width = 2.0 * spacing if width is None else width
    pos = v[np.isfinite(v) & (v > 0)]
    if len(pos) < min_size:
        return []
    # localised: well above the typical value (a field of noise with no
    # band has nothing above `contrast` times its median)
    thr = max(frac * float(np.percentile(pos, quantile)),
              contrast * float(np.median(np.abs(np.where(np.isfinite(v), v, 0.0)))))
    act = np.flatnonzero(np.isfinite(v) & (v > thr) & (v > 0))
    if len(act) < min_size:
        return []
    if surface is None:
        surface = envelope(x, y, spacing)
    xy = np.column_stack([x[act], y[act]])
    vals = v[act]
    lab = _components(xy, link * spacing)
    rng = np.random.default_rng(seed)
    bands = []
    for l in np.unique(lab):
        members = np.flatnonzero(lab == l)
        if len(members) < min_size:
            continue
        for part in _split_lines(xy[members], spacing, min_size, width, rng):
            P = xy[members[part]]
            W = vals[members[part]]
            if len(P) < min_size:
                continue
            c, u, sd = _pca(P)
            elong = sd[0] / max(sd[1], 1e-3 * spacing)
            if elong < min_elongation:
                continue
            t = (P - c) @ u
            e1, e2 = c + t.min() * u, c + t.max() * u
            top, bot = (e1, e2) if e1[1] >= e2[1] else (e2, e1)
            # the ends of a band are cut by the surface and the base at a
            # slant, which biases the axis towards the horizontal: refit
            # without a stretch of 2 widths / tan(dip) + 1 spacing at each
            # end, weighting by the activity
            uu = u
            for _ in range(3):
                sd_dip = max(abs(uu[1]), 0.05)
                cut = 2.0 * sd[1] * math.sqrt(max(1.0 - sd_dip ** 2, 0.0)) / sd_dip + spacing
                tt = (P - c) @ uu
                mid = (tt > tt.min() + cut) & (tt < tt.max() - cut)
                if mid.sum() < max(5, min_size // 2):
                    break
                c2, uu, _ = _pca(P[mid], W[mid] ** 2)
            dip = float(np.degrees(np.arctan2(abs(uu[1]), uu[0])))
            if dip < min_dip:
                verg = "flat"
            elif dip > max_dip:
                verg = "steep"
            else:
                verg = "forward" if uu[1] < 0 else "backward"
            # near-surface dip: the upper part of the band along its axis
            # (cut across the band, which does not bias the axis), its top
            # end trimmed the same way
            sd_dip = max(abs(uu[1]), 0.05)
            cut = 2.0 * sd[1] * math.sqrt(max(1.0 - sd_dip ** 2, 0.0)) / sd_dip + spacing
            tt = (P - c) @ uu
            sgn = 1.0 if uu[1] >= 0 else -1.0  # +t goes up the band
            tt = sgn * tt
            t_mid = tt.min() + TOP_FRACTION_START * (tt.max() - tt.min())
            upper = (tt >= t_mid) & (tt < tt.max() - cut)
            dip_top = dip
            if upper.sum() >= max(5, min_size // 2):
                ut = _slice_axis(P[upper], W[upper] ** 2, uu, spacing)
                dip_top = float(np.degrees(np.arctan2(abs(ut[1]), ut[0])))
            st = float(surface_at(surface[0], surface[1], top[0]))
            depth = st - top[1] if np.isfinite(st) else float("nan")
            bands.append(dict(dip=dip, dip_top=dip_top, vergence=verg,
                              x_top=float(top[0]), y_top=float(top[1]),
                              x_bottom=float(bot[0]), y_bottom=float(bot[1]),
                              depth_top=float(depth),
                              reaches_surface=bool(np.isfinite(depth) and depth <= surface_tol * spacing),
                              n=int(len(P)), length=float(t.max() - t.min()),
                              width=float(sd[1]), elongation=float(elong)))
    bands.sort(key=lambda b: -b["length"])
    return bands


class ThrustTracker:
    """Registers thrusts in the order they reach the surface.

    Feed the bands of each snapshot in shortening order with update(). A
    forward or backward band that reaches the surface is matched to an
    already registered thrust of the same vergence whose outcrop (x_top)
    was within `tol` (default 5 spacings) plus the shortening since it
    was last seen; unmatched, it is a new thrust, registered with the
    shortening of this snapshot (the shortening at which it reached the
    surface) and its dips at that moment (the paper measures the dip
    immediately after the band reaches the surface)."""

    def __init__(self, spacing, tol=None):
        self.spacing = spacing
        self.tol = 5.0 * spacing if tol is None else tol
        self.thrusts = []

    def update(self, shortening, bands):
        new = []
        for b in bands:
            if b["vergence"] not in ("forward", "backward") or not b["reaches_surface"]:
                continue
            best, bd = None, float("inf")
            for t in self.thrusts:
                if t["vergence"] != b["vergence"]:
                    continue
                d = abs(b["x_top"] - t["last_x_top"])
                lim = self.tol + abs(shortening - t["last_shortening"])
                if d <= lim and d < bd:
                    best, bd = t, d
            if best is not None:
                best["last_x_top"] = b["x_top"]
                best["last_shortening"] = shortening
                best["last_dip_top"] = b["dip_top"]
                best["n_seen"] += 1
                continue
            t = dict(id=len(self.thrusts) + 1, vergence=b["vergence"], shortening=shortening,
                     dip=b["dip"], dip_top=b["dip_top"], x_top=b["x_top"], y_top=b["y_top"],
                     x_bottom=b["x_bottom"], y_bottom=b["y_bottom"], length=b["length"],
                     n=b["n"], last_x_top=b["x_top"], last_shortening=shortening,
                     last_dip_top=b["dip_top"], n_seen=1)
            self.thrusts.append(t)
            new.append(t)
        return new

    def ordered(self, vergence):
        """Thrusts of one vergence in the order they reached the surface."""
        return [t for t in self.thrusts if t["vergence"] == vergence]
