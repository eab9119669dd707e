"""The settle of the k0 (and implicit) geostatic methods is a stage like
the others (control/stage.c): it obeys a signal and the checkpoint
cadence, and a restart inside it continues it bit for bit.

Scene: config/stable_wedge_quick.ini, [geostatic] method = k0 with 4000
settle steps (k0 itself takes no step, so the settle is steps 1-4000,
about 0.7 s here), then 20 push steps.

C. checkpoint.every_steps = 1000 writes checkpoints inside the settle
   (steps 1000 ... 4000); a restart from the step-1000 one into a fresh
   directory says it continues the settle at step 1000 of 4000, and every
   snapshot and series.csv end bit-identical to the uninterrupted run.
   Before the stage driver the settle wrote no checkpoint at all.
S. SIGUSR1 0.05 s after the k0 state is set: the run stops INSIDE the
   settle (its newest checkpoint's step < 4000, no push snapshot), exit 0, and the
   restart ends bit-identical to the uninterrupted run. Before, the signal
   waited for the end of the settle (the stop came at push step 4001).
"""
import os
import signal
import subprocess
import sys
import time

import exits  # tests/: the exit codes, a crash told apart
import isolated  # tests/: a private Open MPI session directory per launch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "reliability"))
import rellib  # noqa: E402

exe = sys.argv[1]
rep = rellib.Report("geostatic-settle-stop")
SETTLE = 4000
ARGS = ["--max-steps", "20"] + rellib.sets(
    "geostatic.method=k0", "geostatic.settle_steps=%d" % SETTLE, "output.snapshot_time=0.002",
    "checkpoint.keep=10")


def run(out, extra, timeout=180):
    r = rellib.sandsph(exe, ["run", rellib.QUICK, "--output", out] + ARGS + extra, timeout=timeout)
    return r


ref = rellib.tmpdir("settle-ref")
r = run(ref, ["--force"])
if not exits.expect_exit(r.returncode, 0, r.text)[0]:
    print(r.text)
    sys.exit("the reference run failed: %s" % exits.expect_exit(r.returncode, 0, r.text)[1])

# C: checkpoints inside the settle, and a restart from one of them
ck = rellib.tmpdir("settle-ck")
r = run(ck, ["--force"] + rellib.sets("checkpoint.every_steps=1000"))
steps = [rellib.ckpt_step(c) for c in rellib.checkpoints(ck)]
rep.check(exits.expect_exit(r.returncode, 0, r.text)[0] and {1000, 2000, 3000} <= set(steps),
          "C: checkpoints written inside the settle (steps %s; want 1000, 2000, 3000)" % steps)
first = os.path.join(ck, "checkpoints", "ckpt_%010d.h5" % 1000)
fresh = rellib.tmpdir("settle-fresh")
r = run(fresh, ["--restart", first] + rellib.sets("checkpoint.every_steps=1000"))
said = "continuing its settle at step 1000 of %d" % SETTLE in r.text
ok, how = exits.expect_exit(r.returncode, 0, r.text)
diff = rellib.compare_runs(ref, fresh) if ok else [how]
rep.check(said and not diff, "C: the restart from step 1000 %s the settle and ends identical to the "
          "uninterrupted run%s" % ("continues" if said else "does NOT say it continues",
                                   "" if not diff else ": " + "; ".join(diff[:2])))

# S: a signal inside the settle stops it there
sig = rellib.tmpdir("settle-sig")
cmd = [exe, "run", rellib.QUICK, "--output", sig, "--force"] + ARGS
p = isolated.Popen(cmd, env=rellib.FAST_ENV, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                   text=True, start_new_session=True)
lines, t0 = [], time.time()
for line in p.stdout:  # the k0 state is set; the settle's steps follow
    lines.append(line)
    if line.startswith("geostatic k0 (K0"):
        time.sleep(0.05)
        os.kill(p.pid, signal.SIGUSR1)
        break
rest, _ = p.communicate(timeout=120)
out = "".join(lines) + rest
steps = [rellib.ckpt_step(c) for c in rellib.checkpoints(sig)]
push_snaps = [n for n in rellib.snapshot_names(sig)
              if int(rellib.load_snapshot(os.path.join(sig, n))[1].get("stage", 0)) == 1]
inside = bool(steps) and max(steps) < SETTLE and not push_snaps
ok, how = exits.expect_exit(p.returncode, 0, out)
rep.check(ok and "stopped at step" in out and inside,
          "S: SIGUSR1 in the settle -> %s, newest checkpoint at step %s (inside the settle of %d "
          "steps: %s), push snapshots %d" % (how, max(steps) if steps else
                                              "none", SETTLE, inside, len(push_snaps)))
if steps:
    r = run(sig, ["--restart", sig])
    ok, how = exits.expect_exit(r.returncode, 0, r.text)
    diff = rellib.compare_runs(ref, sig) if ok else [how]
    rep.check(not diff, "S: continued, identical to the uninterrupted run%s"
              % ("" if not diff else ": " + "; ".join(diff[:2])))
rep.finish()
