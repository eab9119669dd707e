#!/usr/bin/python3
"""Issue 29 item 1: which length carries the beta = 0 taper's excess over
the delivered minimum critical taper, the smoothing length h or the
spacing D? Rows of benchmarks/accuracy/results/h_separation.csv (one per
run of benchmarks/accuracy/h_separation.sh).

  h_separation.py --row RUN --series S --seed N [--csv CSV]   append one run's row
  h_separation.py [--csv CSV] [--window 12 14]                table and fit (markdown)

The fit: excess = alpha - alpha_min = a h/H + b f(D/h), f(u) = u^2 (the
error of a consistent second-order SPH gradient at fixed h goes as
(D/h)^2: the lattice moment error, docs/results.md, "At a fixed h/D").
H = 35 mm, the sand layer's thickness in config/taper_sand_quick.ini
(0.0075..0.0425 m). alpha_min = 12.0 deg, the delivered sand's (phi_eff
30.45, no-slip band friction 26.87; sandsph.critical_taper). Weighted least
squares on the point means, each weighted by 1 / (its standard error)^2
(sd over its replicas / sqrt(n)); a point with fewer than 3 replicas takes
the pooled replica sd; where chi^2 exceeds its degrees of freedom the
errors are scaled by sqrt(chi^2 / dof) (the points scatter more than the
replicas say). Also fitted with f(u) = u. Reported: a, b with standard errors, and the excess
each term predicts at D = 1.25 mm, h/D = 1.3 (the paper's spacing).
"""
import argparse
import csv
import json
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
from sandsph.analysis.wedges import toe_crest_slope  # noqa: E402
from sandsph.critical_taper import critical_taper, delivered_friction  # noqa: E402

CSV = os.path.join(ROOT, "benchmarks", "accuracy", "results", "h_separation.csv")
YTOP = 0.0425        # the layer's top in config/taper_sand_quick.ini
H_LAYER = 0.035      # its thickness, 0.0075..0.0425 m
FIELDS = ["series", "spacing", "h_over_spacing", "h", "seed", "chord_deg", "toe_crest_deg",
          "fit_deg", "chord_10_12_deg", "toe_crest_10_12_deg", "thrusts", "thrusts_forward",
          "decollement_mm", "decollement_band_mm", "on_cone_pct", "sxx_syy_low",
          "particles", "steps", "wall_s"]
PHI_B_NOSLIP = 26.87   # the no-slip base's band friction (docs/results.md), for wedge_stress.py


def decollement(run):
    """Under the wedge (a quarter of the way from the toe to 3 spacings
    before the wall, as benchmarks/accuracy/basal_profile.py) in the last
    snapshot: the median vx/V of each row of one spacing above the base, up
    to 30 mm. The décollement is the steepest rise of that profile between
    two neighbouring rows: its height the midpoint of the two rows (mm above
    the base), its band width (u_max - u_below) / that slope (mm), u_max the
    profile's largest value and u_below its smallest value under the
    décollement (the rows under it creep at 0-0.3 V). The rows are D apart,
    so the width is at least about D."""
    import h5py
    snaps = sorted(f for f in os.listdir(run) if f.startswith("snap_") and f.endswith(".h5"))
    summ = json.load(open(os.path.join(run, "summary.json")))
    with h5py.File(os.path.join(run, snaps[-1]), "r") as f:
        x, v, kind = f["position"][:, :2], f["velocity"][:, :2], f["kind"][...]
    dx, base, fin = float(summ["spacing"]), summ["base_top"], summ["final"]
    V = 0.02   # config/taper_sand_quick.ini's wall speed
    under = (kind == 0) & (x[:, 0] > fin["toe_x"] + 0.25 * (fin["wall_x"] - fin["toe_x"])) \
        & (x[:, 0] < fin["wall_x"] - 3 * dx)
    ys, us = [], []
    for r in range(int(0.030 / dx)):
        m = under & (x[:, 1] >= base + r * dx) & (x[:, 1] < base + (r + 1) * dx)
        if m.sum() > 5:
            ys.append(1e3 * (r + 0.5) * dx)
            us.append(float(np.median(-v[m, 0] / V)))
    ys, us = np.array(ys), np.array(us)
    slope = np.diff(us) / np.diff(ys)
    k = int(np.argmax(slope))
    below = us[: k + 1].min()
    return 0.5 * (ys[k] + ys[k + 1]), (us.max() - below) / slope[k]


