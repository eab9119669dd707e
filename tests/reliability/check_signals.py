"""Issue 12, defect 5: the ways to stop a run, on 2 ranks.

What Open MPI 4.1.4's mpiexec does with a signal it receives (measured
here, tests/reliability/README.md):
  SIGUSR1, SIGUSR2 (and ALRM, TSTP, CONT): forwarded unchanged to every
      rank ("mpiexec: Forwarding signal N to job"); mpiexec's exit status
      is the ranks'. A signal before the ranks are launched is lost.
  SIGTERM, SIGINT, SIGHUP: not forwarded: mpiexec sends the ranks SIGCONT,
      sleeps T = odls_base_sigkill_timeout (default 1) s, sends SIGTERM,
      sleeps T, sends SIGKILL, and exits 1 whatever the ranks do (strace of
      mpiexec, 2026-12-22). The ranks run on for T, then stop after the
      step in progress and write its checkpoint; the SIGKILL ends whatever
      is left of them (with T = 1 they were still in MPI_Finalize after
      the checkpoint), so the checkpoint is there only if the step and the
      write fit in T. The second sleep ends early when a rank exits (T = 3:
      SIGTERM 3.0 s after the signal, rank 0 exited 0 2.4 s later, rank 1
      SIGKILLed at once, mpiexec gone 5.5 s after the signal).
  The ranks have their own process groups: Ctrl-C reaches mpiexec only.
Slurm: scancel and the time limit send SIGCONT+SIGTERM to every process
of the job (mpiexec and the ranks), SIGKILL KillWait (30) s later;
`--signal=B:SIG@T` / `scancel -b -s SIG` signal the batch shell only,
`--signal=SIG@T` the job steps only (not mpiexec's ranks on the first
node), `scancel -f -s SIG` every process.

Cases (stable_wedge_quick, 12000 push steps (3000 ran out before a
forwarded signal arrived once the step got fast); each must end with a complete
checkpoint of the stop step, no .tmp, and continue bit for bit):
  usr1     kill -USR1 mpiexec: exit 0                    (passes now)
  usr2     kill -USR2 mpiexec: exit 0                    (fails: killed by SIGUSR2)
  term     kill -TERM mpiexec, T = 1 s (the default), 200000 push steps (so
           the run cannot end before the ranks get SIGTERM; 12000 did once
           the step got fast: "no stop message, newest checkpoint none"):
           exit 1 exactly, mpiexec ends >= T after the signal, the ranks
           say they stopped, the checkpoint of a step after the signal
           (they ran on for T), continued bit for bit
  int      kill -INT mpiexec (Ctrl-C): the same
  term-late kill -TERM mpiexec with T = 0 (a step and checkpoint that do not
           fit in T, as in a big run): exit 1, no stop message, the stop's
           checkpoint lost, the newest complete one is the last of
           [checkpoint] every_steps = 500, continued bit for bit
  batch    the documented batch script (mpiexec in the background, a trap
           turning TERM/INT/USR1 into USR1 for mpiexec): kill -TERM of the
           shell (scancel -b / --signal=B:TERM): exit 0  (passes now)
  scancel  SIGTERM to every process of the job at once, the script exports
           OMPI_MCA_odls_base_sigkill_timeout=5: a complete checkpoint
  geo      kill -USR1 mpiexec during the geostatic stage: series.csv of the
           continued run identical, no "max_steps reached" claim
           (fails: an extra series row at the stop; the message says
           "NOT converged (max_steps reached)")
  wrapper-term, wrapper-int
           kill -TERM / -INT of scripts/sandsph-mpiexec (the documented
           launcher, which turns them into USR1 for the ranks): exit 0
  early    SIGTERM to a singleton inside MPI_Init (once it has loaded an
           mca_*.so) and 0.15 s after its start: exit 0 (not killed by the
           signal; failed when the handlers were installed only before the
           first step), the stop message, a complete checkpoint of that step
           (step 1 for MPI_Init), not the end of the run (1240 geostatic +
           12000 push steps, > 3 s: one that ignored the signal would end
           with "results in")
"""
import os
import re
import signal
import subprocess
import sys
import time

import h5py

import exits
import isolated
import rellib

