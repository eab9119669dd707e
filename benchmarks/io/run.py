#!/usr/bin/env python3
"""Output and checkpoint cost: the strong-scaling scene at ~17k and ~1.1M
particles on 1 and 2 ranks, a snapshot and a checkpoint every step for a
few steps; reports seconds per snapshot / checkpoint (median over the
steps of the run, from timings.json) and bytes per particle on disk.

  benchmarks/io/run.py --exe build/src/sandsph
"""
import argparse
import glob
import json
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "strong_scaling", "spoint_double.ini")

ap = argparse.ArgumentParser()
ap.add_argument("--exe", default="build/src/sandsph")
ap.add_argument("--spacing", type=float, nargs="+", default=[0.00125, 0.00015625])
ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
ap.add_argument("--steps", type=int, default=3)
ap.add_argument("--compress", type=int, default=0)
a = ap.parse_args()
print("spacing,particles,ranks,compress,s_per_snapshot,s_per_checkpoint,snapshot_bytes_per_particle,"
      "checkpoint_bytes_per_particle")
for sp in a.spacing:
    for ranks in a.ranks:
        out = tempfile.mkdtemp(prefix="sandsph-io-")
        cmd = [a.exe, "run", SCENE, "--output", out, "--force", "--quiet", "--max-steps", str(a.steps),
               "--set", "particles.spacing=%g" % sp, "--set", "output.snapshot_time=1e-12",
               "--set", "output.snapshot_geostatic=false", "--set", "checkpoint.every_steps=1",
               "--set", "checkpoint.keep=1", "--set", "output.compress=%d" % a.compress]
        if ranks > 1:
            cmd = ["mpiexec", "-n", str(ranks), "--bind-to", "none"] + cmd
        env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1",
                   OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
        t = json.load(open(os.path.join(out, "timings.json")))
        snap = sorted(glob.glob(os.path.join(out, "snap_*.h5")))[-1]
        ck = sorted(glob.glob(os.path.join(out, "checkpoints", "ckpt_*.h5")))[-1]
        n = t["particles"]
        print("%g,%d,%d,%d,%.4g,%.4g,%.1f,%.1f" % (sp, n, ranks, a.compress, t["snapshot_s"] / max(1, t["snapshots"]),
              t["checkpoint_s"] / max(1, t["checkpoints"]), os.path.getsize(snap) / n, os.path.getsize(ck) / n),
              flush=True)
