"""The push stage of three paper scenes, short, on two layouts: 1 rank x 1
thread and 2 ranks x 2 threads (oversubscribed). Checks

(a) every dataset and attribute of every snapshot (particles by global
    id; all but the build/command text and n_ranks) and series.csv
    bit-identical between the layouts, for what check_determinism.py does
    not run: segment walls, a polygon wall, the S-point's basal film
    (a mobile box wall lying on the base), `quasi_static = auto`, the k0
    geostatic method, and the push of a paper scene over thousands of
    steps with thrusts forming;
(b) the slopes and thrusts of the 1x1 run (sandsph.analysis.analyze_run,
    the analysis of `sandsph analyze` and tools/analyze_run.py) in bands
    around the values below.

The values (measured 2026-12-22 on HEAD 15349a0; 1x1 and 2x2 give the
same bits), each with what moved it: a 5% shorter time step
(`--set time.cfl=0.19`: every bit changes, the physics does not) and the
sand's friction 34 instead of 32 deg (`--set
material.quartz_sand.friction=34`):

| run | measure | value | cfl 0.19 | phi 34 | band |
|---|---|---|---|---|---|
| shortening_quick, 2 cm (1) | slope alpha | 10.57 | 10.57 | 10.15 | +-0.3 |
| | forward thrusts | 2 | 2 | 1 | +-1 |
| spoint_quick, 4 cm (2) | alpha_p | 18.36 | 18.36 | 16.32 | +-0.5 |
| | alpha_r | 31.56 | 31.56 | nan | +-1 |
| | forward / backward thrusts | 2 / 1 | 2 / 1 | 1 / 1 | +-1 |
| backstop_type2_30_quick, 4 cm (3) | alpha_p | 22.15 | 22.28 | 22.94 | +-1 |
| | height (cm) | 1.705 | 1.727 | 1.693 | +-3% |
| | forward thrusts | 2 | 1 | 2 | +-1 |

(1) `--set run.shortening=0.02 --set output.snapshot_shortening=0.005`;
    docs/results.md (the 14 cm demo on 2 ranks) lists 10.6 deg at 2 cm and
    the same two thrusts (at 0.5 and 1.0 cm, dips 29.3 and 24.2 deg). The
    slope at 2 cm is mostly the pre-existing 10 deg wedge, hence the
    narrow band: the 5% time step leaves it to 0.01 deg.
(2) `--set run.shortening=0.04`; docs/results.md (10 cm, 2 ranks) lists
    18.3 and 31.7 deg at 4 cm. At 3 cm alpha_r is undefined (too few
    surface bins on the retro flank), hence 4 cm.
(3) segment walls, `--set run.shortening=0.04 --set geostatic.method=k0
    --set run.quasi_static=auto` (E x 0.67, V x 0.83); not in
    docs/results.md (its runs go 30 cm from a damped start). The young
    doubly vergent wedge is chaotic: alpha_r at 4 cm reads 34.8 or 21.3
    deg with the 5% time step (not checked), the backward thrust comes and
    goes (not checked), alpha_p moved 0.13 deg. Its bands catch a broken
    push (no wedge, no thrust, a collapse), not a 2 deg friction change;
    the two scenes above do.
Thrust dips are not checked: the 5% time step moved the first one of the
shortening run by 2.7 deg. Measured with the commands above plus
`--output DIR`, then sandsph.analysis.analyze_run.analyze(DIR).

backstop_type2_30_filled_quick (one mobile polygon wall), k0 start and
quasi_static = auto, 1000 push steps: identity only (too short for a wedge).

    check_push_stage.py SANDSPH_EXE [--set KEY=VALUE ...] [--second-set KEY=VALUE ...] [--only NAME ...]

--set: for every run (a trial: the bands must fail on a physics change);
--second-set: for the 2x2 runs only (a trial: the identity must fail).
"""
import argparse
import os
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "physics"))
import scenelib  # noqa: E402
import reglib  # noqa: E402
from sandsph.analysis.analyze_run import analyze  # noqa: E402

