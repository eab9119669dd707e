"""Long runs that survive (issue: checkpoints, restart, signals, blow-ups).

A. SIGKILL half-way through writing a checkpoint: the previous checkpoint
   is the newest valid one, restarts, and the run ends bit-identical to an
   uninterrupted run.
B. SIGTERM: the run checkpoints at the next step and exits 0; restarted on
   2 ranks it resumes from that checkpoint and ends with every snapshot and
   series.csv bit-identical to the uninterrupted 1-rank run
   (tests/restartcheck.py).
C. A run driven unstable (cfl far too large): exit code 1, a message with
   the step, the particle and the reason; its last checkpoint restarts
   (with a sane cfl).
C2. The same on 2 ranks: every rank stops (exit 1), none hangs.
E. An output directory that already holds a run is refused (exit 2).
D. The disk fills up (a 1 MiB tmpfs): the run stops with exit code 1 (a
   signal death fails) and a message; no snapshot or checkpoint under a
   final name is half-written; the newest checkpoint restarts elsewhere.
"""
import os
import shutil
import signal
import subprocess

import isolated  # tests/: a private Open MPI session directory per launch
import sys
import tempfile
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "physics"))
import exits  # noqa: E402  (tests/)
import restartcheck  # noqa: E402  (tests/)
import scenelib  # noqa: E402

