"""Are two builds of sandsph bit-for-bit the same program? Runs a set of
scenes (the physics tests' scenes, the geostatic methods, the demo) with
both executables and compares every dataset of every snapshot and every
column of series.csv, bit for bit. Used to prove that a restructuring or
an optimisation that should not change results does not.

    compare_builds.py [REF_EXE] NEW_EXE [--keep DIR] [--ref-cache DIR] [--quick] [--only NAME...]

Without REF_EXE the reference is $SANDSPH_REF_EXE; with neither the
script exits 77 (meson's SKIP) saying why: the meson test
regression-compare-builds (--quick) compares only when it is set, e.g.
SANDSPH_REF_EXE=/path/to/old/sandsph meson test -C build regression-compare-builds.
--quick: the QUICK cases only (4 scenes, 100-300 steps: 12 s for both
builds on the 2 shared cores, load 11). --ref-cache DIR: the reference runs are
read from (or, when missing, written to) DIR, so a reference build need
not be kept. Prints 'N passed, N failed'.
"""
import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # tests/
import isolated  # noqa: E402  a private Open MPI session directory per launch
import reglib  # noqa: E402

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
# --quick: the k0 method, a 2x2 layout, the S-point's film, the cubic kernel
QUICK = ("determinism_2x2", "k0_wedge", "spoint", "cubic_heap")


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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exes", nargs="+", metavar="[REF_EXE] NEW_EXE")
    ap.add_argument("--keep")
    ap.add_argument("--ref-cache")
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    if len(a.exes) > 2:
        ap.error("at most two executables: [REF_EXE] NEW_EXE")
    a.new = a.exes[-1]
    a.ref = a.exes[0] if len(a.exes) == 2 else os.environ.get("SANDSPH_REF_EXE", "")
    if not a.ref:
        print("SKIP: no reference build to compare with: give REF_EXE or set SANDSPH_REF_EXE "
              "to another sandsph executable")
        return 77
    for exe in (a.ref, a.new):
        if not os.access(exe, os.X_OK):
            print("FAIL: %s is not an executable" % exe)
            return 1
    print("reference %s, new %s%s" % (a.ref, a.new, " (quick cases)" if a.quick else ""))
    work = a.keep or tempfile.mkdtemp(prefix="sandsph-compare-")
    passed = failed = 0
    for case in CASES:
        if a.only and case[0] not in a.only or a.quick and case[0] not in QUICK:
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
        d = reglib.compare(ref, new)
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
    return 1 if failed or not passed else 0


if __name__ == "__main__":
    sys.exit(main())