def stress_state(run):
    """benchmarks/accuracy/wedge_stress.py on the last snapshot: the share of
    the wedge's rear three quarters on the yield cone (%), and sigma_xx /
    sigma_yy in the middle of the wedge (30-70 % toe to wall), the mean of
    its medians over the lower three fifths of the local height."""
    import subprocess
    out = subprocess.run([sys.executable, os.path.join(ROOT, "benchmarks", "accuracy", "wedge_stress.py"),
                          str(PHI_B_NOSLIP), run], capture_output=True, text=True,
                         env=dict(os.environ, PYTHONPATH=os.path.join(ROOT, "python"))).stdout
    name = "| %s |" % os.path.basename(run.rstrip("/"))
    lines = [ln for ln in out.splitlines() if ln.startswith(name)]
    cone = float(lines[0].split("|")[3].split("%")[0])
    fifths = lines[-1].split("|")[3:6]
    ratio = float(np.mean([float(c.split(",")[2]) for c in fifths]))
    return cone, ratio


def window(rows, lo, hi):
    w = [r for r in rows if lo - 1e-4 <= float(r["shortening"]) <= hi + 1e-4]
    if not w:
        return float("nan"), float("nan"), float("nan")
    return (float(np.nanmean([float(r["alpha_mean"]) for r in w])),
            float(np.mean([toe_crest_slope(r, YTOP) for r in w])),
            float(np.mean([float(r["alpha"]) for r in w])))


def row(run, series, seed, path):
    rows = list(csv.DictReader(open(os.path.join(run, "analysis.csv"))))
    summ = json.load(open(os.path.join(run, "summary.json")))
    tim = json.load(open(os.path.join(run, "timings.json")))
    res = [ln for ln in open(os.path.join(run, "config.ini"))] if os.path.exists(
        os.path.join(run, "config.ini")) else []
    dx = float(summ["spacing"])
    hr = next((float(ln.split("=")[1].split(";")[0]) for ln in res
               if ln.split("=")[0].strip() == "h_over_spacing"), float("nan"))
    c14, t14, f14 = window(rows, 0.12, 0.14)
    c12, t12, _ = window(rows, 0.10, 0.12)
    th = summ.get("thrusts", [])
    dec, band = decollement(run)
    cone, ratio = stress_state(run)
    out = dict(series=series, spacing="%.6g" % dx, h_over_spacing="%.3g" % hr,
               h="%.6g" % (hr * dx), seed=seed, chord_deg="%.3f" % c14,
               toe_crest_deg="%.3f" % t14, fit_deg="%.3f" % f14, chord_10_12_deg="%.3f" % c12,
               toe_crest_10_12_deg="%.3f" % t12, thrusts=len(th),
               thrusts_forward=sum(t.get("vergence") == "forward" for t in th),
               decollement_mm="%.2f" % dec, decollement_band_mm="%.2f" % band,
               on_cone_pct="%.0f" % cone, sxx_syy_low="%.2f" % ratio,
               particles=tim.get("particles"), steps=tim.get("steps"),
               wall_s="%.0f" % tim.get("wall_s", float("nan")))
    append_row(path, FIELDS, out)


def append_row(path, fields, out):
    """One run's row at the end of the CSV (its header first if new), and
    on stdout."""
    new = not os.path.exists(path)
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fields)
        if new:
            w.writeheader()
        w.writerow(out)
    print(",".join(str(out[k]) for k in fields))


