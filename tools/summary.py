#!/usr/bin/python3
"""The result of a sandsph run in a short table: the slopes at the end
(alpha, or alpha_p / alpha_r; mean and spread over the last 2 cm), the
taper against the critical taper, v_rms / V, the thrusts and their dips,
and the paper's numbers for the scene where it gives them (Tables 2-3,
the stable wedge); for an infinite slope the basal friction; for an
extension run (the pusher moves away from the sand) the normal faults,
their dips and throws and the graben width against the Coulomb, Roscoe
and Arthur dips. A measure that cannot apply reads "not measured because
...". The run is analysed first (tools/analyze_run.py) when it has no
analysis yet.

    tools/summary.py RUN_DIR... [--reanalyze] [--json]

Writes the numbers into RUN_DIR/summary.json as its "result" entry
(docs/analysis.md) and prints the table (--json: the entry as JSON).
"""
import argparse
import json
import os
import sys

import _find_package  # noqa: F401  (python/ when the sandsph package is not installed)
from sandsph.analysis.results import clean  # noqa: E402
from sandsph.analysis.summary import summarize, table  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dirs", nargs="+")
    ap.add_argument("--reanalyze", action="store_true", help="run the analysis again first")
    ap.add_argument("--json", action="store_true", help="print the result entry as JSON")
    args = ap.parse_args(argv)
    status = 0
    for d in args.run_dirs:
        if not os.path.isdir(d):
            print("summary.py: %s: not a directory" % d, file=sys.stderr)
            status = 2
            continue
        try:
            res = summarize(d, reanalyze=args.reanalyze)
        except ValueError as e:
            print("summary.py: %s" % e, file=sys.stderr)
            status = 2
            continue
        print(json.dumps(clean(res), indent=1, sort_keys=True) if args.json else table(res))
        if not args.json:
            print("(%s)" % os.path.join(d, "summary.json"))
    return status


if __name__ == "__main__":
    sys.exit(main())
