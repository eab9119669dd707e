#!/usr/bin/env python3
"""The task engine against a reference build, interleaved, on the
double-length S-point box (benchmarks/strong_scaling/spoint_double.ini).

For every repeat, every layout and every executable in turn (so that the
machine's drift hits all alike), one run of --steps push steps; the rate
is timings.json's particle_steps_per_s; the table is the median over the
repeats and the ratio of each executable to the first (the reference).

Layouts: RxT (ranks x threads) and RxT+load, the same with a competing
CPU-bound process pinned to the last core for the whole run; with +load
the run's threads are pinned one per core (OMP_PLACES), so the competitor
halves one thread's core: a static block-to-thread map waits for that
thread, tasks let the other thread take more blocks.

  benchmarks/task_engine/run.py --exe REF_EXE NEW_EXE \\
      --layouts 1x1,1x2,2x1,1x2+load --steps 400 --repeat 3 --out DIR

Writes DIR/task_engine.csv (exe, layout, repeat, rate) and prints the
medians and ratios."""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "strong_scaling", "spoint_double.ini")


def run_once(exe, ranks, threads, load, spacing, steps):
    out = tempfile.mkdtemp(prefix="sandsph-tasks-")
    cmd = [exe, "run", SCENE, "--output", out, "--force", "--quiet", "--max-steps", str(steps),
           "--set", "particles.spacing=%g" % spacing]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    ncpu = os.cpu_count()
    if ranks > 1:
        cmd = ["mpiexec", "-n", str(ranks), "--bind-to", "none", "--oversubscribe"] + cmd
    if load or ranks * threads > ncpu:
        env["OMP_WAIT_POLICY"] = "passive"
        env["OMPI_MCA_mpi_yield_when_idle"] = "1"
    if load and ranks == 1:
        env["OMP_PLACES"] = ",".join("{%d}" % c for c in range(threads))
        env["OMP_PROC_BIND"] = "true"
    hog = None
    if load:
        hog = subprocess.Popen(["taskset", "-c", str(ncpu - 1), sys.executable, "-c",
                                "while True: pass"])
    try:
        subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
    finally:
        if hog:
            hog.kill()
            hog.wait()
    with open(os.path.join(out, "timings.json")) as f:
        return json.load(f)["particle_steps_per_s"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--exe", nargs="+", required=True, help="reference first")
    ap.add_argument("--layouts", default="1x1,1x2,2x1,1x2+load")
    ap.add_argument("--spacing", type=float, default=0.00125)
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    layouts = a.layouts.split(",")
    rows = []
    for rep in range(a.repeat):
        for lay in layouts:
            load = lay.endswith("+load")
            r, t = (int(v) for v in lay.replace("+load", "").split("x"))
            for exe in a.exe:
                rate = run_once(exe, r, t, load, a.spacing, a.steps)
                rows.append({"exe": exe, "layout": lay, "repeat": rep, "rate": rate})
                print("%s %s repeat %d: %.3g particle-steps/s" % (exe, lay, rep, rate), flush=True)
    with open(os.path.join(a.out, "task_engine.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["exe", "layout", "repeat", "rate"])
        w.writeheader()
        w.writerows(rows)
    print("\n| layout | " + " | ".join(os.path.basename(os.path.dirname(os.path.dirname(e))) or e
                                     for e in a.exe) + " | ratio(s) to the first |")
    for lay in layouts:
        med = [statistics.median(x["rate"] for x in rows if x["exe"] == e and x["layout"] == lay)
               for e in a.exe]
        # ratio per repeat (interleaved pairs), then its median
        ratios = []
        for e in a.exe[1:]:
            per = [next(x["rate"] for x in rows if x["exe"] == e and x["layout"] == lay and
                        x["repeat"] == k) /
                   next(x["rate"] for x in rows if x["exe"] == a.exe[0] and x["layout"] == lay and
                        x["repeat"] == k) for k in range(a.repeat)]
            ratios.append("%.2f (%.2f-%.2f)" % (statistics.median(per), min(per), max(per)))
        print("| %s | %s | %s |" % (lay, " | ".join("%.3g" % m for m in med), ", ".join(ratios)))


if __name__ == "__main__":
    main()