def points(path, cols):
    """The runs grouped by (spacing, h/D): a list of dicts with the series,
    D (m), h/D, h (m), n and, per column, the replicas' values."""
    pts = {}
    for r in csv.DictReader(open(path)):
        k = (float(r["spacing"]), float(r["h_over_spacing"]))
        p = pts.setdefault(k, dict(series=r["series"], D=k[0], hr=k[1], h=float(r["h"]),
                                   seeds=[], **{c: [] for c in cols}))
        p["seeds"].append(r["seed"])
        for c in cols:
            p[c].append(float(r[c]))
    return [pts[k] for k in sorted(pts, key=lambda k: (-k[0], k[1]))]


def ms(v):
    v = np.asarray(v, float)
    return "%.2f ± %.2f°" % (v.mean(), v.std(ddof=1)) if len(v) > 1 else "%.2f° (1 run)" % v[0]


def wls(X, y, se):
    """Weighted least squares y = X c with the standard errors se of y:
    coefficients, their covariance, chi^2 and its degrees of freedom."""
    w = 1.0 / np.asarray(se) ** 2
    A = X * np.sqrt(w)[:, None]
    cov = np.linalg.inv(A.T @ A)
    c = cov @ (A.T @ (y * np.sqrt(w)))
    r = (y - X @ c) * np.sqrt(w)
    return c, cov, float(r @ r), len(y) - X.shape[1]


F = {"(D/h)^2": lambda u: u ** 2, "D/h": lambda u: u}


