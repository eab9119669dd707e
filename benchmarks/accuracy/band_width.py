#!/usr/bin/python3
"""Issue 29 item 1, the thrusts' band width: does the width of the active
shear bands of the beta = 0 taper follow the smoothing length h or the
spacing D? The runs of benchmarks/accuracy/h_separation.sh
(runs/accuracy/h_sep/<name>_s<seed>/).

  band_width.py [--runs DIR] [--csv CSV]   measure every finished run, write CSV, print table and fit
  band_width.py --table [--csv CSV]        table and fit from an existing CSV
  band_width.py --selftest                 the measuring function on synthetic bands

Method (band_profile_widths, checked by --selftest):
1. Activity: the plastic_rate of the soil particles in each of the last
   three snapshots (12-14 cm of shortening: 13.0, 13.5, 14.0 cm), each
   measured on its own; as a second reading the increment of
   plastic_strain between consecutive snapshots (13.0->13.5, 13.5->14.0
   cm; by gid, at the later positions).
2. Bands: sandsph.analysis.thrusts.detect_bands on that field with the
   masks of tools/analyze_run.py (the rows within 2 D of the base and the
   soil within 3 D of the mobile wall zeroed, soil behind the wall only).
   Kept: forward bands at least 20 mm long (a fixed length, neither in h
   nor in D), whether or not detect_bands finds them reaching the surface
   (where a thrust bends flat near the toe its top end is split off as a
   separate 'flat' piece and the rest ends some D below the surface). The
   band's axis is the line through its two ends. A band wider than about
   2 D may be found as several parallel pieces: one whose fitted centre
   line lies within half the FWHM of a longer band's is dropped
   (_same_band).
3. Profiles: the middle 60 % of the axis (20-80 % of its length from the
   lower end; the ends are cut by the base and the surface) is cut into
   segments 5 mm long along the axis. In each, the activity of the
   particles within a half-window W of the axis, as a function of their
   signed distance q from it (perpendicular to the band), is fitted by
   least squares with a Gaussian on a constant background,
   v(q) = c + A exp(-(q - q0)^2 / (2 s^2)), and the band's full width at
   half maximum is FWHM = 2 sqrt(2 ln 2) s. The window follows the
   measured width, not h or D: first W = 12 mm about the axis, then
   twice more W = 1.5 FWHM (at least 3 D and 4 mm, at most 15 mm) about
   the previous q0. A segment counts if A > 0, A > c (the band stands out
   of its background), q0 inside the window and the fit converged with s
   strictly inside its bounds (D/10 .. W); at least 8 particles.
4. A band's width is the mean over its segments, a snapshot's the mean
   over its bands (weighted by segments), a run's the mean over its
   snapshots; reported in mm, in units of h and of D. A cross-check that
   does not assume a Gaussian: the segments' profiles stacked about their
   own q0, binned at D/2 (mean per bin), the width between the two
   half-maximum crossings (linear interpolation) above the baseline (the
   mean of the outer quarters of the window) ("direct" in the CSV).

Fit across the points (runs with the same D and h/D): ln w = ln c + p ln h
+ q ln D by weighted least squares on the points' mean ln w, weighted by
1/se^2, se = s / sqrt(n) with s the sd of ln w over the replicas pooled
over all points (a relative scatter, the same at every point: three
replicas alone give an sd on 2 degrees of freedom, as likely a tenth of s
as twice it), errors scaled by sqrt(chi^2/dof) where chi^2 > dof. The
same on w itself as the slope fit's design: w = a h + b D (se = s w /
sqrt(n)), with what each term gives at D = 1.25 mm, h/D = 1.3. p = 1, q = 0: the width follows h; p =
0, q = 1: it follows D. Also the two contrasts of the design: at h = 3.25
mm, D 2.5 -> 1.25 mm (ratio 1 if w ~ h, 0.5 if w ~ D); at D = 1.25 mm, h
1.625 -> 3.25 mm (ratio 2 if w ~ h, 1 if w ~ D). Last, the chord's excess
over alpha_min (h_separation.csv, alpha_min as h_separation.py) against
FWHM / H across the points: excess = c + a_w FWHM/H.

--selftest: Gaussian bands of known FWHM dipping 25 deg across a jittered
lattice (each particle moved by up to 0.25 D) on a noisy background
(2 % of the peak, 2 % noise): 3.2 D and 6 D at D = 1.25 mm, 3.2 D at 2.5
mm, 12 D at 0.833 mm (wide enough to be found as several pieces), and two
bands 5 cm apart (3.2 D and 6 D) at 1.25 mm, through steps 2-4: the band
count must be exact and the width (the mean over the bands where two)
within 10 % (the issue's tolerance), by the fit and by the direct
reading.
"""
import argparse
import csv
import glob
import json
import math
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
from sandsph.analysis.surface import envelope  # noqa: E402
from sandsph.analysis.thrusts import detect_bands  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from h_separation import wls as _wls  # noqa: E402  (the slope fit's weighted least squares)