CFG = os.path.join(scenelib.ROOT, "config")
LAYOUTS = ((1, 1), (2, 2))
K0_AUTO = ["geostatic.method=k0", "run.quasi_static=auto"]
# name, scene, --set, --max-steps, {measure: (value, half band)}; a measure
# is a column of the last snapshot's analysis row, or forward/backward, the
# number of thrusts the run's tracker found
CASES = [
    ("shortening", "shortening_quick.ini",
     ["run.shortening=0.02", "output.snapshot_shortening=0.005"], None,
     {"alpha": (10.57, 0.3), "forward": (2, 1)}),
    ("spoint", "spoint_quick.ini", ["run.shortening=0.04"], None,
     {"alpha_p": (18.36, 0.5), "alpha_r": (31.56, 1.0), "forward": (2, 1), "backward": (1, 1)}),
    ("backstop_t2_30", "backstop_type2_30_quick.ini", ["run.shortening=0.04"] + K0_AUTO, None,
     {"alpha_p": (22.15, 1.0), "height": (0.01705, 0.03 * 0.01705), "forward": (2, 1)}),
    ("backstop_filled", "backstop_type2_30_filled_quick.ini", K0_AUTO, 1000, {}),
]


def measures(run_dir):
    s = analyze(run_dir, quiet=True)
    m = dict(s["final"])
    for verg in ("forward", "backward"):
        m[verg] = sum(t["vergence"] == verg for t in s["thrusts"])
    return m


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("--set", dest="sets", action="append", default=[])
    ap.add_argument("--second-set", action="append", default=[])
    ap.add_argument("--only", nargs="*")
    a = ap.parse_args()
    rep = scenelib.Report("push-stage")
    work = tempfile.mkdtemp(prefix="sandsph-push-")
    for name, scene, sets, max_steps, expect in CASES:
        if a.only and name not in a.only:
            continue
        dirs = []
        for ranks, threads in LAYOUTS:
            extra = a.second_set if (ranks, threads) != LAYOUTS[0] else []
            out = os.path.join(work, "%s_%dx%d" % (name, ranks, threads))
            scenelib.run(a.exe, os.path.join(CFG, scene), sets + a.sets + extra, ranks=ranks,
                         threads=threads, max_steps=max_steps, out=out)
            dirs.append(out)
        for (ranks, threads), out in zip(LAYOUTS, dirs):  # the layout the run really had
            prov = scenelib.load(scenelib.snapshots(out)[-1])["attrs"]["provenance"]
            lay = "%d rank(s) x %d thread(s)" % (ranks, threads)
            if lay not in prov.decode():
                rep.check(False, "%s: %s is not %s: %s" % (name, out, lay, prov.decode()[:120]))
        d = reglib.compare(dirs[0], dirs[1], by_gid=True, skip_attrs=reglib.LAYOUT_ATTRS)
        nsnap = len(scenelib.snapshots(dirs[0]))
        rep.check(not d, "%s: 2x2 bit-identical to 1x1 (%d snapshots, series.csv)%s"
                  % (name, nsnap, "" if not d else ": %d differ: %s" % (len(d), ", ".join(d[:8]))))
        if not expect:
            continue
        m = measures(dirs[0])
        target = float([v for v in sets if v.startswith("run.shortening=")][0].split("=")[1])
        rep.check(abs(m["shortening"] - target) < 0.01 * target, "%s: pushed %.4g m (asked %g)"
                  % (name, m["shortening"], target))
        for key, (value, band) in expect.items():
            got = float(m.get(key, float("nan")))
            rep.check(abs(got - value) <= band, "%s: %s = %.4g, expected %.4g +- %.3g"
                      % (name, key, got, value, band))
    shutil.rmtree(work, ignore_errors=True)
    if rep.passed + rep.failed == 0:
        rep.check(False, "no case selected (--only %s)" % " ".join(a.only or []))
    rep.finish()


if __name__ == "__main__":
    main()
