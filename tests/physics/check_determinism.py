"""Identical results on any decomposition: the same short scene (walls, a
fast mobile wall, plastic yielding, particles migrating between ranks) on
ranks x threads = 1x1, 1x2, 1x4, 2x1, 2x2, 2x3, 3x1, 4x1 (oversubscribed), the
ranks split along y too ([parallel] ranks_y: 2 ranks one above the other,
2 x 2 ranks, 3 in a stack; each rank a rectangle of cells with up to 8
neighbours), and task blocks of any bounds (one block; 13 per rank, which cut cell columns) or
none (the passes in sequence, SANDSPH_NO_TASKS), and the owned-block engine
([parallel] engine = owned), must give
bit-for-bit the same final particle state (every dataset of the snapshot,
compared by global id) and the same time series (deterministic
reductions), the walls' forces and torques of every row included."""
import re
import subprocess

import isolated  # tests/: a private Open MPI session directory per launch
import sys
import tempfile

import numpy as np

import scenelib

exe = sys.argv[1]
scene = sys.argv[2] if len(sys.argv) > 2 else scenelib.os.path.join(scenelib.HERE, "determinism.ini")
extra_sets = sys.argv[3:]
rep = scenelib.Report("determinism")
layouts = [(1, 1), (1, 2), (1, 4), (2, 1), (2, 2), (2, 3), (3, 1), (4, 1)]


def run(ranks, threads, sets=(), env_extra=None):
    out = tempfile.mkdtemp(prefix="sandsph-det-")
    cmd = [exe, "run", scene, "--output", out, "--force"]
    for s in list(extra_sets) + list(sets):
        cmd += ["--set", s]
    if ranks > 1:
        cmd = ["mpiexec", "-n", str(ranks), "--oversubscribe", "--bind-to", "none"] + cmd
    env = dict(scenelib.ENV, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="passive",
               OMPI_MCA_mpi_yield_when_idle="1")
    env.update(env_extra or {})
    r = isolated.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        print(r.stdout)
        raise RuntimeError("run failed")
    m = re.search(r"(\d+) migrations", r.stdout)
    b = re.search(r"(\d+) rebalances", r.stdout)
    line = [l for l in r.stdout.splitlines() if "push done" in l]
    print("%dx%d: %s" % (ranks, threads, line[0] if line else "?"))
    return out, int(m.group(1)) if m else -1, int(b.group(1)) if b else -1


ref_dir, _, _ = run(1, 1)
ref = scenelib.load(scenelib.snapshots(ref_dir)[-1])
ref_series = open(scenelib.os.path.join(ref_dir, "series.csv")).read()
# the wall forces (parallel/wall_forces.c, sums in column order) are in
# every row, so the series comparisons below hold them to the bit too
head = ref_series.splitlines()[0].split(",")
rows = [r.split(",") for r in ref_series.splitlines()[1:]]
fcols = [i for i, h in enumerate(head) if h.split(".")[0] in ("F_x", "F_y", "M")]
rep.check(len(fcols) == 9 and rows and all(r[i] not in ("nan", "0") for r in rows for i in fcols
                                          if head[i].startswith("F_y.base")),
          "series.csv has F_x, F_y, M of the 3 walls in its %d rows (F_y.base non-zero)" % len(rows))
for ranks, threads in layouts[1:]:
    d, migrated, _ = run(ranks, threads)
    snap = scenelib.load(scenelib.snapshots(d)[-1])
    diff = [k for k in ref if k != "attrs" and not np.array_equal(ref[k], snap[k])]
    rep.check(not diff, "%dx%d: final state bit-identical to 1x1 over %d datasets%s"
              % (ranks, threads, len(ref) - 1, "" if not diff else " (differ: %s)" % ", ".join(diff)))
    same = open(scenelib.os.path.join(d, "series.csv")).read() == ref_series
    rep.check(same, "%dx%d: series.csv identical to 1x1" % (ranks, threads))
    if ranks > 1:
        rep.check(migrated > 0, "%dx%d: particles migrated between ranks (%d)" % (ranks, threads, migrated))

# Ranks split along y as well as x (rectangles of cells, ghosts from the
# ranks above, below and at the corners, column sums passed up the column).
for ranks, threads, ry in ((2, 1, 2), (4, 2, 2), (3, 1, 3)):
    d, migrated, _ = run(ranks, threads, ["parallel.ranks_y=%d" % ry])
    snap = scenelib.load(scenelib.snapshots(d)[-1])
    diff = [k for k in ref if k != "attrs" and not np.array_equal(ref[k], snap[k])]
    same = open(scenelib.os.path.join(d, "series.csv")).read() == ref_series
    rep.check(not diff and same and migrated > 0,
              "%dx%d as %d x %d ranks (x by y): final state and series bit-identical to 1x1, "
              "%d migrations%s" % (ranks, threads, ranks // ry, ry, migrated,
                                   "" if not diff else " (differ: %s)" % ", ".join(diff)))