exe = sys.argv[1]
rep = rellib.Report("signals")
ARGS = ["--max-steps", "12000"] + rellib.sets("output.series_interval=50",
                                                         "output.snapshot_time=0.02")
# TERM/INT to plain mpiexec: the ranks get SIGTERM T s later, so the run
# must still be going then (200000 push steps: minutes; it is stopped after
# 2T). CADENCE: checkpoints to fall back on when the stop's own is lost.
LONG = ["--max-steps", "200000"] + ARGS[2:]
CADENCE = rellib.sets("checkpoint.every_steps=500")
T_DEFAULT = 1.0  # odls_base_sigkill_timeout (ompi_info --param odls base --level 9)
GEO_ARGS = ["--max-steps", "50"] + rellib.sets(
    "output.series_interval=50", "geostatic.ke_tol=0", "geostatic.max_steps=30000")


def cmd(out, ranks, args, extra=()):
    return rellib.mpi([exe, "run", rellib.QUICK, "--output", out] + args + list(extra), ranks)


def series_rows(d):
    t = rellib.read(os.path.join(d, "series.csv")) or ""
    return [l.split(",") for l in t.splitlines()[1:] if l.count(",") > 5]


def in_push(d):
    return any(r[1] == "1" and int(r[0]) > 1300 for r in series_rows(d))


def in_geostatic(d):
    return any(r[1] == "0" and int(r[0]) >= 400 for r in series_rows(d))


def complete(path):
    try:
        with h5py.File(path, "r") as f:
            c = f.attrs.get("complete")
            return c in (b"yes", "yes")
    except Exception:  # noqa: BLE001
        return False


def state(d):
    cks = rellib.checkpoints(d)
    tmp = [f for f in os.listdir(os.path.join(d, "checkpoints"))] if os.path.isdir(
        os.path.join(d, "checkpoints")) else []
    tmp = [f for f in tmp if f.endswith(".tmp")]
    return cks, tmp


refs = {}


def reference(args):
    key = tuple(args)
    if key not in refs:
        d = rellib.tmpdir("ref")
        r = rellib.run(cmd(d, 1, args, ["--force"]), env=rellib.FAST_ENV, timeout=180)
        if r.returncode != 0:
            print(r.text)
            sys.exit("reference failed")
        refs[key] = d
    return refs[key]


def last_step(d):
    rows = series_rows(d)
    return max(int(r[0]) for r in rows) if rows else -1


def launch(name, sig, how, args, when, env_extra):
    """Starts a 2-rank run, sends sig once `when` holds. Returns (dir,
    exit status, output, reached, the newest series step at the signal,
    s from the signal to the launcher's exit)."""
    d = rellib.tmpdir(name)
    env = dict(rellib.ENV, **(env_extra or {}))
    if how == "batch":  # the documented job script, as Slurm's batch shell
        script = ("trap 'kill -USR1 $pid 2>/dev/null' TERM INT USR1\n"
                  "%s &\npid=$!\n"
                  "wait $pid; rc=$?\n"
                  "while kill -0 $pid 2>/dev/null; do wait $pid; rc=$?; done\n"
                  "exit $rc\n") % " ".join(cmd(d, 2, args, ["--force"]))
        c = ["bash", "-c", script]
    elif how == "wrapper":  # scripts/sandsph-mpiexec, the documented launcher
        c = [WRAPPER] + cmd(d, 2, args, ["--force"])[1:]
    else:
        c = cmd(d, 2, args, ["--force"])
    p = isolated.Popen(c, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       start_new_session=True)
    t0 = time.time()
    reached = False
    while time.time() - t0 < 60 and p.poll() is None:
        if when(d):
            reached = True
            break
        time.sleep(0.01)
    seen, t_sig = last_step(d), time.time()
    if how == "all":
        rellib.signal_tree(p.pid, sig)  # scancel: every process of the job
    else:
        os.kill(p.pid, sig)
    try:
        out, _ = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        rellib.signal_tree(p.pid, signal.SIGKILL)
        out, _ = p.communicate()
    p.wait()
    rellib.reap(p.pid)
    return d, p.returncode, out, reached, seen, time.time() - t_sig


