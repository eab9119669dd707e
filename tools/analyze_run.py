#!/usr/bin/python3
"""Measurements of a sandsph run: surface slopes, toes, wedge size and
thrusts per snapshot, or the basal friction of an infinite-slope run.

    tools/analyze_run.py RUN_DIR [--mode auto|single|double|slope|extension]
        [--field rate|increment] [--lo 0.2] [--hi 0.8] [--threshold M]
        [--phi-b DEG] [--quiet]

Writes into RUN_DIR:

  analysis.csv   one row per snapshot (columns below, docs/analysis.md)
  thrusts.csv    the thrusts in the order they reached the surface
                 (single and double modes)
  summary.json   the scene's parameters, the critical taper predictions,
                 the last row, the thrusts; for slope runs the mean
                 basal friction

Modes (auto: from config.ini): 'slope' when [domain] periodic_x is true
(infinite slope, paper eqs. 10-12); 'extension' when the pusher moves
away from the sand (normal faults, their dips and throws, grabens);
'double' (doubly vergent wedge: S-point, indenters) when more than one
wall moves; else 'single' (accretionary wedge against the mobile wall).
The pusher is the wall named by [analysis] pusher, else the tallest
mobile wall of any shape (box, segment, polygon, circle); its face at a
snapshot is its initial face towards the sand plus the shortening (its
travel) in the direction of its velocity.

Columns, single/double: snapshot, time, shortening, stage, alpha, taper,
alpha_p, alpha_r, taper_p, taper_r, toe_x, toe_fit_x, toe_r_x, crest_x,
crest_y, height, length, wall_x, volume_change (soil volume sum m/rho
relative to the first snapshot), n_bands_forward, n_bands_backward (bands
reaching the surface in that snapshot), ei_angle, ei_area (indenter scenes:
the effective indenter between this snapshot and the one before, paper
Fig. 18; docs/analysis.md), alpha_mean, alpha_p_mean, alpha_r_mean (the
toe-crest chords), alpha_tangent, alpha_p_tangent, alpha_r_tangent (the
toe tangents; docs/analysis.md, "Which slope"). Single: alpha/taper, toe_x = the
wedge toe, length = from the toe to the wall end of the envelope.
Double: alpha_p/alpha_r (prowedge/retrowedge), toe_x = prowedge toe,
toe_r_x = retrowedge toe, length = toe to toe. alpha* are relative to
the horizontal (gravity), taper* to the base; lengths in m, angles in deg.

Columns, slope: snapshot, time, stage, phi_b, N, T, n_base, vx_mean.

Columns, extension: snapshot, time, extension (= shortening, the
pusher's travel away from the sand), shortening, stage, wall_x,
volume_change, n_faults_towards, n_faults_away (normal faults reaching the
surface that dip towards / away from the receding wall), surface_drop (the
lowest surface below the initial layer top, m). thrusts.csv then holds
the normal faults (vergence towards / away) and summary.json's
"extension" entry the fault pattern at the end (dip, dip_top, throw,
x_top per fault; the grabens; the Coulomb / Roscoe / Arthur dips).
"""
import argparse
import os
import sys

import _find_package  # noqa: F401  (python/ when the sandsph package is not installed)
from sandsph.analysis.analyze_run import analyze


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--mode", choices=("auto", "single", "double", "slope", "extension"), default="auto")
    ap.add_argument("--field", choices=("rate", "increment"), default="rate",
                    help="thrust activity: plastic_rate of the snapshot (default) or the "
                         "increment of plastic_strain since the previous snapshot")
    ap.add_argument("--lo", type=float, default=0.2, help="fit window start (fraction of the flank)")
    ap.add_argument("--hi", type=float, default=0.8, help="fit window end (fraction of the flank)")
    ap.add_argument("--threshold", type=float, default=None,
                    help="toe threshold above y_ref (m; default 2 spacings above a layer, half a "
                         "spacing on a bare base)")
    ap.add_argument("--phi-b", type=float, default=None,
                    help="basal friction for the critical taper (default: weak_base friction "
                         "or 0.79 phi)")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    if not os.path.isdir(args.run_dir):
        print("analyze_run.py: %s: not a directory" % args.run_dir, file=sys.stderr)
        return 2
    try:
        analyze(args.run_dir, args.mode, args.field, args.lo, args.hi, args.threshold,
                args.phi_b, args.quiet)
    except ValueError as e:
        print("analyze_run.py: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
