"""Issue 24: the test of the restart tests. The shared restart check
(tests/restartcheck.py, used by every restart test) must pass the real
sandsph and fail each of three mutant executables:

  noop       `run --restart` does nothing and exits 0;
  drop-eps   the checkpoint reader "forgets" eps_p: the wrapper rewrites
             the checkpoint's eps_p column as zeros (same chunks, with
             Fletcher32, so the real reader accepts it) and then runs the
             real sandsph;
  recompute  the checkpoint is ignored: `--restart X` becomes `--force`,
             the run is computed again from the start.

stable_wedge_quick as in check_restart_edges.py (--max-steps 200, a
checkpoint every 20 steps: the geostatic stage converges at step 1240,
the run ends at 1440, 697 particles); each executable restarts from the
push-stage ckpt 1320 into a fresh --output directory and from the
geostatic-stage ckpt 600 in a copy of the run, each from its own copy of
the reference (drop-eps rewrites its checkpoint). The eps_p of both
checkpoints is checked to be non-zero (else drop-eps would change nothing).
"""
import os
import stat
import sys

import h5py
import numpy as np

import rellib
import restartcheck

exe = os.path.abspath(sys.argv[1])
rep = rellib.Report("restart-mutants")
RUN = ["run", rellib.QUICK, "--max-steps", "200"] + rellib.sets(
    "checkpoint.every_steps=20", "checkpoint.keep=1000", "output.snapshot_time=0.002",
    "output.series_interval=50")
CASES = [(1320, "fresh"), (600, "copy")]

NOOP = """#!/bin/sh
case " $* " in *" --restart "*) exit 0;; esac
exec %(exe)s "$@"
"""
DROP_EPS = """#!%(py)s
import glob, os, sys
import h5py, numpy as np
a = sys.argv[1:]
if "--restart" in a:
    t = a[a.index("--restart") + 1]
    if os.path.isdir(t):
        t = sorted(glob.glob(os.path.join(t, "checkpoints", "ckpt_*.h5")))[-1]
    with h5py.File(t, "r+") as f:
        e = f["eps_p"]
        z, chunks = np.zeros(e.shape, e.dtype), e.chunks
        del f["eps_p"]
        f.create_dataset("eps_p", data=z, chunks=chunks, fletcher32=True)
os.execv(%(exe)r, [%(exe)r] + a)
"""
RECOMPUTE = """#!%(py)s
import os, sys
a = sys.argv[1:]
if "--restart" in a:
    i = a.index("--restart")
    a[i:i + 2] = ["--force"]
os.execv(%(exe)r, [%(exe)r] + a)
"""


def wrapper(name, text):
    path = os.path.join(rellib.tmpdir("mutant"), name)
    with open(path, "w") as f:
        f.write(text % {"exe": exe, "py": sys.executable})
    os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR)
    return path


ref = rellib.tmpdir("ref")
r = rellib.sandsph(exe, RUN + ["--output", ref, "--force", "--quiet"])
if r.returncode != 0:
    print(r.text)
    sys.exit("reference run failed")
for step, _ in CASES:
    with h5py.File(os.path.join(ref, "checkpoints", "ckpt_%010d.h5" % step), "r") as f:
        n = int(np.count_nonzero(f["eps_p"][...]))
    rep.check(n > 0, "the reference's ckpt %d holds non-zero eps_p (%d particles)" % (step, n))

for name, text in [("real", None), ("noop", NOOP), ("drop-eps", DROP_EPS), ("recompute", RECOMPUTE)]:
    prog = exe if text is None else wrapper(name, text)
    for step, into in CASES:
        src = rellib.copy_run(ref, name)
        sub = rellib.Report("  restartcheck[%s]" % name)
        ok, rr = restartcheck.check(sub, "ckpt %d, %s" % (step, into), prog, RUN, ref,
                                    os.path.join(src, "checkpoints", "ckpt_%010d.h5" % step), into=into)
        why = "; ".join(rr.problems) if rr is not None else "no restart"
        if text is None:
            rep.check(ok, "the real sandsph passes the restart check (ckpt %d, %s)" % (step, into))
        elif name == "drop-eps":  # read back, resumed, and caught by the comparison of eps_p
            rep.check(not ok and "plastic_strain" in why and "restarted from" not in why,
                      "mutant %s fails the restart check on plastic_strain (ckpt %d, %s): %s"
                      % (name, step, into, why[:300]))
        else:
            rep.check(not ok, "mutant %s fails the restart check (ckpt %d, %s): %s"
                      % (name, step, into, why[:300]))
rep.finish()