def what(name, sig, how, reached):
    return "%s: %s %s (signalled %s)" % (name, "kill -%s" % signal.Signals(sig).name,
                                         {"mpiexec": "mpiexec", "batch": "the batch shell",
                                          "all": "every process",
                                          "wrapper": "scripts/sandsph-mpiexec"}[how],
                                         "in time" if reached else "LATE/EARLY")


def said_stop(out):
    return out.count("writing a checkpoint and stopping") >= 1 and "stopped at step" in out


def newest_said(cks):
    return os.path.basename(cks[-1]) + (" complete" if complete(cks[-1]) else " INCOMPLETE") \
        if cks else "none"


def continued(name, d, args, ref_args=None):
    """The newest checkpoint of d, continued on 1 rank with args, against
    the uninterrupted run with ref_args (default args)."""
    if not rellib.checkpoints(d):
        rep.check(False, "%s: continued: no checkpoint to continue from" % name)
        return
    r = rellib.run(cmd(d, 1, args, ["--restart", d]), env=rellib.FAST_ENV, timeout=180)
    diff = rellib.compare_runs(reference(ref_args or args), d) if r.returncode == 0 else \
        ["restart exit %d: %s" % (r.returncode, rellib.tail(r.text, 300))]
    rep.check(not diff, "%s: continued on 1 rank, identical to the uninterrupted run%s"
              % (name, "" if not diff else ": " + "; ".join(diff[:3])))


def case(name, sig, how, args=ARGS, when=in_push, env_extra=None, code=0):
    """A stop the ranks see at once: the stop message, a complete newest
    checkpoint, no .tmp, exit `code` exactly; then continued bit for bit."""
    d, rc, out, reached, _, _ = launch(name, sig, how, args, when, env_extra)
    cks, tmp = state(d)
    stopped = said_stop(out)
    newest_ok = bool(cks) and complete(cks[-1])
    code_ok, code_said = exits.expect_exit(rc, code, out)
    ok = reached and stopped and newest_ok and not tmp and code_ok
    rep.check(ok, "%s -> %s, %s, newest checkpoint %s%s" % (
        what(name, sig, how, reached), code_said,
        "the run says it stopped" if stopped else "NO stop message", newest_said(cks),
        ", .tmp left: %s" % tmp if tmp else ""))
    if not ok:
        print(rellib.tail(out, 1500))
    continued(name, d, args)
    return out


def plain_term(name, sig, late=False):
    """TERM/INT to plain mpiexec (module docstring). T = 1 s: the ranks run
    on for T, then checkpoint the step in progress; mpiexec exits 1 after
    T to 2T. late (T = 0): the ranks are killed at once: no stop message, the
    newest complete checkpoint is the last by [checkpoint] every_steps."""
    t = 0.0 if late else T_DEFAULT
    args = LONG + (CADENCE if late else [])
    d, rc, out, reached, seen, dt = launch(
        name, sig, "mpiexec", args, in_push,
        {"OMPI_MCA_odls_base_sigkill_timeout": "0"} if late else None)
    cks, tmp = state(d)
    stopped = said_stop(out)
    newest_ok = bool(cks) and complete(cks[-1])
    step = rellib.ckpt_step(cks[-1]) if cks else -1
    code_ok, code_said = exits.expect_exit(rc, exits.FAILED_RUN, out)
    # the ranks get SIGTERM only after mpiexec's first sleep (measured: 2.05
    # to 2.12 s, both sleeps, with T = 1; the second may end early)
    timing_ok = dt >= t - 0.05
    if late:
        ok = reached and code_ok and not stopped and newest_ok and step % 500 == 0 \
            and step <= seen + 500
        claim = "killed at once: no stop message, the newest checkpoint one of every_steps"
    else:
        ok = reached and code_ok and timing_ok and stopped and newest_ok and not tmp and step > seen
        claim = "SIGTERM after T, the checkpoint of a later step, mpiexec gone after T to 2T"
    rep.check(ok, "%s, T = %g s -> %s, ended %.2f s after the signal, %s, newest checkpoint %s "
              "(step %d; series at step %d when signalled)%s (%s)" % (
                  what(name, sig, "mpiexec", reached), t, code_said, dt,
                  "the run says it stopped" if stopped else "no stop message", newest_said(cks),
                  step, seen, ", .tmp left: %s" % tmp if tmp else "", claim))
    if not ok:
        print(rellib.tail(out, 1500))
    # continued to ARGS' 12000 push steps (the reference of the other
    # cases), or further where the stop came later
    geo = re.search(r"geostatic converged after (\d+) steps", out)
    push = step - (int(geo.group(1)) if geo else 0)
    # (the late case's cadence checkpoints must not change the run: the
    # same reference)
    n = ARGS if push < 11000 else ["--max-steps", str(push + 2000)] + ARGS[2:]
    continued(name, d, n + (CADENCE if late else []), n)


