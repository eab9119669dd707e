"""Issue 12, defects 2, 3, 4, 8 and 10 (restart into a new directory):
restarts from the checkpoints at the edges of the stages.

One uninterrupted reference run of stable_wedge_quick (--max-steps 200,
a checkpoint every 20 steps, all kept: the geostatic stage converges at
step 1240, the run ends at step 1440). Then, each in a copy of it (2-4
through tests/restartcheck.py: the restart from that checkpoint file must
resume there, not rerun or do nothing, and end with every snapshot
dataset and series.csv bit-identical to the reference):

2.  restart from ckpt_0000001240.h5 (the converged geostatic step):
    "geostatic converged after 1240 steps" and bit-identical. Fails now:
    the stage runs on to step 1300 (the checkpoint is written before the
    convergence test of its step, the restart skips that test).
3.  restart from the checkpoint of the last step (1440): bit-identical.
    Fails now: the final snapshot is deleted by output_resume and never
    rewritten.
4.  restart from a geostatic-stage checkpoint (step 600): bit-identical,
    series.csv included. Fails now: the push-start row lacks the at-rest
    residual (w_internal != 0, a_rms of the damped state).
8.  a refused restart (a physics key changed) leaves the run directory
    untouched. Fails now: config.ini is overwritten with the rejected
    configuration.
10. restart into a new --output directory (the old disk is full): exit 0
    and the new directory holds the whole run, identical to the
    reference. Fails now: "snapshot ... is missing", exit 2.
"""
import hashlib
import os
import shutil
import sys

import rellib
import restartcheck

exe = sys.argv[1]
rep = rellib.Report("restart-edges")
ARGS = ["--max-steps", "200"] + rellib.sets("checkpoint.every_steps=20", "checkpoint.keep=1000",
                                            "output.snapshot_time=0.002", "output.series_interval=50")


def run(args, **kw):
    return rellib.sandsph(exe, ["run", rellib.QUICK] + ARGS + list(args), **kw)


ref = rellib.tmpdir("ref")
r = run(["--output", ref, "--force"])
if r.returncode != 0:
    print(r.text)
    sys.exit("reference run failed")
conv = [l for l in r.stdout.splitlines() if l.startswith("geostatic converged after")]
print("reference: %s; %d snapshots, %d checkpoints" % (conv, len(rellib.snapshot_names(ref)),
                                                      len(rellib.checkpoints(ref))))
steps = [rellib.ckpt_step(c) for c in rellib.checkpoints(ref)]
CONV = 1240 if conv and "after 1240 steps" in conv[0] else None
LAST = max(steps)


def ckpt(step):
    return os.path.join(ref, "checkpoints", "ckpt_%010d.h5" % step)


def restart(step, what):
    """A restart from ref's checkpoint of `step` in a copy of ref, through
    the shared check (tests/restartcheck.py)."""
    return restartcheck.check(rep, what, exe, ["run", rellib.QUICK] + ARGS, ref, ckpt(step), into="copy")


# 2: the converged geostatic step
if CONV is None or CONV not in steps:
    rep.check(False, "2: the reference converges at step 1240 with a checkpoint there (%s)" % conv)
else:
    ok, r = restart(CONV, "2 (the converged geostatic step)")
    rep.check(ok and "geostatic converged after 1240 steps" in r.stdout,
              "2: ... and the resumed stage ends at step 1240 (%s)"
              % [l[:60] for l in r.stdout.splitlines() if l.startswith("geostatic ")][:1])

# 3: the last step
restart(LAST, "3 (the last step)")

# 4: a geostatic-stage checkpoint
restart(600, "4 (a geostatic-stage checkpoint)")


# 8: a refused restart leaves the directory alone
def digest(d):
    h = {}
    for root, _, files in os.walk(d):
        for f in files:
            p = os.path.join(root, f)
            with open(p, "rb") as fh:
                h[os.path.relpath(p, d)] = hashlib.sha256(fh.read()).hexdigest()
    return h


d = rellib.copy_run(ref, "refused")
before = digest(d)
r = run(["--restart", d] + rellib.sets("material.quartz_sand.friction=30"))
after = digest(d)
changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
# the refusal is one error (core/error.h's prefix) listing the key, no blank line
err = r.stderr.splitlines()
at = [k for k, l in enumerate(err) if l.startswith("sandsph: error: --restart: the config differs "
                                                   "from the checkpoint's in 1 key(s)")]
key = err[at[0] + 1] if at and at[0] + 1 < len(err) else ""
listed = "friction" in key and "now '30'" in key
rep.check(r.returncode == 2 and listed and "" not in err,
          "8: a restart with a changed friction angle is refused (exit %d) with the key listed: %r"
          % (r.returncode, err[at[0]:at[0] + 3] if at else r.stderr[-300:]))
rep.check(not changed, "8: ... and the run directory is untouched (changed: %s)" % (changed or "none"))

# 10: restart into a new output directory
d = rellib.copy_run(ref, "moved")
new = os.path.join(rellib.tmpdir("newdisk"), "run")
r = run(["--restart", os.path.join(d, "checkpoints", "ckpt_%010d.h5" % 1300), "--output", new])
print(rellib.tail(r.text, 1000))
diff = rellib.compare_runs(ref, new) if r.returncode == 0 else ["exit %d: %s" % (r.returncode, r.stderr.strip()[-200:])]
rep.check(r.returncode == 0 and not diff,
          "10: restart from ckpt 1300 into a new --output directory: the new directory holds "
          "the whole run, identical to the reference%s" % ("" if not diff else ": " + "; ".join(diff[:3])))
for p in [ref]:
    shutil.rmtree(p, ignore_errors=True)
rep.finish()