# The task blocks' bounds and count change no bit, nor does running the
# passes in sequence without tasks.
for what, ranks, threads, sets, env in (
        ("one task block", 1, 2, ["parallel.task_blocks=1"], None),
        ("13 task blocks per rank", 2, 2, ["parallel.task_blocks=13"], None),
        ("no tasks (SANDSPH_NO_TASKS)", 1, 2, [], {"SANDSPH_NO_TASKS": "1"}),
        ("engine = owned", 1, 2, ["parallel.engine=owned"], None),
        ("engine = owned, 13 blocks per rank", 2, 2,
         ["parallel.engine=owned", "parallel.task_blocks=13"], None)):
    d, _, _ = run(ranks, threads, sets, env)
    snap = scenelib.load(scenelib.snapshots(d)[-1])
    diff = [k for k in ref if k != "attrs" and not np.array_equal(ref[k], snap[k])]
    same = open(scenelib.os.path.join(d, "series.csv")).read() == ref_series
    rep.check(not diff and same, "%dx%d, %s: bit-identical to 1x1%s" % (
        ranks, threads, what, "" if not diff else " (differ: %s)" % ", ".join(diff)))

# The load balancer moves the split during the run (checks every 100 steps,
# re-splits above 0.2% imbalance): still the 1x1 result, bit for bit.
balance = ["parallel.balance_interval=100", "parallel.balance_trigger=0.002"]
bref_dir, _, _ = run(1, 1, balance)
bref = scenelib.load(scenelib.snapshots(bref_dir)[-1])
for ranks, threads, ry in ((3, 1, 1), (4, 2, 1), (4, 2, 2)):
    d, migrated, rebalances = run(ranks, threads, balance + ["parallel.ranks_y=%d" % ry])
    snap = scenelib.load(scenelib.snapshots(d)[-1])
    diff = [k for k in bref if k != "attrs" and not np.array_equal(bref[k], snap[k])]
    rep.check(rebalances > 0 and not diff,
              "%dx%d (%d along y) with load balancing: %d re-splits, final state bit-identical "
              "to 1x1%s" % (ranks, threads, ry, rebalances, "" if not diff else " (differ: %s)" % ", ".join(diff)))

# Optional terms on: Gray-Monaghan artificial stress, cubic spline, free-slip
# walls, isotropic wall stress.
opts = ["sph.artificial_stress=true", "kernel.type=cubic_spline", "wall.left.slip=freeslip",
        "walls.stress_extrapolation=isotropic"]
oref_dir, _, _ = run(1, 1, opts)
oref = scenelib.load(scenelib.snapshots(oref_dir)[-1])
d, _, _ = run(3, 2, opts)
snap = scenelib.load(scenelib.snapshots(d)[-1])
diff = [k for k in oref if k != "attrs" and not np.array_equal(oref[k], snap[k])]
rep.check(not diff, "3x2 with artificial stress, cubic spline, free slip, isotropic wall stress: "
          "bit-identical to 1x1%s" % ("" if not diff else " (differ: %s)" % ", ".join(diff)))

# The fast paths change no bit: the neighbour lists (off: the cell walk of
# every pair loop), the vector loops (off: the scalar ones), the portable
# lanes (core/lanes.h; every x86-64 runs them, so this row compares two
# different code paths on any CPU, where "no vector loop" is trivially equal
# on a CPU that has no vector variant), each kernel.
def same_as(ref_state, d):
    snap = scenelib.load(scenelib.snapshots(d)[-1])
    return [k for k in ref_state if k != "attrs" and not np.array_equal(ref_state[k], snap[k])]


for name, sets in (("Wendland C2", []), ("cubic spline", ["kernel.type=cubic_spline"])):
    fast_dir, _, _ = run(1, 1, sets)
    fast = scenelib.load(scenelib.snapshots(fast_dir)[-1])
    fast_series = open(scenelib.os.path.join(fast_dir, "series.csv")).read()
    for what, env in (("no neighbour lists", {"SANDSPH_NO_NLIST": "1"}),
                      ("no vector loop", {"SANDSPH_NO_SIMD": "1"}),
                      ("the portable lanes", {"SANDSPH_LANES": "portable"}),
                      ("no neighbour lists, 2x2", {"SANDSPH_NO_NLIST": "1"}),
                      ("no neighbour lists, 2x1 split along y", {"SANDSPH_NO_NLIST": "1"})):
        lay = (2, 2) if "2x2" in what else (2, 1) if "2x1" in what else (1, 1)
        ysplit = ["parallel.ranks_y=2"] if "along y" in what else []
        d, _, _ = run(lay[0], lay[1], sets + ysplit, env)
        diff = same_as(fast, d)
        same = open(scenelib.os.path.join(d, "series.csv")).read() == fast_series
        rep.check(not diff and same, "%s, %s: bit-identical to the fast paths%s" % (
            name, what, "" if not diff else " (differ: %s)" % ", ".join(diff)))
rep.finish()