WRAPPER = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                       "scripts", "sandsph-mpiexec")
case("usr1", signal.SIGUSR1, "mpiexec")
case("usr2", signal.SIGUSR2, "mpiexec")
plain_term("term", signal.SIGTERM)
plain_term("int", signal.SIGINT)
plain_term("term-late", signal.SIGTERM, late=True)
case("batch", signal.SIGTERM, "batch")
# mpiexec got the TERM too: its exit 1 (Open MPI), the ranks' checkpoint
case("scancel", signal.SIGTERM, "all", code=exits.FAILED_RUN,
     env_extra={"OMPI_MCA_odls_base_sigkill_timeout": "5"})
# the launcher that makes kill and Ctrl-C clean: exit 0 required
case("wrapper-term", signal.SIGTERM, "wrapper")
case("wrapper-int", signal.SIGINT, "wrapper")
out = case("geo", signal.SIGUSR1, "mpiexec", args=GEO_ARGS, when=in_geostatic)
rep.check("max_steps reached" not in out,
          "geo: a stop in the geostatic stage is not reported as 'NOT converged (max_steps "
          "reached)' (%s)" % [l for l in out.splitlines() if l.startswith("geostatic ")][:1])



def in_mpi_init(pid):
    """MPI_Init has begun: it has loaded an Open MPI component (mca_*.so)."""
    try:
        with open("/proc/%d/maps" % pid) as f:
            return "mca_" in f.read()
    except OSError:
        return False


# early: a signal while the program starts. "MPI_Init": as soon as MPI_Init
# has loaded its first component (70-110 ms after the start here; a signal
# before main() installs the handlers, ~50 ms of dynamic loading, kills any
# program); 0.15 s: the set-up or the first geostatic steps.
for when in ("MPI_Init", 0.15):
    d = rellib.tmpdir("early")
    p = isolated.Popen([exe, "run", rellib.QUICK, "--output", d, "--force"] + ARGS, env=rellib.FAST_ENV,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    t0 = time.time()
    if when == "MPI_Init":
        while not in_mpi_init(p.pid) and p.poll() is None and time.time() - t0 < 10:
            time.sleep(0.001)
    else:
        time.sleep(when)
    p.send_signal(signal.SIGTERM)
    try:
        out, _ = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        out, _ = p.communicate()
    rellib.reap(p.pid)
    code_ok, code_said = exits.expect_exit(p.returncode, exits.SUCCESS, out)
    m = re.search(r"signal received: writing a checkpoint and stopping at step (\d+)", out)
    stop = int(m.group(1)) if m else -1
    cks = rellib.checkpoints(d)
    # stopped, not finished: the stop message, its checkpoint complete (a
    # run that ignored the signal ends after 13240 steps saying "results
    # in"); a signal inside MPI_Init is seen after the very first step
    ok = (code_ok and m and "stopped at step %d;" % stop in out and "results in" not in out
          and cks and rellib.ckpt_step(cks[-1]) == stop and complete(cks[-1])
          and (stop == 1 or when != "MPI_Init"))
    at = "inside MPI_Init" if when == "MPI_Init" else "%.2f s after its start" % when
    rep.check(ok, "early: SIGTERM to a singleton %s -> %s, %s (%s), newest "
              "checkpoint %s%s" % (at, code_said,
                                   "stopped at step %d" % stop if m else
                                   "NO stop message", "step 1 required" if when == "MPI_Init" else
                                   "any step before the end", newest_said(cks),
                                   ", the run FINISHED" if "results in" in out else ""))
    if not ok:
        print(rellib.tail(out, 1000))
rep.finish()