RUNS = os.path.join(ROOT, "runs", "accuracy", "h_sep")
CSV = os.path.join(ROOT, "benchmarks", "accuracy", "results", "band_width.csv")
HSEP_CSV = os.path.join(ROOT, "benchmarks", "accuracy", "results", "h_separation.csv")
FWHM_SIGMA = 2.0 * math.sqrt(2.0 * math.log(2.0))
MIN_LENGTH = 0.020      # m, a kept band's least length
SEGMENT = 0.005         # m, segment length along the axis
W_FIRST, W_MIN, W_MAX = 0.012, 0.004, 0.015   # m, the half-window
N_SNAPS = 3             # last snapshots measured (rate); N_SNAPS - 1 increments
FIELDS = ["name", "series", "seed", "replicas_of_point", "spacing_mm", "h_mm", "h_over_spacing",
          "snapshots", "bands", "segments", "width_mm", "width_sd_mm", "width_h", "width_D",
          "direct_mm", "inc_width_mm", "inc_direct_mm", "inc_segments"]


def _gauss_fit(q, v, W, dx):
    """Least-squares c + A exp(-(q-q0)^2/(2 s^2)) on |q| <= W (q already
    centred on the window): (q0, s, A, c) or None."""
    from scipy.optimize import least_squares
    if len(q) < 8 or not np.any(v > 0):
        return None
    pos = np.clip(v - np.median(v), 0, None)
    q0 = float((pos * q).sum() / pos.sum()) if pos.sum() > 0 else 0.0
    s0 = max(float(np.sqrt((pos * (q - q0) ** 2).sum() / pos.sum())) if pos.sum() > 0 else W / 4,
             dx / 2)
    s0 = min(s0, 0.5 * W)
    A0 = float(v.max() - np.median(v))
    c0 = float(np.median(v))
    scale = max(abs(A0), 1e-30)

    def res(p):
        return (p[3] + p[2] * np.exp(-0.5 * ((q - p[0]) / p[1]) ** 2) - v) / scale

    lo = [-W, 0.1 * dx, -np.inf, -np.inf]
    hi = [W, W, np.inf, np.inf]
    p0 = [min(max(q0, -0.9 * W), 0.9 * W), min(max(s0, 0.11 * dx), 0.99 * W), A0, c0]
    try:
        r = least_squares(res, p0, bounds=(lo, hi), x_scale=[dx, dx, scale, scale])
    except (ValueError, np.linalg.LinAlgError):
        return None
    if not r.success:
        return None
    q0, s, A, c = r.x
    if not (A > 0 and A > c and abs(q0) < W and 0.1 * dx * 1.001 < s < 0.999 * W):
        return None
    return float(q0), float(s), float(A), float(c)


