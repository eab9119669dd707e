"""Helpers for the geostatic tests: run sandsph (messages kept), parse the
geostatic report lines, read snapshots and the time series."""
import csv
import glob
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")

START = re.compile(r"geostatic (\w+) done in ([0-9.eE+-]+) s wall: the push starts with rms "
                   r"residual acceleration ([0-9.eE+-]+) g, max ([0-9.eE+-]+) g")


def run(exe, scene, sets=(), ranks=1, max_steps=1, threads=1):
    """Runs a scene; returns (output directory, stdout). Raises on failure."""
    out = tempfile.mkdtemp(prefix="sandsph-geostatic-")
    cmd = [exe, "run", scene, "--output", out, "--force", "--max-steps", str(max_steps),
           "--set", "run.progress_interval=0"]
    for s in sets:
        cmd += ["--set", s]
    if ranks > 1:
        cmd = ["mpiexec", "-n", str(ranks), "--oversubscribe", "--bind-to", "none"] + cmd
    env = dict(ENV, OMP_NUM_THREADS=str(threads))
    r = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print("$ " + " ".join(cmd))
    print("\n".join(l for l in r.stdout.splitlines() if "geostatic" in l or "error" in l))
    if r.returncode != 0:
        print(r.stdout)
        raise RuntimeError("sandsph failed (%d)" % r.returncode)
    return out, r.stdout


def start_residual(stdout):
    """(method, wall s, rms/g, max/g) of the 'push starts with' line."""
    m = START.search(stdout)
    if not m:
        raise RuntimeError("no geostatic report line in the output")
    return m.group(1), float(m.group(2)), float(m.group(3)), float(m.group(4))


def load(path):
    with h5py.File(path, "r") as f:
        d = {k: f[k][...] for k in f.keys()}
        attrs = {k: f.attrs[k] for k in f.attrs.keys()}
    order = np.argsort(d["gid"])
    d = {k: v[order] for k, v in d.items()}
    d["attrs"] = attrs
    return d


def snapshots(out):
    return sorted(glob.glob(os.path.join(out, "snap_*.h5")))


def series(out):
    with open(os.path.join(out, "series.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


class Report:
    def __init__(self, name):
        self.name, self.failed = name, 0

    def check(self, ok, what):
        print("%s: %s: %s" % (self.name, "PASS" if ok else "FAIL", what), flush=True)
        self.failed += 0 if ok else 1

    def finish(self):
        sys.exit(1 if self.failed else 0)
