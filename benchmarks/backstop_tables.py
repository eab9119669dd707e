#!/usr/bin/python3
"""Our prowedge and retrowedge slopes after 30 cm of indentation next to
the paper's Tables 2 (phi_b = 25.3, sand base) and 3 (phi = 10 weak
base), from the quick runs in runs/ (benchmarks/validation_quick.sh
backstop spoint_long spoint_long_weak), or with --variant paper from the
runs of the _paper.ini files (the 1.25 mm runs in runs/gallery, made with
--set run.quasi_static=auto). Slopes: mean and standard deviation over
the snapshots of the last 2 cm, by the analysis's 20-80 % height fit
(alpha_p, alpha_r), by the toe-crest chord (alpha_p_mean, alpha_r_mean)
and by the toe tangent (alpha_p_tangent, alpha_r_tangent; docs/analysis.md,
"Which slope"); a run that is missing is
listed as not run. Prints markdown.

  PYTHONPATH=python benchmarks/backstop_tables.py [RUNS_DIR] [--variant quick|paper]
"""
import argparse
import os

import numpy as np

import sandsph.analysis.analyze_run as ar
import sandsph.paper as pp

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (alpha_p, alpha_r) after 30 cm: the paper's Tables 2 and 3 (sandsph.paper)
PAPER = {"": pp.TABLE2, "_weak": pp.TABLE3}
TYPES = {1: "I", 2: "II", 3: "III"}
# effective-indenter inclinations (paper section 5.2, Fig. 18; sand base,
# "similar" on the weak base); type I 15 and 30: no angle given
PAPER_EI = {(1, 15): "above the face", (1, 30): "thin, along the face", (1, 75): "62",
            (2, 15): "70", (2, 30): "70", (2, 75): "70",
            (3, 15): "40", (3, 30): "45", (3, 75): "67"}


def effective_indenter(run_dir):
    """Median ei_angle over 2-6 cm and over 2-30 cm of shortening (with
    its quartiles) and the E.I. area at 10 cm (cm^2)."""
    _, rows, _ = ar.load_results(run_dir)
    sh = np.array([r["shortening"] for r in rows], float)
    a = np.array([r.get("ei_angle", np.nan) for r in rows], float)
    area = np.array([r.get("ei_area", np.nan) for r in rows], float)
    out = []
    for lo, hi in ((0.02, 0.06), (0.02, 0.30)):
        m = (sh >= lo - 1e-4) & (sh <= hi + 1e-4) & np.isfinite(a)
        out.append((float(np.median(a[m])), float(np.percentile(a[m], 25)),
                    float(np.percentile(a[m], 75))) if m.any() else (np.nan,) * 3)
    k = int(np.argmin(np.abs(sh - 0.10))) if len(sh) else None
    return out[0], out[1], 1e4 * area[k] if k is not None else np.nan


READINGS = (("fit", ""), ("chord", "_mean"), ("tangent", "_tangent"))


def measured(run_dir, end=0.30, window=0.02):
    """{reading: ((mean, std) of alpha_p, (mean, std) of alpha_r)} over
    [end - window, end] for the three readings, wall s, and the shortening
    reached; a run that stopped early (a blow-up) is measured over the last
    `window` it reached."""
    _, rows, _ = ar.load_results(run_dir)
    sh = np.array([r["shortening"] for r in rows], float)
    if not len(sh):
        return None
    reached = float(sh.max())
    end = min(end, reached)
    sel = (sh <= end + 1e-4) & (sh >= end - window - 1e-4)
    out = {}
    for reading, suffix in READINGS:
        pair = []
        for k in ("alpha_p" + suffix, "alpha_r" + suffix):
            v = np.array([r.get(k, np.nan) for r in rows], float)[sel]
            v = v[np.isfinite(v)]
            pair.append((float(v.mean()), float(v.std())) if len(v) else (np.nan, np.nan))
        out[reading] = pair
    wall = np.nan
    tj = os.path.join(run_dir, "timings.json")
    if os.path.exists(tj):
        import json
        with open(tj) as fh:
            wall = json.load(fh).get("wall_s", np.nan)
    return out, wall, end


def _diffs(label, d):
    d = np.asarray(d, float)
    return ("%s %+.1f° (std %.1f°, mean |·| %.1f°)" % (label, d.mean(), d.std(), np.abs(d).mean())
            if len(d) else "%s –" % label)