def _direct_fwhm(q, v, dx, W):
    """Full width at half maximum of a profile (q, v) stacked about its
    centre, binned at dx/2 on |q| <= W: baseline the mean of the outer
    quarters, peak the largest bin mean, crossings by linear
    interpolation on each side of the peak. NaN when a side has none."""
    b = 0.5 * dx
    nb = int(math.ceil(W / b))
    edges = np.arange(-nb, nb + 1) * b
    k = np.digitize(q, edges) - 1
    m = np.full(2 * nb, np.nan)
    for i in range(2 * nb):
        sel = k == i
        if sel.sum():
            m[i] = v[sel].mean()
    cen = 0.5 * (edges[:-1] + edges[1:])
    ok = np.isfinite(m)
    cen, m = cen[ok], m[ok]
    if len(m) < 5:
        return float("nan")
    outer = np.abs(cen) >= 0.75 * W
    base = float(m[outer].mean()) if outer.any() else float(m.min())
    ip = int(np.argmax(m))
    half = base + 0.5 * (m[ip] - base)

    def cross(step):
        i = ip
        while 0 <= i + step < len(m):
            j = i + step
            if m[j] <= half:
                return cen[i] + (cen[j] - cen[i]) * (m[i] - half) / (m[i] - m[j])
            i = j
        return float("nan")
    return float(cross(1) - cross(-1))


