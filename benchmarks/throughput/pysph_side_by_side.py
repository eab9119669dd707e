#!/usr/bin/python3
"""sandsph beside PySPH (Debian's python3-pysph 1.0b1) on an elasto-plastic
2D solid of about 2 x 10^4 particles, the same machine, run in turn.

PySPH has no Drucker-Prager sand; its elasto-plastic solid example is the
Taylor bar (pysph/examples/solid_mech/taylor_bar.py: von Mises plasticity,
Mie-Grueneisen pressure, Hooke's deviatoric stress rate, Monaghan
artificial viscosity, XSPH, a boundary force from the plate; Wendland
quintic kernel, h = 2 dx; PEC integrator, i.e. two evaluations of all
equations per step). Its spacing is refined here so the bar holds about
2.1 x 10^4 particles. sandsph runs the 1.25 mm double-length S-point box
(20 720 particles: Drucker-Prager return mapping, Jaumann rate, Adami
walls, symplectic Euler with one evaluation per step), at its default h =
1.3 dx (19.6 neighbours per particle) and at h = 2 dx (the same support
in spacings as PySPH's example: about 3 times the neighbours).

Rates: particles x steps / the run's own time (PySPH: "Run took", after
its code generation and compilation; sandsph: timings.json, the push
stage), median of --repeat runs, alternating; pairs/s = rate x neighbours
within the support (PySPH: counted on its lattice, 2h = 4 dx).

  benchmarks/throughput/pysph_side_by_side.py --exe build/src/sandsph [--threads 1,2]

Writes pysph_side_by_side.csv into --out (default
benchmarks/throughput/results) and prints the table.
"""
import argparse
import csv
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

PYSPH_DRIVER = r'''
import sys
import pysph.examples.solid_mech.taylor_bar as tb
tb.dx = tb.dy = float(sys.argv[1])
tb.h = tb.hdx * tb.dx
tb.m0 = tb.dx * tb.dy * tb.r0
sys.argv = ["taylor_bar"] + sys.argv[2:]
app = tb.TaylorBar()
app.run()
'''


def lattice_neighbours(support_in_dx):
    r = int(np.ceil(support_in_dx))
    i, j = np.meshgrid(np.arange(-r, r + 1), np.arange(-r, r + 1))
    d2 = i * i + j * j
    return int(((d2 > 0) & (d2 < support_in_dx ** 2)).sum())


def run_pysph(dx, steps, threads, workdir):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="passive")
    args = [sys.executable, "-c", PYSPH_DRIVER, repr(dx), "--max-steps", str(steps), "--disable-output",
            "-d", os.path.join(workdir, "pysph_out")]
    if threads > 1:
        args.append("--openmp")
    r = subprocess.run(args, env=env, cwd=workdir, capture_output=True, text=True)
    out = r.stdout + r.stderr
    took = re.search(r"Run took: ([0-9.]+) secs", out)
    total = re.search(r"Total: (\d+)", out)
    if r.returncode != 0 or not took or not total:
        raise SystemExit("pysph failed:\n" + out[-3000:])
    n = int(total.group(1))
    return n, n * steps / float(took.group(1))


def run_sandsph(exe, h_over_dx, steps, threads):
    out = tempfile.mkdtemp(prefix="sandsph-pysph-")
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="passive",
               OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = [exe, "run", os.path.join(ROOT, "config", "spoint_long_quick.ini"), "--output", out, "--force",
           "--quiet", "--max-steps", str(steps), "--set", "particles.spacing=0.00125",
           "--set", "geostatic.enabled=false", "--set", "run.quasi_static_check=off",
           "--set", "kernel.h_over_spacing=%g" % h_over_dx]
    r = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("sandsph failed:\n" + (r.stdout + r.stderr)[-3000:])
    t = json.load(open(os.path.join(out, "timings.json")))
    return t["particles"], t["particle_steps_per_s"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "src", "sandsph"))
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--pysph-dx", type=float, default=0.000384848 / 4)
    ap.add_argument("--pysph-steps", type=int, default=300)
    ap.add_argument("--sandsph-steps", type=int, default=1500)
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="pysph-")
    nb_pysph = lattice_neighbours(4.0)
    # sandsph neighbours within 2h per soil particle, lattice count (the run's own is 19.6 at 1.3)
    cases = [("PySPH taylor_bar (von Mises, PEC)", "pysph", None, nb_pysph),
             ("sandsph S-point box, h = 1.3 dx", "sandsph", 1.3, lattice_neighbours(2.6)),
             ("sandsph S-point box, h = 2 dx", "sandsph", 2.0, lattice_neighbours(4.0))]
    rows = []
    for threads in [int(t) for t in a.threads.split(",")]:
        rates = {c[0]: [] for c in cases}
        parts = {}
        for _ in range(a.repeat):
            for name, kind, hdx, nb in cases:
                if kind == "pysph":
                    n, rate = run_pysph(a.pysph_dx, a.pysph_steps, threads, work)
                else:
                    n, rate = run_sandsph(a.exe, hdx, a.sandsph_steps, threads)
                parts[name] = n
                rates[name].append(rate)
        base = statistics.median(rates[cases[0][0]])
        for name, kind, hdx, nb in cases:
            med = statistics.median(rates[name])
            evals = 2 if kind == "pysph" else 1
            rows.append(dict(code=name, threads=threads, particles=parts[name], neighbours=nb,
                             particle_steps_per_s=med, rate_min=min(rates[name]), rate_max=max(rates[name]),
                             pair_interactions_per_s=med * nb * evals, evaluations_per_step=evals,
                             ratio_steps=med / base, ratio_pairs=med * nb * evals / (base * nb_pysph * 2)))
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "pysph_side_by_side.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("| code | threads | particles | neighbours | particle-steps/s (min–max) | pair evaluations/s | "
          "ratio, steps | ratio, pair evaluations |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %d | %d | %d | %.3g (%.3g–%.3g) | %.3g | %.2f | %.2f |" % (
            r["code"], r["threads"], r["particles"], r["neighbours"], r["particle_steps_per_s"], r["rate_min"],
            r["rate_max"], r["pair_interactions_per_s"], r["ratio_steps"], r["ratio_pairs"]))


if __name__ == "__main__":
    main()
