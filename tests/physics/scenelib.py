"""Helpers for the physics tests: run sandsph, read snapshots, report."""
import glob
import os
import subprocess

import isolated  # tests/: a private Open MPI session directory per launch
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def run(exe, scene, sets=(), ranks=1, threads=1, max_steps=None, out=None, extra=()):
    """Runs a scene; returns its output directory. Raises on failure."""
    out = out or tempfile.mkdtemp(prefix="sandsph-test-")
    cmd = [exe, "run", scene, "--output", out, "--force", "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    if max_steps is not None:
        cmd += ["--max-steps", str(max_steps)]
    cmd += list(extra)
    if ranks > 1:
        cmd = ["mpiexec", "-n", str(ranks), "--oversubscribe", "--bind-to", "none"] + cmd
    env = dict(ENV, OMP_NUM_THREADS=str(threads))
    r = isolated.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(r.stdout)
    if r.returncode != 0:
        raise RuntimeError("sandsph failed (%d): %s" % (r.returncode, " ".join(cmd)))
    return out


def snapshots(out):
    return sorted(glob.glob(os.path.join(out, "snap_*.h5")))


def load(path):
    """Snapshot as a dict of arrays sorted by global id, plus attributes."""
    with h5py.File(path, "r") as f:
        d = {k: f[k][...] for k in f.keys()}
        attrs = {k: f.attrs[k] for k in f.attrs.keys()}
    order = np.argsort(d["gid"])
    d = {k: v[order] for k, v in d.items()}
    d["attrs"] = attrs
    return d


def tilting_table_series(out, spacing, base_top):
    """Per push snapshot of a tilting-table run: the tilt applied (deg),
    the base's N and T (sandsph.analysis.basal_friction, soil within 2
    spacings of the base), the mean x velocity of the bottom row, of the
    top row and of all soil, and the push time. Returns a dict of numpy arrays."""
    from sandsph.analysis.basal_friction import basal_friction
    keys = ("alpha", "N", "T", "v_bottom", "v_top", "v_mean", "time")
    acc = {k: [] for k in keys}
    for path in snapshots(out):
        s = load(path)
        if int(s["attrs"].get("stage", 1)) != 1:
            continue
        soil = s["kind"] == 0
        y, vx = s["position"][soil, 1], s["velocity"][soil, 0]
        _, n, t, _ = basal_friction(y, s["stress"][soil], spacing, base_top)
        acc["alpha"].append(float(s["attrs"]["gravity_tilt"]))
        acc["N"].append(n)
        acc["T"].append(t)
        bottom = y < base_top + spacing
        acc["v_bottom"].append(vx[bottom].mean() if bottom.any() else float("nan"))
        acc["v_top"].append(vx[y > y.max() - spacing].mean())
        acc["v_mean"].append(float(vx.mean()))
        acc["time"].append(float(s["attrs"]["time"]))
    return {k: np.array(v) for k, v in acc.items()}


class Report:
    def __init__(self, name):
        self.name, self.passed, self.failed = name, 0, 0

    def check(self, ok, what):
        print("%s: %s: %s" % (self.name, "PASS" if ok else "FAIL", what))
        if ok:
            self.passed += 1
        else:
            self.failed += 1

    def finish(self):
        print("%d passed, %d failed" % (self.passed, self.failed))
        sys.exit(1 if self.failed else 0)