def main():
    ap_ = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap_.add_argument("runs", nargs="?", default=os.path.join(ROOT, "runs"))
    ap_.add_argument("--variant", choices=("quick", "paper"), default="quick",
                     help="which scene files' runs: NAME_quick (default) or NAME_paper")
    args = ap_.parse_args()
    runs, var = args.runs, args.variant
    names = [r for r, _ in READINGS]
    allb = {r: ([], []) for r in names}   # the backstops of both bases (not the S-points)
    for base, title in (("", "sand base, phi_b = 25.3 (paper Table 2)"),
                        ("_weak", "phi = 10 weak base (paper Table 3)")):
        print("\n%s, %s runs\n" % (title, var))
        print("| indenter | α_p fit | α_p chord | α_p tangent | α_p paper | α_r fit | α_r chord "
              "| α_r tangent | α_r paper | push wall time |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        keys = ["spoint"] + [(t, a) for t in (1, 2, 3) for a in (15, 30, 75)]
        diffs = {r: ([], []) for r in names}
        for key in keys:
            if key == "spoint":
                name, label = "spoint_long%s_%s" % (base, var), "S-point (double length)"
            else:
                name = "backstop_type%d_%d%s_%s" % (key[0], key[1], base, var)
                label = "type %s, %d deg" % (TYPES[key[0]], key[1])
            pp, pr = PAPER[base][key]
            d = os.path.join(runs, name)
            done = os.path.exists(os.path.join(d, "timings.json"))
            m = measured(d) if done else None
            if m is None:
                print("| %s | not run | | | %.1f | not run | | | %.1f | |" % (label, pp, pr))
                continue
            sl, wall, end = m
            if end < 0.30 - 1e-3:
                label += " (stopped at %.1f cm, slopes there)" % (100 * end)
                wtxt = "–"
            else:
                for r in names:
                    diffs[r][0].append(sl[r][0][0] - pp)
                    diffs[r][1].append(sl[r][1][0] - pr)
                    if key != "spoint":
                        allb[r][0].append(sl[r][0][0] - pp)
                        allb[r][1].append(sl[r][1][0] - pr)
                wtxt = "%.0f s" % wall
            (ap, sp), (arr, sr_) = sl["fit"]
            print("| %s | %.1f ± %.1f | %.1f | %.1f | %.1f | %.1f ± %.1f | %.1f | %.1f | %.1f | %s |"
                  % (label, ap, sp, sl["chord"][0][0], sl["tangent"][0][0], pp, arr, sr_,
                     sl["chord"][1][0], sl["tangent"][1][0], pr, wtxt))
        if diffs["fit"][0]:
            print("\nours − paper over the %d runs that reached 30 cm: %s"
                  % (len(diffs["fit"][0]), "; ".join(
                      "%s: %s, %s" % (r, _diffs("α_p", diffs[r][0]), _diffs("α_r", diffs[r][1]))
                      for r in names)))
    n = len(allb["fit"][0])
    if n:
        print("\nthe %d backstop runs of both bases that reached 30 cm (not the S-points), ours − "
              "paper: %s" % (n, "; ".join("%s: %s, %s" % (r, _diffs("α_p", allb[r][0]),
                                                           _diffs("α_r", allb[r][1]))
                                          for r in names)))
    print("\neffective indenter inclination (deg from the base, sediment side; medians over "
          "the snapshot pairs, [quartiles]; area of its sand at 10 cm)\n")
    print("| indenter | paper | sand: 2-6 cm | sand: 2-30 cm | sand: area | weak: 2-6 cm | "
          "weak: 2-30 cm | weak: area |")
    print("|---|---|---|---|---|---|---|---|")
    for t in (1, 2, 3):
        for a in (15, 30, 75):
            cells = []
            for base in ("", "_weak"):
                d = os.path.join(runs, "backstop_type%d_%d%s_%s" % (t, a, base, var))
                if not os.path.exists(os.path.join(d, "timings.json")):
                    cells += ["not run"] * 3
                    continue
                early, whole, area = effective_indenter(d)
                cells += ["%.1f" % early[0], "%.1f [%.1f, %.1f]" % whole, "%.1f cm²" % area]
            print("| type %s, %d deg | %s | %s |" % (TYPES[t], a, PAPER_EI[(t, a)], " | ".join(cells)))


if __name__ == "__main__":
    main()
