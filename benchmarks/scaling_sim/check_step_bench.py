#!/usr/bin/env python3
"""step_bench's output, as run.sh and plot.py read it (benchmarks/scaling_sim).

    check_step_bench.py STEP_BENCH SCENE.ini

Runs the Open MPI build of step_bench on one rank for a few steps of the
S-point box at 1.25 mm (about 20k particles, ~2 s) and checks the CSV:
the header run.sh reads, one row per rank, positive step time and compute
time, the phases (compute + halo + rebuild) within the timed step time
(they are measured inside it: 5 % slack for the timer calls), the step
count asked for, and every particle of the scene owned by the one rank (the
scene's count, soil + wall, printed by `sandsph check`: 15 596 + 1 476 at
1.25 mm; 17 072 in all). A bad key is refused with exit 2 and the
file:line of the config loader, before any step.
"""
import csv
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "tests"))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "tests", "physics"))
import isolated  # noqa: E402
from scenelib import Report  # noqa: E402

HEADER = ["rank", "ranks", "threads", "particles", "s_per_step", "compute", "halo", "rebuild",
          "steps", "rebuilds", "cpu_s_per_step",
          "setup_s", "columns", "rebuild_call_s", "ranks_y", "reduction"]
PARTICLES_1250UM = 17072  # sandsph check benchmarks/strong_scaling/spoint_double.ini


def main():
    exe, scene = sys.argv[1], sys.argv[2]
    rep = Report("scaling-sim-step-bench")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    with tempfile.TemporaryDirectory(prefix="step-bench-") as d:
        out = os.path.join(d, "bench.csv")
        r = isolated.run([exe, scene, "--warmup", "1", "--steps", "3", "--csv", out], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        print(r.stdout)
        rep.check(r.returncode == 0, "step_bench ran (exit %d)" % r.returncode)
        rows = list(csv.reader(open(out))) if os.path.exists(out) else [[]]
        rep.check(rows[0] == HEADER, "header %s" % rows[0])
        body = [dict(zip(HEADER, map(float, row))) for row in rows[1:]]
        rep.check(len(body) == 1, "one row per rank (%d)" % len(body))
        for b in body[:1]:
            print(b)
            rep.check(b["s_per_step"] > 0 and b["compute"] > 0, "step and compute time > 0")
            phases = b["compute"] + b["halo"] + b["rebuild"]
            rep.check(phases <= 1.05 * b["s_per_step"],
                      "phases %.4g s within the step time %.4g s" % (phases, b["s_per_step"]))
            rep.check(b["steps"] == 3, "3 timed steps (%g)" % b["steps"])
            rep.check(b["particles"] == PARTICLES_1250UM,
                      "owns the scene's %d particles (%g)" % (PARTICLES_1250UM, b["particles"]))
        r = isolated.run([exe, scene, "--set", "particles.no_such_key=1", "--steps", "1"], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        print(r.stdout)
        rep.check(r.returncode == 2 and "no_such_key" in r.stdout,
                  "a bad key: exit 2 with its message (exit %d)" % r.returncode)
    rep.finish()


if __name__ == "__main__":
    main()