def fit(path):
    cols = ["chord_deg", "toe_crest_deg", "fit_deg", "chord_10_12_deg", "toe_crest_10_12_deg",
            "thrusts_forward", "decollement_mm", "decollement_band_mm", "on_cone_pct",
            "sxx_syy_low", "wall_s"]
    pts = points(path, cols)
    phi_eff, band = delivered_friction(32.0, 0.0)
    amin = critical_taper(phi_eff, band, 0.0)[0]
    print("| series | D | h/D | h | replicas (seeds) | chord 12–14 cm | toe–crest 12–14 cm | "
          "20–80 % fit 12–14 cm | chord 10–12 cm | toe–crest 10–12 cm | forward thrusts | "
          "décollement height | its band width | on the cone | σxx/σyy | wall time per run (range) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for p in pts:
        mm = lambda v: "%.1f mm" % np.mean(v) + (" ± %.1f" % np.std(v, ddof=1) if len(v) > 1 else "")
        print("| %s | %.3g mm | %.2g | %.3g mm | %d (%s) | %s | %s | %s | %s | %s | %s | %s | %s | "
              "%.0f %% | %.2f | %s s |" % (
            p["series"], 1e3 * p["D"], p["hr"], 1e3 * p["h"], len(p["seeds"]), " ".join(p["seeds"]),
            ms(p["chord_deg"]), ms(p["toe_crest_deg"]), ms(p["fit_deg"]), ms(p["chord_10_12_deg"]),
            ms(p["toe_crest_10_12_deg"]), "–".join("%d" % t for t in sorted({min(p["thrusts_forward"]), max(p["thrusts_forward"])})),
            mm(p["decollement_mm"]), mm(p["decollement_band_mm"]), np.mean(p["on_cone_pct"]),
            np.mean(p["sxx_syy_low"]), "%.0f" % min(p["wall_s"]) + (
                "–%.0f" % max(p["wall_s"]) if len(p["wall_s"]) > 1 else "")))
    print("\nexcess = α − α_min, α_min = %.2f° (delivered: φ_eff %.2f°, band friction %.2f°); "
          "H = %.0f mm" % (amin, phi_eff, band, 1e3 * H_LAYER))
    if len(pts) < 3:
        print("fewer than 3 points: no fit")
        return
    for col in ("toe_crest_deg", "chord_deg", "toe_crest_10_12_deg", "chord_10_12_deg"):
        sds = [np.std(p[col], ddof=1) for p in pts if len(p[col]) > 1]
        dof_sd = sum(len(p[col]) - 1 for p in pts if len(p[col]) > 1)
        pooled = float(np.sqrt(np.sum([np.var(p[col], ddof=1) * (len(p[col]) - 1)
                                       for p in pts if len(p[col]) > 1]) / dof_sd)) if sds else None
        y = np.array([np.mean(p[col]) - amin for p in pts])
        n = np.array([len(p[col]) for p in pts], float)
        sd = np.array([np.std(p[col], ddof=1) if len(p[col]) > 2 else (pooled or 1.0)
                       for p in pts])
        se = sd / np.sqrt(n)
        ib = [i for i, p in enumerate(pts) if abs(p["D"] - 0.00125) < 1e-7 and abs(p["hr"] - 1.3) < 1e-6]
        yb = float(y[ib[0]]) if ib else float("nan")
        print("\n%s: replica sd pooled %s" % (
            col, "%.2f° (%d degrees of freedom)" % (pooled, dof_sd) if pooled else
            "unknown (no point has 2 replicas): errors scaled by the misfit"))
        for fname, f in F.items():
            X = np.c_[[p["h"] / H_LAYER for p in pts], [f(p["D"] / p["h"]) for p in pts]]
            c, cov, chi2, dof = wls(X, y, se)
            if pooled is None:   # no replica scatter: scale by the misfit (needs dof > 0)
                cov = cov * (chi2 / dof if dof > 0 else float("nan"))
            elif dof > 0 and chi2 > dof:   # the points scatter more than their replicas say
                cov = cov * (chi2 / dof)
            e = np.sqrt(np.diag(cov))
            ref = np.array([0.001625 / H_LAYER, f(1 / 1.3)])   # D = 1.25 mm, h/D = 1.3
            t1, t2 = c * ref
            e1, e2 = e * ref
            verdict = []
            for name, t, et in (("a h/H", t1, e1), ("b f", t2, e2)):
                verdict.append("%s = %.2f ± %.2f°" % (name, t, et))
            sig = [abs(t) > 2 * et for t, et in ((t1, e1), (t2, e2))]
            if pooled is None:
                say = ("no replica scatter yet, so no verdict (the errors above are the misfit's, "
                       "on %d degree(s) of freedom)" % dof)
            elif sig[0] and not sig[1]:
                say = "the h/H term carries it"
            elif sig[1] and not sig[0]:
                say = "the %s term carries it" % fname
            elif all(sig):
                say = "both terms are resolved"
            else:
                worst = max(e1 / max(abs(t1), 1e-9), e2 / max(abs(t2), 1e-9))
                say = ("not separated: to bring the larger of the two relative errors (%.2f) to "
                       "1/2 needs about %.0f times the replicas" % (worst, (2 * worst) ** 2))
            print("  f = %s: a = %.1f ± %.1f°, b = %.2f ± %.2f°; chi^2 %.2f on %d dof (errors x "
                  "sqrt(chi^2/dof) where > 1); at "
                  "D = 1.25 mm, h/D = 1.3 (measured excess %.2f°): %s: %s"
                  % (fname, c[0], e[0], c[1], e[1], chi2, dof, yb, "; ".join(verdict), say))
        # does the excess vanish with h? excess = c + a h/H (no Delta term)
        X = np.c_[np.ones(len(pts)), [p["h"] / H_LAYER for p in pts]]
        c, cov, chi2, dof = wls(X, y, se)
        if pooled is None or (dof > 0 and chi2 > dof):
            cov = cov * (chi2 / dof if dof > 0 else float("nan"))
        e = np.sqrt(np.diag(cov))
        print("  excess = c + a h/H: c = %.2f ± %.2f°, a = %.1f ± %.1f°; chi^2 %.2f on %d dof"
              % (c[0], e[0], c[1], e[1], chi2, dof))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--csv", default=CSV)
    ap.add_argument("--row", metavar="RUN")
    ap.add_argument("--series")
    ap.add_argument("--seed")
    a = ap.parse_args()
    if a.row:
        row(a.row, a.series, a.seed, a.csv)
        return
    fit(a.csv)


if __name__ == "__main__":
    main()
