#!/usr/bin/python3
"""Figures of parameter studies over several sandsph runs (paper Figs. 1,
7-9, 12, 13, 15). Each takes run directories; a run without summary.json /
analysis.csv is analysed first (tools/analyze_run.py). Needs no display.

    tools/plot_studies.py slope RUN_DIR... [--phi-b 25.3 ...] [--phi 32]
        slope vs shortening (alpha for single wedges, alpha_p and alpha_r
        for doubly vergent ones) with the critical taper alpha_min/alpha_max
        and the angle of repose (Figs. 7, 12, 15)
    tools/plot_studies.py thrusts RUN_DIR...
        thrust dips (near the surface, from the base) in the order the
        thrusts reach the surface, forward and backward, with the Roscoe,
        Arthur and Coulomb dips for sigma_1 parallel to the base and
        inclined by Psi_b; and the shortening at which each reached the
        surface (Figs. 8, 13)
    tools/plot_studies.py calibration RUN_DIR... [--include-static]
        basal friction phi_b vs internal friction phi of infinite-slope
        runs, per slope angle, with least-squares lines through the origin
        (Fig. 1); tilting-table runs (slope_ramp_*.ini) are their own group
    tools/plot_studies.py taper RUN_DIR... [--phi-b 25.3 10] [--shortening M]
        taper alpha + beta vs basal dip beta, with both critical taper
        curves for each phi_b (Fig. 9)
    tools/plot_studies.py panels RUN_DIR... [--shortening M ...]
        [--fields markers,eps_p] [--xlim X0 X1] [--clip 97] [--ei]
        particle fields side by side: a row per run, a column per field
        and shortening (Figs. 16, 17, 19, 20); one colour scale per field
        for all its panels, topped at the --clip percentile of their soil;
        --ei marks the effective indenter's front (indenter scenes, Fig. 18)
    tools/plot_studies.py table RUN_DIR... [--shortening M] [--window 0.02]
        a markdown table of the slopes (mean and std over the last
        `window` of shortening; Tables 2, 3); prints, writes no file

Common options: --out FILE.png or FILE.pdf (default: study_<kind>.png in the current
directory), --labels A,B,... (legend names; default the run names),
--dpi N. The output path is printed; calibration and taper also print
their numbers.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import _find_package  # noqa: E402,F401  (python/ when the sandsph package is not installed)
from sandsph.plots import studies as ps  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("kind", choices=("slope", "thrusts", "calibration", "taper", "panels", "table"))
    ap.add_argument("run_dirs", nargs="+")
    ap.add_argument("--out", help="figure path, .png or .pdf (default study_<kind>.png)")
    ap.add_argument("--labels", help="comma-separated legend names, one per run")
    ap.add_argument("--phi-b", type=float, nargs="+", help="basal friction(s) for the critical taper "
                    "lines (default: each run's summary.json phi_b)")
    ap.add_argument("--phi", type=float, help="internal friction (default: the runs')")
    ap.add_argument("--shortening", type=float, nargs="+", help="taper: use the row nearest "
                    "this shortening (m; default the last); panels: one column per shortening")
    ap.add_argument("--xlim", type=float, nargs=2, metavar=("X0", "X1"),
                    help="panels: x range (m; default the soil's)")
    ap.add_argument("--ei", action="store_true",
                    help="panels: mark the effective indenter's front (indenter scenes)")
    ap.add_argument("--clip", type=float, default=97.0,
                    help="panels: percentile of all panels' values that tops each colour scale")
    ap.add_argument("--fields", default="markers,eps_p",
                    help="panels: comma-separated fields (tools/plot_run.py names)")
    ap.add_argument("--include-static", action="store_true",
                    help="calibration: fit also the runs whose layer did not slide")
    ap.add_argument("--window", type=float, default=0.02,
                    help="table: average the slopes over this much shortening (m) up to it")
    ap.add_argument("--dpi", type=int, default=150)
    args = ap.parse_args(argv)
    for d in args.run_dirs:
        if not os.path.isdir(d):
            print("plot_studies.py: %s: not a directory" % d, file=sys.stderr)
            return 2
    out = args.out or "study_%s.png" % args.kind
    if args.kind == "panels":
        labels = ([x.strip() for x in args.labels.split(",")] if args.labels
                  else [os.path.basename(os.path.abspath(d)) for d in args.run_dirs])
        if len(labels) != len(args.run_dirs):
            raise SystemExit("plot_studies.py: --labels needs %d names" % len(args.run_dirs))
        ps.plot_panels(args.run_dirs, labels, out, args.dpi, args.shortening,
                    [f.strip() for f in args.fields.split(",")], xlim=args.xlim, clip=args.clip,
                    ei=args.ei)
        return 0
    runs = ps.load(args.run_dirs)
    labels = ps.labels_for(runs, args.labels)
    if args.kind == "table":
        ps.slope_table(runs, labels, args.shortening[0] if args.shortening else None, args.window)
        return 0
    if args.kind == "slope":
        ps.plot_slope(runs, labels, out, args.dpi, args.phi_b, args.phi)
    elif args.kind == "thrusts":
        ps.plot_thrusts(runs, labels, out, args.dpi)
    elif args.kind == "calibration":
        ps.plot_calibration(runs, labels, out, args.dpi, args.include_static)
    else:
        ps.plot_taper(runs, labels, out, args.dpi, args.phi_b,
                   args.shortening[0] if args.shortening else None)
    return 0


if __name__ == "__main__":
    sys.exit(main())
