#!/usr/bin/python3
"""How far apart are two runs of the same loading? The qs_auto measures
(docs/performance.md, "quasi_static = auto") for `auto` and `ref` (all
targets / 4), each from study.sh qs_auto's run and qs_scatter's repeats
from slightly different initial states (qs_<scene>_<loading>_gN: the
damped geostatic stage kept going to N steps). Prints, per measure, each
run's value, the mean and standard deviation of each loading, and
auto - ref with its standard error. Markdown.

    /usr/bin/python3 benchmarks/accuracy/qs_scatter.py [RUNS=runs/accuracy]
"""
import csv
import glob
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "python"))
from sandsph.analysis.wedges import toe_crest_slope  # noqa: E402

TAPER_YTOP = 0.0425  # the layer's top in config/taper_sand_quick.ini


def rows(run):
    f = os.path.join(run, "analysis.csv")
    if not os.path.exists(os.path.join(run, "timings.json")) or not os.path.exists(f):
        return None   # unfinished
    return list(csv.DictReader(open(f)))


def window_mean(rs, lo, hi, fn):
    v = [fn(r) for r in rs if lo - 1e-4 <= float(r["shortening"]) <= hi + 1e-4]
    v = [x for x in v if np.isfinite(x)]
    return float(np.mean(v)) if len(v) >= 3 else float("nan")


def toe_crest(r):
    return toe_crest_slope(r, TAPER_YTOP)


# (label, scene, window lo, hi, value of a row)
MEASURES = [
    ("β = 0 taper, 10–14 cm, 20–80 % fit", "taper", 0.10, 0.14, lambda r: float(r["taper"])),
    ("β = 0 taper, 10–14 cm, toe–crest", "taper", 0.10, 0.14, toe_crest),
    ("S-point, 5–10 cm, α_p", "spoint", 0.05, 0.10, lambda r: float(r["alpha_p"])),
    ("S-point, 5–10 cm, α_r", "spoint", 0.05, 0.10, lambda r: float(r["alpha_r"])),
    ("type I 15° backstop, 28–30 cm, α_p", "backstop1_15", 0.28, 0.30, lambda r: float(r["alpha_p"])),
    ("type I 15° backstop, 28–30 cm, α_r", "backstop1_15", 0.28, 0.30, lambda r: float(r["alpha_r"])),
]


def members(runs, scene, loading):
    out = []
    for d in [os.path.join(runs, "qs_%s_%s" % (scene, loading))] + sorted(
            glob.glob(os.path.join(runs, "qs_%s_%s_g*" % (scene, loading)))):
        rs = rows(d)
        if rs is not None:
            out.append((os.path.basename(d), rs))
    return out


def main(argv):
    runs = argv[0] if argv else "runs/accuracy"
    print("| measure | auto runs | auto mean ± sd | ref runs | ref mean ± sd | auto − ref ± se |")
    print("|---|---|---|---|---|---|")
    for label, scene, lo, hi, fn in MEASURES:
        vals = {}
        for loading in ("auto", "ref"):
            vals[loading] = [window_mean(rs, lo, hi, fn) for _, rs in members(runs, scene, loading)]
            vals[loading] = [v for v in vals[loading] if np.isfinite(v)]
        cells = []
        stats = {}
        for loading in ("auto", "ref"):
            v = np.array(vals[loading])
            sd = float(np.std(v, ddof=1)) if len(v) > 1 else float("nan")
            stats[loading] = (float(np.mean(v)) if len(v) else float("nan"), sd, len(v))
            cells += [" / ".join("%.1f" % x for x in v) or "–",
                      "%.2f ± %.2f (n %d)" % stats[loading] if len(v) else "–"]
        (ma, sa, na), (mr, sr, nr) = stats["auto"], stats["ref"]
        if na > 1 and nr > 1:
            diff = "%+.2f ± %.2f" % (ma - mr, math.sqrt(sa ** 2 / na + sr ** 2 / nr))
        elif na > 1:   # ref without repeats: its scatter taken as auto's
            diff = "%+.2f ± %.2f (auto's sd taken for ref too)" % (ma - mr, sa * math.sqrt(1 / na + 1 / nr))
        else:
            diff = "%+.2f" % (ma - mr) if na and nr else "–"
        print("| %s | %s | %s | %s | %s | %s |" % (label, cells[0], cells[1], cells[2], cells[3], diff))


if __name__ == "__main__":
    main(sys.argv[1:])
