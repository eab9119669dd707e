"""[checkpoint] keep and every_wall on the flat elastic layer
(tests/physics/elastic_layer.ini, 918 particles, no geostatic stage), 1 rank.

keep: every_steps = 50, keep = 3, 400 steps: 8 checkpoints written, exactly
  the 3 newest remain (ckpt_0000000300/350/400.h5, their state's step the
  same), and --restart DIR continues from the newest (its message names
  ckpt_0000000400.h5 and step 400) to step 450.
every_wall: every_wall = 0.3 s, the run stopped by run.max_wall_time = 1.5 s
  (which writes one more checkpoint, the last): at least 2 by wall clock
  before it, and each interval between the files' mtimes at least
  0.9 x 0.3 s (the cadence counts from the end of the previous write, so the
  interval is longer; 0.9: the mtime is taken a little before the end).
  No upper bound: this shared machine runs 1 to 10x slower at random.
every_wall = 0 (every_steps = every_time = 0), run.max_wall_time = 1 s:
  only the stop checkpoint, though the run outlasts 3 wall intervals above.

Usage: check_checkpoint_options.py SANDSPH_EXE
"""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py

import restartcheck  # tests/: the checkpoint state by name

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "physics"))
import isolated  # noqa: E402  tests/: a private Open MPI session directory per launch
import scenelib  # noqa: E402

exe = sys.argv[1]
scene = os.path.join(scenelib.HERE, "elastic_layer.ini")
rep = scenelib.Report("checkpoint-options")
BASE = ["geostatic.enabled=false", "checkpoint.every_wall=0"]  # only the cadence under test
dirs = []


def sandsph(sets, extra=()):
    """One rank; returns (output dir, stdout+stderr)."""
    out = tempfile.mkdtemp(prefix="sandsph-ckpt-")
    dirs.append(out)
    cmd = [exe, "run", scene, "--output", out, "--force"] + list(extra)
    for s in BASE + sets:
        cmd += ["--set", s]
    r = isolated.run(cmd, env=dict(scenelib.ENV, OMP_NUM_THREADS="1"), stdout=subprocess.PIPE,
                     stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        print(r.stdout)
    return out, r.stdout, r.returncode


def ckpts(out):
    return sorted(glob.glob(os.path.join(out, "checkpoints", "ckpt_*.h5")))


def step_of(path):
    """The total step count in a checkpoint's state (by name: restartcheck)."""
    return int(restartcheck.ckpt_entries(path)["total_steps"])


# keep
out, log, rc = sandsph(["checkpoint.every_steps=50", "checkpoint.keep=3", "run.max_steps=400"])
names = [os.path.basename(p) for p in ckpts(out)]
want = ["ckpt_%010d.h5" % s for s in (300, 350, 400)]
written = len(re.findall(r"checkpoint \S+ \(step \d+", log))
rep.check(rc == 0 and written == 8 and names == want,
          "keep = 3 after %d checkpoints (want 8): %s remain (want %s)" % (written, names, want))
steps = [step_of(p) for p in ckpts(out)]
rep.check(steps == [300, 350, 400], "their steps: %s (want [300, 350, 400])" % steps)
out2, log2, rc2 = sandsph(["checkpoint.every_steps=50", "checkpoint.keep=3", "run.max_steps=450"],
                       extra=["--restart", out])
m = re.search(r"restarted from (\S+): step (\d+)", log2)
final = scenelib.load(scenelib.snapshots(out2)[-1])["attrs"]["step"] if rc2 == 0 else -1
rep.check(rc2 == 0 and m is not None and os.path.basename(m.group(1)) == want[-1] and m.group(2) == "400"
          and int(final) == 450, "--restart DIR: %s, final step %s (want ckpt_0000000400.h5, step "
          "400 -> 450)" % (m.group(0) if m else "no 'restarted from' line", final))

# every_wall
WALL, LIMIT = 0.3, 1.5
out, log, rc = sandsph(["checkpoint.every_wall=%g" % WALL, "checkpoint.keep=1000",
                        "run.max_wall_time=%g" % LIMIT, "run.max_steps=100000000"])
t = [os.path.getmtime(p) for p in ckpts(out)]
gaps = [b - a for a, b in zip(t[:-1], t[1:-1])]  # between the wall-clock ones (the last: the stop)
rep.check(rc == 0 and "max_wall_time reached" in log and len(t) >= 3,
          "every_wall = %g s, stopped after %g s: %d checkpoints (want >= 2 by wall clock + 1 at the "
          "stop)" % (WALL, LIMIT, len(t)))
rep.check(len(gaps) >= 1 and min(gaps) >= 0.9 * WALL,
          "every_wall = %g s: intervals %s s, none shorter than 0.9 x %g" % (
              WALL, ["%.2f" % g for g in gaps], WALL))
out, log, rc = sandsph(["run.max_wall_time=1", "run.max_steps=100000000"])
n = len(ckpts(out))
rep.check(rc == 0 and "max_wall_time reached" in log and n == 1,
          "every_wall = 0, stopped after 1 s: %d checkpoint(s) (want 1, the stop's)" % n)
if rep.failed == 0:
    for d in dirs:
        shutil.rmtree(d, ignore_errors=True)
rep.finish()
