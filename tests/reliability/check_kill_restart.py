"""Issue 12: SIGKILL at seeded random moments, restart, and compare the
whole run directory with an uninterrupted run bit for bit (every dataset
of every snapshot by global id, the snapshot list, series.csv).

stable_wedge_quick, --max-steps 360, a checkpoint every 40 steps (all
kept): the geostatic stage converges at step 1240 (a checkpoint there),
the run ends at step 1600 (a checkpoint there). Moments, drawn with a
fixed seed from strata so that every kind is covered on 1 and 2 ranks:

  geo     a few ms after a geostatic-stage checkpoint appeared
  conv    right after ckpt 1240 (the converged step) appeared
  push    a few ms after a push-stage checkpoint appeared
  tmp     as soon as a checkpoint's .tmp file appears (inside the write)
  hook    inside the k-th checkpoint write (SANDSPH_FAULT_KILL_IN_CHECKPOINT)
  last    inside the checkpoint write of the last step
  rank    (2 ranks) one rank only, after a push checkpoint; mpiexec ends
          the other
  done    after the run completed: restart from the last step's checkpoint
          (the state a kill between that checkpoint and the end leaves),
          into a fresh --output directory

Everything is SIGKILLed (mpiexec and the ranks) unless noted. A kill
that misses its moment (the checkpoint never appeared, the hook left no
.tmp, the run had ended or reached its end) three draws in a row fails
the case. The restart (`--restart DIR`, the newest complete checkpoint,
in the killed run's directory) runs on 1 or 2 ranks (drawn)
through tests/restartcheck.py: no checkpoint is a failure (never a fresh
rerun), and it must resume from that checkpoint (its log, the snapshots
and series rows before it untouched, the snapshots after it rewritten by
the restart) and end bit-identical. Expected failures when written (issue
12): geo and conv restarts differ in the push-start row of series.csv and
in snap_00000 (defect 4; conv also re-runs 60 geostatic steps, defect 2),
done loses the final snapshot (defect 3).
"""
import os
import random
import signal
import sys
import time

import isolated
import rellib
import restartcheck

exe = sys.argv[1]
SEED = int(os.environ.get("SANDSPH_SEED", "12"))
rng = random.Random(SEED)
rep = rellib.Report("kill-restart")
ARGS = ["--max-steps", "360"] + rellib.sets(
    "checkpoint.every_steps=40", "checkpoint.keep=1000", "output.snapshot_time=0.002",
    "output.series_interval=50")
GEO_END, LAST, EVERY = 1240, 1600, 40


RUN = ["run", rellib.QUICK] + ARGS


def cmd(out, ranks, extra=()):
    return rellib.mpi([exe] + RUN + ["--output", out] + list(extra), ranks)


def wait_for(p, cond, limit=60):
    t = time.time() + limit
    while time.time() < t and p.poll() is None:
        if cond():
            return True
        time.sleep(0.0005)
    return False


def ck_exists(d, step, tmp=False):
    return os.path.exists(os.path.join(d, "checkpoints", "ckpt_%010d.h5%s" % (step, ".tmp" if tmp else "")))