exe = sys.argv[1]
scene = os.path.join(scenelib.HERE, "determinism.ini")
rep = scenelib.Report("restart")
ENV = dict(scenelib.ENV, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive", OMPI_MCA_mpi_yield_when_idle="1")
COMMON = ["--set", "run.max_steps=3000", "--set", "output.snapshot_time=0.02"]
SLOW = ["--set", "wall.mobile.velocity=-0.1 0", "--set", "run.max_steps=10000", "--set", "output.snapshot_time=0.05"]


def sandsph(args, ranks=1, env=None, check=False):
    cmd = [exe, "run", scene] + args
    if ranks > 1:
        cmd = ["mpiexec", "-n", str(ranks), "--oversubscribe", "--bind-to", "none"] + cmd
    r = isolated.run(cmd, env=env or ENV, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if check and r.returncode != 0:
        print(r.stdout)
        raise RuntimeError("failed: %s" % " ".join(cmd))
    return r


def final_state(d):
    return scenelib.load(scenelib.snapshots(d)[-1])


def same(a, b):
    return [k for k in a if k != "attrs" and not np.array_equal(a[k], b[k])]


ref = tempfile.mkdtemp(prefix="sandsph-ref-")
sandsph(["--output", ref, "--force"] + COMMON, check=True)
ref_state = final_state(ref)
ref_series = open(os.path.join(ref, "series.csv")).read()

# A: SIGKILL during the second checkpoint
d = tempfile.mkdtemp(prefix="sandsph-kill-")
env = dict(ENV, SANDSPH_FAULT_KILL_IN_CHECKPOINT="2")
r = sandsph(["--output", d, "--force", "--set", "checkpoint.every_steps=700"] + COMMON, env=env)
ck = sorted(os.listdir(os.path.join(d, "checkpoints")))
rep.check(r.returncode == -signal.SIGKILL and any(n.endswith(".tmp") for n in ck),
          "A: killed while writing checkpoint 2 (exit %d), left %s" % (r.returncode, ck))
d_y = d + "-y"
shutil.copytree(d, d_y)
r = sandsph(["--restart", d, "--set", "checkpoint.every_steps=700"] + COMMON)
print(r.stdout)
ok = r.returncode == 0 and "ckpt_0000000700.h5" in r.stdout
diff = same(ref_state, final_state(d)) if ok else ["(restart failed)"]
rep.check(ok and not diff, "A: restarted from the previous checkpoint (step 700) and ended "
          "bit-identical to the uninterrupted run%s" % ("" if not diff else ": " + ", ".join(diff)))
rep.check(open(os.path.join(d, "series.csv")).read() == ref_series, "A: series.csv identical")
# A2: the same checkpoint resumed on 2 ranks one above the other (the
# decomposition split along y, [parallel] ranks_y = 2)
r = sandsph(["--restart", d_y, "--set", "checkpoint.every_steps=700",
             "--set", "parallel.ranks_y=2"] + COMMON, ranks=2)
ok = r.returncode == 0 and "ckpt_0000000700.h5" in r.stdout
diff = same(ref_state, final_state(d_y)) if ok else ["(restart failed)"]
rep.check(ok and not diff, "A2: resumed on 2 ranks split along y, bit-identical to the "
          "uninterrupted 1-rank run%s" % ("" if not diff else ": " + ", ".join(diff)))

# B: SIGTERM on 1 rank, restart on 2 ranks
d = tempfile.mkdtemp(prefix="sandsph-term-")
p = isolated.Popen([exe, "run", scene, "--output", d, "--force"] + SLOW,
                     env=ENV, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
# signal once the push has started (a push-stage row in series.csv), so
# the test does not depend on the speed of the machine
series = os.path.join(d, "series.csv")
deadline = time.time() + 120
while time.time() < deadline and p.poll() is None:
    try:
        rows = open(series).read().splitlines()[1:]
    except OSError:
        rows = []
    if any(r.split(",")[1] == "1" and int(r.split(",")[0]) > 400 for r in rows if r.count(",") > 2):
        break
    time.sleep(0.05)
p.send_signal(signal.SIGTERM)
out, _ = p.communicate(timeout=120)
print(out)
rep.check(p.returncode == 0 and "writing a checkpoint and stopping" in out,
          "B: SIGTERM -> checkpoint and exit 0 (exit %d)" % p.returncode)
ref2 = tempfile.mkdtemp(prefix="sandsph-ref2-")
sandsph(["--output", ref2, "--force"] + SLOW, check=True)
restartcheck.check(rep, "B", exe, ["run", scene] + SLOW, ref2, d, ranks=2, into="inplace")

# C: unstable on purpose
d = tempfile.mkdtemp(prefix="sandsph-unstable-")
r = sandsph(["--output", d, "--force", "--set", "time.cfl=1.8", "--set", "checkpoint.every_steps=20",
             "--set", "geostatic.enabled=false"] + COMMON)
print(r.stdout[-2000:])
rep.check(r.returncode == 1 and "numerical blow-up at step" in r.stdout and "particle" in r.stdout,
          "C: cfl = 1.8 stops with exit 1 and a blow-up message naming the step and particle")
r2 = sandsph(["--restart", d, "--set", "time.cfl=0.2", "--set", "geostatic.enabled=false",
             "--max-steps", "50"] + COMMON[2:])
print(r2.stdout)
rep.check(r2.returncode == 0 and "restarted from" in r2.stdout,
          "C: the last checkpoint before the blow-up restarts (with cfl = 0.2)")

# C2: the same blow-up on 2 ranks: the failing rank stops every rank (no hang)
d = tempfile.mkdtemp(prefix="sandsph-unstable2-")
t0 = time.time()
r = sandsph(["--output", d, "--force", "--set", "time.cfl=1.8", "--set", "geostatic.enabled=false"] + COMMON,
            ranks=2)
ok, why = exits.expect_exit(r.returncode, exits.FAILED_RUN, r.stdout)
rep.check(ok and "numerical blow-up at step" in r.stdout and time.time() - t0 < 60,
          "C2: on 2 ranks the blow-up stops all ranks (%s, after %.1f s) with the message"
          % (why, time.time() - t0))

# E: an output directory that holds a run is refused without --force/--restart
r = sandsph(["--output", ref] + COMMON)
rep.check(r.returncode == 2 and "already holds a run" in r.stdout,
          "E: a directory holding a run is refused (exit %d) and left alone" % r.returncode)

# D: disk full
mnt = tempfile.mkdtemp(prefix="sandsph-full-")
m = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", mnt], stderr=subprocess.PIPE, text=True)
if m.returncode != 0:
    print("restart: D cannot run here (mount tmpfs failed: %s)" % m.stderr.strip())
    rep.check(False, "D: disk-full test needs a tmpfs mount (run as root)")
else:
    try:
        d = os.path.join(mnt, "run")
        r = sandsph(["--output", d, "--set", "checkpoint.every_steps=300", "--set", "run.max_steps=100000",
                     "--set", "output.snapshot_time=0.002"])
        print(r.stdout[-1500:])
        # exit status 1 (docs/output.md), not a crash (tests/exits.py)
        ok, why = exits.expect_exit(r.returncode, exits.FAILED_RUN, r.stdout)
        rep.check(ok and ("No space" in r.stdout or "disk full" in r.stdout or "failed" in r.stdout),
                  "D: disk full stops the run with exit 1 and a message (%s)" % why)
        bad = []
        for root, _, files in os.walk(d):
            for f in files:
                if f.endswith(".h5"):
                    try:
                        with h5py.File(os.path.join(root, f), "r") as h:
                            if f.startswith("ckpt") and h.attrs.get("complete") not in (b"yes", "yes"):
                                bad.append(f)
                    except Exception:
                        bad.append(f)
        rep.check(not bad, "D: every .h5 under its final name opens and is complete (bad: %s)" % bad)
        copy = tempfile.mkdtemp(prefix="sandsph-full-copy-")
        shutil.copytree(d, copy, dirs_exist_ok=True)
        r2 = sandsph(["--restart", copy, "--max-steps", "20"] + COMMON[2:])
        rep.check(r2.returncode == 0 and "restarted from" in r2.stdout,
                  "D: the newest checkpoint restarts on a disk with space (%s)" % restartcheck.describe_exit(r2.returncode))
    finally:
        subprocess.run(["umount", mnt])
rep.finish()
