"""Are two builds of sandsph bit-for-bit the same program? Runs a set of
scenes (the physics tests' scenes, the geostatic methods, the demo) with
both executables and compares every dataset of every snapshot and every
column of series.csv, bit for bit. Used to prove that a restructuring or
an optimisation that should not change results does not.

    compare_builds.py REF_EXE NEW_EXE [--keep DIR] [--ref-cache DIR] [--quick]

--ref-cache DIR: the reference runs are read from (or, when missing,
written to) DIR, so a reference build need not be kept. Prints
'N passed, N failed'.
"""
import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

import isolated

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
T = os.path.join(ROOT, "tests")
C = os.path.join(ROOT, "config")
G = ["--set", "geostatic.max_steps=600", "--set", "geostatic.min_steps=100"]
# (name, scene, ranks, threads, extra args)
CASES = [
    ("elastic_layer", os.path.join(T, "physics", "elastic_layer.ini"), 1, 1, ["--max-steps", "300"]),
    ("heap", os.path.join(T, "physics", "heap.ini"), 1, 1, ["--max-steps", "300"]),
    ("tilting_table", os.path.join(T, "physics", "tilting_table.ini"), 1, 1, ["--max-steps", "300"]),
    ("determinism_2x2", os.path.join(T, "physics", "determinism.ini"), 2, 2, ["--max-steps", "200"]),
    ("stable_wedge", os.path.join(C, "stable_wedge_quick.ini"), 1, 1, ["--max-steps", "300"] + G),
    ("implicit_layer", os.path.join(T, "geostatic", "implicit_layer.ini"), 1, 1, ["--max-steps", "50"]),
    ("k0_wedge", os.path.join(C, "stable_wedge_quick.ini"), 1, 1,
     ["--max-steps", "100", "--set", "geostatic.method=k0"]),
    ("demo_2ranks", os.path.join(C, "shortening_quick.ini"), 2, 1, ["--max-steps", "600"] + G),
    ("spoint", os.path.join(C, "spoint_quick.ini"), 1, 1, ["--max-steps", "300"] + G),
    ("backstop_t2_30", os.path.join(C, "backstop_type2_30_quick.ini"), 1, 1, ["--max-steps", "300"] + G),
    ("cubic_heap", os.path.join(T, "physics", "heap.ini"), 1, 1,
     ["--max-steps", "200", "--set", "kernel.type=cubic_spline", "--set", "sph.artificial_stress=true"]),
]
SKIP_ATTRS = {"config", "version", "provenance"}


def run(exe, case, out):
    name, scene, ranks, threads, extra = case
    cmd = [exe, "run", scene, "--output", out, "--force", "--quiet"] + extra
    if ranks > 1:
        cmd = ["mpiexec", "-n", str(ranks), "--oversubscribe", "--bind-to", "none"] + cmd
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="passive")
    r = isolated.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        print(r.stdout[-3000:])
    return r.returncode


def compare(a, b):
    """Differences between two run directories (empty: identical)."""
    diffs = []
    sa = sorted(os.path.basename(f) for f in glob.glob(os.path.join(a, "snap_*.h5")))
    sb = sorted(os.path.basename(f) for f in glob.glob(os.path.join(b, "snap_*.h5")))
    if sa != sb:
        return ["snapshot lists differ: %s vs %s" % (sa, sb)]
    for s in sa:
        with h5py.File(os.path.join(a, s), "r") as fa, h5py.File(os.path.join(b, s), "r") as fb:
            if set(fa.keys()) != set(fb.keys()):
                diffs.append("%s: datasets %s vs %s" % (s, sorted(fa.keys()), sorted(fb.keys())))
            for k in sorted(set(fa.keys()) & set(fb.keys())):
                x, y = fa[k][...], fb[k][...]
                if x.shape != y.shape or x.tobytes() != y.tobytes():
                    diffs.append("%s:%s" % (s, k))
            for k in sorted(set(fa.attrs.keys()) | set(fb.attrs.keys())):
                if k in SKIP_ATTRS or k not in fa.attrs or k not in fb.attrs:
                    continue
                if np.asarray(fa.attrs[k]).tobytes() != np.asarray(fb.attrs[k]).tobytes():
                    diffs.append("%s:@%s" % (s, k))
    # series.csv: every column both builds write, as printed (a build may
    # add columns: they are new measures, not changed results)
    ra = open(os.path.join(a, "series.csv")).read().splitlines()
    rb = open(os.path.join(b, "series.csv")).read().splitlines()
    ha, hb = ra[0].split(","), rb[0].split(",") if rb else []
    common = [c for c in ha if c in hb]
    ia, ib = [ha.index(c) for c in common], [hb.index(c) for c in common]
    if len(ra) != len(rb) or len(common) != len(ha):
        diffs.append("series.csv: %d vs %d rows, columns %s vs %s" % (len(ra), len(rb), ha, hb))
    else:
        for la, lb in zip(ra[1:], rb[1:]):
            fa_, fb_ = la.split(","), lb.split(",")
            if [fa_[i] for i in ia] != [fb_[i] for i in ib]:
                diffs.append("series.csv")
                break
    return diffs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ref")
    ap.add_argument("new")
    ap.add_argument("--keep")
    ap.add_argument("--ref-cache")
    ap.add_argument("--only", nargs="*")
    a = ap.parse_args()
    work = a.keep or tempfile.mkdtemp(prefix="sandsph-compare-")
    passed = failed = 0
    for case in CASES:
        if a.only and case[0] not in a.only:
            continue
        name = case[0]
        ref = os.path.join(a.ref_cache or work, "ref_" + name)
        new = os.path.join(work, "new_" + name)
        if not os.path.exists(os.path.join(ref, "series.csv")) or not a.ref_cache:
            if run(a.ref, case, ref):
                print("FAIL: %s: the reference build failed" % name)
                failed += 1
                continue
        if run(a.new, case, new):
            print("FAIL: %s: the new build failed" % name)
            failed += 1
            continue
        d = compare(ref, new)
        if d:
            failed += 1
            print("FAIL: %s: %d differences: %s" % (name, len(d), ", ".join(d[:12])))
        else:
            passed += 1
            print("PASS: %s: %d snapshots and series.csv bit-identical" %
                  (name, len(glob.glob(os.path.join(new, "snap_*.h5")))))
    if not a.keep:
        shutil.rmtree(work, ignore_errors=True)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
