"""A geostatic stage that ends unconverged ([geostatic] on_not_converged).

The scene (tests/physics/determinism.ini: a layer with a column on it) is
far from rest after 100-200 damped steps, so every run below ends its
relaxation at max_steps.

W. warn (the default), under --quiet: the run goes on (exit 0) and says on
   stderr that the stage did not converge, with its numbers.
S. stop, on 2 ranks: exit 1 exactly, no signal death (none hangs), a message that
   names the checkpoint of the last relaxation step and how to go on, and
   that checkpoint on disk.
R. The restart of S (1 rank) with a larger max_steps continues the
   relaxation: its end state is bit-identical to W's uninterrupted
   200-step stage.
"""
import os
import subprocess
import sys
import tempfile

import exits  # tests/: the exit codes, a crash told apart
import isolated  # tests/: a private Open MPI session directory per launch
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "physics"))
import scenelib  # noqa: E402

exe = sys.argv[1]
scene = os.path.join(scenelib.HERE, "determinism.ini")
rep = scenelib.Report("geostatic-unconverged")
ENV = dict(scenelib.ENV, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
KEEP = ["--quiet", "--set", "output.snapshot_geostatic=true", "--max-steps", "1"]


def sandsph(args, ranks=1):
    cmd = [exe, "run", scene] + args
    if ranks > 1:
        cmd = ["mpiexec", "-n", str(ranks), "--oversubscribe", "--bind-to", "none"] + cmd
    return isolated.run(cmd, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                        timeout=120)


def geostatic_state(d):
    return scenelib.load(scenelib.snapshots(d)[0])


# W
w = tempfile.mkdtemp(prefix="sandsph-geo-warn-")
r = sandsph(["--output", w, "--force", "--set", "geostatic.max_steps=200"] + KEEP)
msg = "sandsph: warning: geostatic stage NOT converged (max_steps = 200 reached) after 200 steps"
rep.check(r.returncode == 0 and msg in r.stderr,
          "W: warn under --quiet: exit %d, stderr: %s" % (r.returncode, r.stderr.strip()[:300]))

# S
s = tempfile.mkdtemp(prefix="sandsph-geo-stop-")
r = sandsph(["--output", s, "--force", "--set", "geostatic.max_steps=100",
             "--set", "geostatic.on_not_converged=stop"] + KEEP, ranks=2)
ck = os.path.join(s, "checkpoints", "ckpt_0000000100.h5")
said = r.stderr.strip()
# exit 1 exactly (a failed run): a crash (-N, 128+N through mpiexec) that
# happened to print the message is not a clean stop
code_ok, code_said = exits.expect_exit(r.returncode, exits.FAILED_RUN, r.stdout + r.stderr)
rep.check(code_ok and "NOT converged (max_steps = 100 reached)" in said and
          "a checkpoint of step 100" in said and "--restart" in said,
          "S: stop on 2 ranks: %s, stderr: %s" % (code_said, said[:400]))
rep.check(said.count("sandsph: error:") == 1, "S: one message, from rank 0 (%d)"
          % said.count("sandsph: error:"))
cdir = os.path.join(s, "checkpoints")
rep.check(os.path.exists(ck), "S: the checkpoint of step 100 is on disk (%s)"
          % (sorted(os.listdir(cdir)) if os.path.isdir(cdir) else "no checkpoints directory"))

# R
r = sandsph(["--restart", s, "--set", "geostatic.max_steps=200"] + KEEP[1:])  # not quiet
ok = r.returncode == 0 and "ckpt_0000000100.h5" in r.stdout  # resumed, not started again
diff = ["(restart failed or did not resume: %s)" % (r.stdout + r.stderr).strip()[-400:]]
if ok:
    a, b = geostatic_state(w), geostatic_state(s)
    diff = [k for k in a if k != "attrs" and not np.array_equal(a[k], b[k])]
rep.check(ok and not diff, "R: restarted with max_steps = 200, the relaxation continued from "
          "step 100 and ended bit-identical to the uninterrupted 200 steps%s"
          % ("" if not diff else ": " + ", ".join(diff)))
rep.finish()
