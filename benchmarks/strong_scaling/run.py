#!/usr/bin/env python3
"""Strong scaling of sandsph on this machine.

Runs the same fixed problem (spoint_double.ini, optionally refined) for a
fixed number of steps on every ranks x threads layout given, repeats each
`--repeat` times, and takes the median. Writes strong_scaling.csv and
strong_scaling.png into --out. Efficiency = rate / (rate(1x1) * cores).
Halo fraction = time inside halo messages (waiting included) of the
slowest rank / wall time. Imbalance = max/mean column cost - 1.

  benchmarks/strong_scaling/run.py --exe build/src/sandsph \
      --layouts 1x1,1x2,2x1 --spacing 0.00125 --steps 1000 --repeat 3
"""
import argparse
import csv
import json
import os
import platform
import statistics
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def run_once(exe, ranks, threads, spacing, steps, extra):
    out = tempfile.mkdtemp(prefix="sandsph-scaling-")
    cmd = [exe, "run", os.path.join(HERE, "spoint_double.ini"), "--output", out, "--force",
           "--quiet", "--max-steps", str(steps), "--set", "particles.spacing=%g" % spacing]
    for e in extra:
        cmd += ["--set", e]
    if ranks > 1 or os.environ.get("SANDSPH_BENCH_MPIEXEC"):
        cmd = ["mpiexec", "-n", str(ranks), "--bind-to", "none", "--oversubscribe"] + cmd
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    if ranks * threads > os.cpu_count():
        env["OMP_WAIT_POLICY"] = "passive"
        env["OMPI_MCA_mpi_yield_when_idle"] = "1"
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "timings.json")) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default="build/src/sandsph")
    ap.add_argument("--layouts", default="1x1,1x2,2x1")
    ap.add_argument("--spacing", type=float, nargs="+", default=[0.00125])
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--set", action="append", default=[], help="extra config overrides")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    layouts = [tuple(int(v) for v in l.split("x")) for l in a.layouts.split(",")]
    rows = []
    for sp in a.spacing:
        base = None
        for ranks, threads in layouts:
            reps = [run_once(a.exe, ranks, threads, sp, a.steps, a.set) for _ in range(a.repeat)]
            med = sorted(reps, key=lambda t: t["particle_steps_per_s"])[len(reps) // 2]
            rate = med["particle_steps_per_s"]
            if base is None:
                base = rate
            cores = ranks * threads
            row = dict(spacing=sp, particles=med["particles"], ranks=ranks, threads=threads,
                       steps=med["steps"], wall_s=med["wall_s"], particle_steps_per_s=rate,
                       rate_min=min(t["particle_steps_per_s"] for t in reps),
                       rate_max=max(t["particle_steps_per_s"] for t in reps),
                       speedup=rate / base, efficiency=rate / (base * cores),
                       halo_fraction=med["halo_s_max"] / med["wall_s"],
                       imbalance=med["imbalance"], halo_bytes_per_step=med["halo_bytes_per_step"])
            rows.append(row)
            print("spacing %g, %d particles, %dx%d: %.3g particle-steps/s (%.3g..%.3g), efficiency %.2f, "
                  "halo %.1f%%, imbalance %.3f" % (sp, row["particles"], ranks, threads, rate, row["rate_min"],
                                                   row["rate_max"], row["efficiency"],
                                                   100 * row["halo_fraction"], row["imbalance"]))
    path = os.path.join(a.out, "strong_scaling.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print("wrote", path)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        for sp in a.spacing:
            rs = [r for r in rows if r["spacing"] == sp]
            labels = ["%dx%d" % (r["ranks"], r["threads"]) for r in rs]
            ax[0].plot(labels, [r["particle_steps_per_s"] for r in rs], "o-",
                       label="%d particles" % rs[0]["particles"])
            ax[1].plot(labels, [r["efficiency"] for r in rs], "o-", label="%d particles" % rs[0]["particles"])
        ax[0].set_ylabel("particle-steps / s (median of %d)" % a.repeat)
        ax[1].set_ylabel("parallel efficiency")
        ax[1].axhline(0.9, ls="--", c="grey")
        for x in ax:
            x.set_xlabel("ranks x threads")
            x.legend()
        fig.suptitle("sandsph strong scaling on %s (%d cores)" % (platform.node() or "this machine", os.cpu_count()))
        fig.tight_layout()
        png = os.path.join(a.out, "strong_scaling.png")
        fig.savefig(png, dpi=100)
        print("wrote", png)
    except ImportError:
        pass


if __name__ == "__main__":
    main()