def band_profile_widths(x, y, v, p_bot, p_top, dx):
    """Step 3 of the docstring for one band with axis p_bot -> p_top:
    (list of segment FWHMs in m, direct FWHM of the stacked profile in m,
    the segments' fitted centre points (k x 2), the unit normal)."""
    p_bot, p_top = np.asarray(p_bot, float), np.asarray(p_top, float)
    L = float(np.hypot(*(p_top - p_bot)))
    u = (p_top - p_bot) / L
    n = np.array([-u[1], u[0]])
    d = np.column_stack([x, y]) - p_bot
    t, qa = d @ u, d @ n
    widths, stack_q, stack_v, Ws, cens = [], [], [], [], []
    a0, a1 = 0.2 * L, 0.8 * L
    nseg = max(1, int((a1 - a0) // SEGMENT))
    for i in range(nseg):
        ins = (t >= a0 + i * SEGMENT) & (t < a0 + (i + 1) * SEGMENT)
        cen, W, fit = 0.0, W_FIRST, None
        for it in range(3):
            sel = ins & (np.abs(qa - cen) <= W)
            fit = _gauss_fit(qa[sel] - cen, v[sel], W, dx)
            if fit is None:
                break
            cen += fit[0]
            if it < 2:
                W = min(max(1.5 * FWHM_SIGMA * fit[1], 3 * dx, W_MIN), W_MAX)
        if fit is None:
            continue
        widths.append(FWHM_SIGMA * fit[1])
        cens.append(p_bot + (a0 + (i + 0.5) * SEGMENT) * u + cen * n)
        sel = ins & (np.abs(qa - cen) <= W)
        stack_q.append(qa[sel] - cen)
        stack_v.append(v[sel])
        Ws.append(W)
    direct = float("nan")
    if widths:
        Wd = float(np.median(Ws))
        direct = _direct_fwhm(np.concatenate(stack_q), np.concatenate(stack_v), dx, Wd)
    return widths, direct, np.array(cens).reshape(-1, 2), n


def forward_bands(x, y, v, dx, base_top, wall_x):
    """Step 2: forward bands >= MIN_LENGTH long, as (bottom end, top end)
    pairs, longest first."""
    inside = x < wall_x
    quiet = (y < base_top + 2.0 * dx) | (np.abs(x - wall_x) < 3.0 * dx)
    act = np.where(quiet, 0.0, v)
    surf = envelope(x[inside], y[inside], dx)
    bands = detect_bands(x[inside], y[inside], act[inside], dx, surface=surf)
    return [((b["x_bottom"], b["y_bottom"]), (b["x_top"], b["y_top"])) for b in bands
            if b["vergence"] == "forward" and b["length"] >= MIN_LENGTH]


def _same_band(cens, kept):
    """A band wider than 2 D can be detected as several parallel straight
    bands (detect_bands' RANSAC inlier half-width is 2 D): one whose
    fitted centre line lies within half the FWHM of a longer kept band's
    (the median distance of its segment centres from the nearest centre
    of that band, along that band's normal) is the same band."""
    for kc, kn, kw in kept:
        d = [abs((c - kc[np.argmin(np.hypot(*(kc - c).T))]) @ kn) for c in cens]
        if np.median(d) < 0.5 * kw:
            return True
    return False


def field_widths(x, y, v, dx, base_top, wall_x):
    """Steps 2-4 on one field: (segment widths of all its bands, number of
    bands, segment-weighted mean of the bands' direct widths)."""
    allw, nb, dsum, dn, kept = [], 0, 0.0, 0, []
    for bot, top in forward_bands(x, y, v, dx, base_top, wall_x):   # longest first
        w, direct, cens, nrm = band_profile_widths(x, y, v, bot, top, dx)
        if not w or _same_band(cens, kept):
            continue
        kept.append((cens, nrm, float(np.mean(w))))
        nb += 1
        allw += w
        if np.isfinite(direct):
            dsum += direct * len(w)
            dn += len(w)
    return allw, nb, (dsum / dn if dn else float("nan"))


def _soil(path):
    import h5py
    with h5py.File(path, "r") as f:
        soil = f["kind"][...] == 0
        return dict(gid=f["gid"][soil], x=f["position"][soil, 0], y=f["position"][soil, 1],
                    eps=f["plastic_strain"][soil], rate=f["plastic_rate"][soil],
                    shortening=float(f.attrs["shortening"]))


def measure_run(run):
    """A run's row (step 4), or None when it is not finished."""
    if not (os.path.exists(os.path.join(run, "timings.json"))
            and os.path.exists(os.path.join(run, "summary.json"))):
        return None
    summ = json.load(open(os.path.join(run, "summary.json")))
    snaps = sorted(glob.glob(os.path.join(run, "snap_[0-9]*.h5")))[-N_SNAPS:]
    dx, base_top, wall_x0 = float(summ["spacing"]), float(summ["base_top"]), float(summ["wall_x0"])
    cfg = open(os.path.join(run, "config.ini")).read().splitlines()
    hr = next(float(ln.split("=")[1].split(";")[0]) for ln in cfg
              if ln.split("=")[0].strip() == "h_over_spacing")
    S = [_soil(p) for p in snaps]
    rate, inc, nb, nseg, nseg_i, dr, di = [], [], 0, 0, 0, [], []
    for k, s in enumerate(S):
        wall_x = wall_x0 - s["shortening"]
        w, b, d = field_widths(s["x"], s["y"], s["rate"], dx, base_top, wall_x)
        if w:
            rate.append(np.mean(w))
            dr.append(d)
        nb += b
        nseg += len(w)
        if k > 0:
            p = S[k - 1]
            o = np.argsort(p["gid"])
            j = o[np.searchsorted(p["gid"][o], s["gid"])]
            w, b, d = field_widths(s["x"], s["y"], s["eps"] - p["eps"][j], dx, base_top, wall_x)
            if w:
                inc.append(np.mean(w))
                di.append(d)
            nseg_i += len(w)
    name = os.path.basename(run.rstrip("/"))
    wmm = 1e3 * float(np.mean(rate)) if rate else float("nan")
    h = hr * dx
    return dict(name=name, series="", seed=name.rsplit("_s", 1)[1],
                spacing_mm="%.4g" % (1e3 * dx), h_mm="%.4g" % (1e3 * h),
                h_over_spacing="%.3g" % hr, snapshots=len(snaps), bands=nb, segments=nseg,
                width_mm="%.3f" % wmm,
                width_sd_mm="%.3f" % (1e3 * float(np.std(rate, ddof=1))) if len(rate) > 1 else "nan",
                width_h="%.3f" % (wmm / (1e3 * h)), width_D="%.3f" % (wmm / (1e3 * dx)),
                direct_mm="%.3f" % (1e3 * float(np.nanmean(dr))) if dr else "nan",
                inc_width_mm="%.3f" % (1e3 * float(np.mean(inc))) if inc else "nan",
                inc_direct_mm="%.3f" % (1e3 * float(np.nanmean(di))) if di else "nan",
                inc_segments=nseg_i)


SERIES = {"H2.5": "H", "R1.3": "R", "R2.0": "R", "R2.6": "R+H", "H0.833": "H"}


def measure_all(runs, path):
    rows = []
    for run in sorted(glob.glob(os.path.join(runs, "*_s[0-9]*"))):
        r = measure_run(run)
        if r is None:
            print("%s: not finished, skipped" % run)
            continue
        r["series"] = SERIES.get(r["name"].rsplit("_s", 1)[0], "?")
        rows.append(r)
        print("%s: %s mm (%s h, %s D), %s bands, %s segments; direct %s mm; increment %s mm"
              % (r["name"], r["width_mm"], r["width_h"], r["width_D"], r["bands"], r["segments"],
                 r["direct_mm"], r["inc_width_mm"]), flush=True)
    count = {}
    for r in rows:
        k = r["name"].rsplit("_s", 1)[0]
        count[k] = count.get(k, 0) + 1
    for r in rows:
        r["replicas_of_point"] = count[r["name"].rsplit("_s", 1)[0]]
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, FIELDS)
        w.writeheader()
        w.writerows(rows)


def table(path):
    rows = list(csv.DictReader(open(path)))
    pts = {}
    for r in rows:
        k = r["name"].rsplit("_s", 1)[0]
        p = pts.setdefault(k, dict(name=k, series=r["series"], D=float(r["spacing_mm"]),
                                   h=float(r["h_mm"]), hr=float(r["h_over_spacing"]),
                                   seeds=[], w=[], d=[], i=[], segs=[]))
        p["seeds"].append(r["seed"])
        p["w"].append(float(r["width_mm"]))
        p["d"].append(float(r["direct_mm"]))
        p["i"].append(float(r["inc_width_mm"]))
        p["segs"].append(int(r["segments"]))
    pts = sorted(pts.values(), key=lambda p: (-p["D"], p["hr"]))
    excess = {}
    if os.path.exists(HSEP_CSV):
        for r in csv.DictReader(open(HSEP_CSV)):
            excess.setdefault((round(1e3 * float(r["spacing"]), 3), float(r["h_over_spacing"])),
                              []).append(float(r["chord_deg"]))

    def ms(v, f="%.2f"):
        v = np.asarray(v, float)
        v = v[np.isfinite(v)]
        if len(v) == 0:
            return "–"
        return (f + " ± " + f) % (v.mean(), v.std(ddof=1)) if len(v) > 1 else (f % v[0]) + " (1 run)"
    print("Means ± sd over the replicas (n - 1 in the denominator):\n")
    print("| point | D | h | h/D | replicas (seeds) | segments per run | FWHM (rate) | FWHM / h | "
          "FWHM / D | direct FWHM (rate) | FWHM (increment) | chord 12–14 cm |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for p in pts:
        w = np.array(p["w"])
        ch = excess.get((round(p["D"], 3), p["hr"]), [])
        print("| %s%s | %.3g mm | %.3g mm | %.2g | %d (%s) | %d–%d | %s mm | %s | %s | %s mm | %s mm | %s |"
              % (p["series"], " (1 replica)" if len(w) == 1 else "", p["D"], p["h"], p["hr"], len(w),
                 " ".join(p["seeds"]), min(p["segs"]), max(p["segs"]), ms(w), ms(w / p["h"]),
                 ms(w / p["D"]), ms(p["d"]), ms(p["i"]), ms(ch, "%.2f°") if ch else "–"))
    if len(pts) < 3:
        print("fewer than 3 points: no fit")
        return
    lw = [np.log(p["w"]) for p in pts]
    multi = [v for v in lw if len(v) > 1]
    dof_sd = sum(len(v) - 1 for v in multi)
    pooled = float(np.sqrt(sum(np.var(v, ddof=1) * (len(v) - 1) for v in multi) / dof_sd))
    y = np.array([v.mean() for v in lw])
    n = np.array([len(v) for v in lw], float)
    se = pooled / np.sqrt(n)   # relative, the same replica scatter at every point
    print("\nreplica sd of ln FWHM pooled over the points: %.3f (%d dof), i.e. %.1f %% of the width"
          % (pooled, dof_sd, 100 * pooled))
    X = np.c_[np.ones(len(pts)), [math.log(p["h"]) for p in pts], [math.log(p["D"]) for p in pts]]
    c, cov, chi2, dof = _wls(X, y, se)
    sc = chi2 / dof if dof > 0 and chi2 > dof else 1.0
    e = np.sqrt(np.diag(cov * sc))
    print("FWHM = C h^p D^q: p = %.2f ± %.2f, q = %.2f ± %.2f, C = %.2f (mm); chi^2 %.2f on %d dof%s"
          % (c[1], e[1], c[2], e[2], math.exp(c[0]), chi2, dof,
             " (errors x sqrt(chi^2/dof))" if sc > 1 else ""))
    # the slope fit's design: w = a h + b D, each term at D = 1.25 mm, h/D = 1.3
    wm = np.array([np.mean(p["w"]) for p in pts])
    X = np.c_[[p["h"] for p in pts], [p["D"] for p in pts]]
    c, cov, chi2, dof = _wls(X, wm, wm * se)
    sc = chi2 / dof if dof > 0 and chi2 > dof else 1.0
    e = np.sqrt(np.diag(cov * sc))
    print("FWHM = a h + b D: a = %.2f ± %.2f, b = %.2f ± %.2f; chi^2 %.2f on %d dof%s; at D = 1.25 mm, "
          "h/D = 1.3: a h = %.2f ± %.2f mm, b D = %.2f ± %.2f mm"
          % (c[0], e[0], c[1], e[1], chi2, dof, " (errors x sqrt(chi^2/dof))" if sc > 1 else "",
             1.625 * c[0], 1.625 * e[0], 1.25 * c[1], 1.25 * e[1]))
    for what, L in (("h", [p["h"] for p in pts]), ("D", [p["D"] for p in pts])):
        c1, cov1, chi1, dof1 = _wls(np.c_[np.ones(len(pts))], y - np.log(L), se)
        k = math.exp(c1[0])
        print("FWHM = k %s alone: k = %.2f ± %.3f; chi^2 %.1f on %d dof" % (
            what, k, k * math.sqrt(cov1[0, 0] * max(1.0, chi1 / dof1)), chi1, dof1))
    byname = {p["name"]: p for p in pts}

    def ratio(a, b):
        pa, pb = byname.get(a), byname.get(b)
        if not pa or not pb:
            return None
        r = np.mean(pb["w"]) / np.mean(pa["w"])
        return r, r * pooled * math.sqrt(1.0 / len(pa["w"]) + 1.0 / len(pb["w"]))
    for a, b, say in (("H2.5", "R2.6", "same h = 3.25 mm, D 2.5 -> 1.25 mm (1 if w ~ h, 0.5 if w ~ D)"),
                      ("H2.5", "H0.833", "same h = 3.25 mm, D 2.5 -> 0.833 mm (1 if w ~ h, 0.33 if w ~ D)"),
                      ("R1.3", "R2.6", "same D = 1.25 mm, h 1.625 -> 3.25 mm (2 if w ~ h, 1 if w ~ D)"),
                      ("R1.3", "R2.0", "same D = 1.25 mm, h 1.625 -> 2.5 mm (1.54 if w ~ h, 1 if w ~ D)")):
        r = ratio(a, b)
        if r:
            print("FWHM(%s) / FWHM(%s) = %.2f ± %.2f: %s" % (b, a, r[0], r[1], say))
    # the chord's excess over alpha_min against the band width, across the points
    if all((round(p["D"], 3), p["hr"]) in excess for p in pts):
        from sandsph.critical_taper import critical_taper, delivered_friction
        phi_eff, band = delivered_friction(32.0, 0.0)
        amin = critical_taper(phi_eff, band, 0.0)[0]
        ch = [np.array(excess[(round(p["D"], 3), p["hr"])]) for p in pts]
        mc = [v for v in ch if len(v) > 1]
        sdc = float(np.sqrt(sum(np.var(v, ddof=1) * (len(v) - 1) for v in mc) / sum(len(v) - 1 for v in mc)))
        ex = np.array([v.mean() - amin for v in ch])
        sec = sdc / np.sqrt([len(v) for v in ch])
        X = np.c_[np.ones(len(pts)), wm / 35.0]
        c, cov, chi2, dof = _wls(X, ex, sec)
        sc = chi2 / dof if dof > 0 and chi2 > dof else 1.0
        e = np.sqrt(np.diag(cov * sc))
        print("chord excess (12-14 cm, alpha_min %.2f deg) = c + a_w FWHM/H, H = 35 mm: c = %.2f ± %.2f deg, "
              "a_w = %.1f ± %.1f deg (%.2f ± %.2f deg per mm of FWHM); chi^2 %.2f on %d dof; "
              "chord replicas from %s" % (amin, c[0], e[0], c[1], e[1], c[1] / 35, e[1] / 35, chi2, dof,
                                          os.path.relpath(HSEP_CSV, ROOT)))


def _synthetic(dx, fwhms, x_tops, rng):
    """A jittered lattice (each particle moved by up to 0.25 D) of the
    taper's layer (0.0075..0.0425 m, 0.25 m long) with Gaussian forward
    bands of the given FWHMs dipping 25 deg from the surface at x_tops,
    on a background of 2 % of their peak with 2 % noise."""
    base, top = 0.0075, 0.0425
    gx, gy = np.meshgrid(np.arange(0.0075 + dx / 2, 0.25, dx), np.arange(base + dx / 2, top, dx))
    x = gx.ravel() + rng.uniform(-0.25, 0.25, gx.size) * dx
    y = gy.ravel() + rng.uniform(-0.25, 0.25, gy.size) * dx
    u = np.array([math.cos(math.radians(25.0)), -math.sin(math.radians(25.0))])
    v = 0.02 + 0.02 * rng.standard_normal(x.size)
    for fw, xt in zip(fwhms, x_tops):
        q = (x - xt) * (-u[1]) + (y - top) * u[0]
        v += 0.5 ** ((2.0 * q / fw) ** 2)   # exactly 1/2 at q = fw/2, written apart from FWHM_SIGMA
    return x, y, 1e-3 * v, base


def selftest():
    """Synthetic Gaussian bands of known FWHM through field_widths (the
    detection, the same-band merge, the profiles): the band count exact,
    each width within 10 % (the issue's tolerance) by the fit and by the
    direct reading."""
    rng = np.random.default_rng(7)
    cases = [(0.00125, [3.2 * 0.00125], [0.08]), (0.00125, [6 * 0.00125], [0.08]),
             (0.0025, [3.2 * 0.0025], [0.08]), (0.000833, [12 * 0.000833], [0.08]),
             # two bands 5 cm apart (along x) with different widths: two, not one
             (0.00125, [3.2 * 0.00125, 6 * 0.00125], [0.03, 0.13])]
    npass = nfail = 0
    for dx, fwhms, x_tops in cases:
        x, y, v, base = _synthetic(dx, fwhms, x_tops, rng)
        w, nb, direct = field_widths(x, y, v, dx, base, 0.24)
        fw = float(np.mean(fwhms))
        if nb != len(fwhms):
            print("FAIL dx %.4g mm, FWHM %s mm: %d forward bands measured, %d expected"
                  % (1e3 * dx, " ".join("%.3g" % (1e3 * f) for f in fwhms), nb, len(fwhms)))
            nfail += 1
            continue
        got = float(np.mean(w))
        for what, val in (("fit", got), ("direct", direct)):
            ok = abs(val / fw - 1) <= 0.10
            npass += ok
            nfail += not ok
            print("%s dx %.4g mm, %d band(s), FWHM %.3g mm (%.1f D, mean over bands): %s %.3f mm "
                  "(%+.1f %%, %d segments; tolerance 10 %%)" % (
                      "ok  " if ok else "FAIL", 1e3 * dx, nb, 1e3 * fw, fw / dx, what, 1e3 * val,
                      100 * (val / fw - 1), len(w)))
    print("%d passed, %d failed" % (npass, nfail))
    return 1 if nfail else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", default=RUNS)
    ap.add_argument("--csv", default=CSV)
    ap.add_argument("--table", action="store_true")
    ap.add_argument("--selftest", action="store_true")
    a = ap.parse_args()
    if a.selftest:
        sys.exit(selftest())
    if not a.table:
        measure_all(a.runs, a.csv)
    table(a.csv)


if __name__ == "__main__":
    main()