def kill_run(kind, ranks, out):
    """Starts the run, kills it at the moment of `kind`; returns (a note,
    whether the kill hit that moment: the moment was seen, or the hook's
    .tmp is left, and the run died before its end)."""
    env = dict(rellib.ENV if ranks > 1 else rellib.FAST_ENV)
    note, seen = "", True
    if kind in ("hook", "last"):
        k = LAST // EVERY if kind == "last" else rng.randint(2, LAST // EVERY - 1)
        env["SANDSPH_FAULT_KILL_IN_CHECKPOINT"] = str(k)
        note = "inside checkpoint %d (step %d)" % (k, k * EVERY)
    p = isolated.Popen(cmd(out, ranks, ["--force"]), env=env, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        if kind in ("geo", "conv", "push", "rank"):
            # a step takes ~0.1 ms here: >= 240 steps before the end, so a
            # kill that a loaded machine delivers late still lands in the run
            step = {"geo": rng.randrange(EVERY, GEO_END, EVERY), "conv": GEO_END,
                    "push": rng.randrange(GEO_END + EVERY, LAST - 5 * EVERY, EVERY),
                    "rank": rng.randrange(GEO_END + EVERY, LAST - 5 * EVERY, EVERY)}[kind]
            delay = 0.0 if kind == "conv" else rng.uniform(0.0, 0.005)
            seen = wait_for(p, lambda: ck_exists(out, step))
            time.sleep(delay)
            note = "%.1f ms after ckpt %d appeared%s" % (1e3 * delay, step, "" if seen else " (missed)")
        elif kind == "tmp":  # not the first: a restart needs a complete checkpoint
            step = rng.randrange(2 * EVERY, LAST - 5 * EVERY, EVERY)
            seen = wait_for(p, lambda: ck_exists(out, step, tmp=True))
            note = "when ckpt %d.tmp appeared%s" % (step, "" if seen else " (missed)")
        seen = seen and p.poll() is None  # still running when killed
        if kind == "rank":
            victims = rellib.ranks_of(p.pid)
            v = rng.choice(victims) if victims else p.pid
            os.kill(v, signal.SIGKILL)
            note += ", one rank (pid %d) only" % v
        elif kind not in ("hook", "last"):
            rellib.signal_tree(p.pid, signal.SIGKILL)
        try:
            text, _ = p.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            rellib.signal_tree(p.pid, signal.SIGKILL)
            text, _ = p.communicate()
            note += ", had to be killed"
    finally:
        if p.poll() is None:
            rellib.signal_tree(p.pid, signal.SIGKILL)
        p.wait()
        rellib.reap(p.pid)
    done = rellib.checkpoints(out)
    if kind in ("hook", "last"):
        seen = ck_exists(out, k * EVERY, tmp=True)
    hit = seen and p.returncode != 0 and not ck_exists(out, LAST)
    return "%s; %s; newest complete checkpoint %s" % (
        note, restartcheck.describe_exit(p.returncode), os.path.basename(done[-1]) if done else "none"), hit


import subprocess  # noqa: E402

ref = rellib.tmpdir("ref")
r = rellib.run(cmd(ref, 1, ["--force"]), env=rellib.FAST_ENV, timeout=120)
if r.returncode != 0:
    print(r.text)
    sys.exit("reference run failed")
cks = [rellib.ckpt_step(c) for c in rellib.checkpoints(ref)]
rep.check(GEO_END in cks and LAST in cks and len(rellib.snapshot_names(ref)) >= 4,
          "reference: checkpoints at the converged step %d and the last step %d, %d snapshots"
          % (GEO_END, LAST, len(rellib.snapshot_names(ref))))

PLAN = [(k, 1) for k in ("geo", "conv", "push", "tmp", "hook", "last", "done")] + \
       [(k, 2) for k in ("geo", "push", "tmp", "hook", "last", "rank", "done")]
t_all = time.time()
for kind, ranks in PLAN:
    restart_ranks = rng.choice((1, 2))
    label = "%s on %d rank(s)" % (kind, ranks)
    if kind == "done":  # a completed run: restart from its last step's checkpoint, elsewhere
        d = ref
        if ranks == 2:
            d = rellib.tmpdir("done2")
            rellib.run(cmd(d, 2, ["--force"]), timeout=120)
        restartcheck.check(rep, label + " (completed run)", exe, RUN, ref,
                           os.path.join(d, "checkpoints", "ckpt_%010d.h5" % LAST), ranks=restart_ranks,
                           timeout=120)
        continue
    # a .tmp lives for milliseconds and a loaded machine may see a moment
    # late: up to 3 draws to hit one, else the case fails
    for attempt in range(3):
        d = rellib.tmpdir("kill")
        note, hit = kill_run(kind, ranks, d)
        if hit:
            break
        print("kill-restart: %s: draw %d missed its moment (%s)" % (label, attempt + 1, note))
    if not rep.check(hit, "%s: the kill hit its moment (%s)" % (label, note)):
        continue
    restartcheck.check(rep, label, exe, RUN, ref, d, ranks=restart_ranks, into="inplace", timeout=120)
print("kill-restart: %d cases in %.0f s (seed %d)" % (len(PLAN), time.time() - t_all, SEED))
rep.finish()
