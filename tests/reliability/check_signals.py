"""Issue 12, defect 5: the ways to stop a run, on 2 ranks.

What Open MPI 4.1.4's mpiexec does with a signal it receives (measured
here, tests/reliability/README.md):
  SIGUSR1, SIGUSR2 (and ALRM, TSTP, CONT): forwarded unchanged to every
      rank ("mpiexec: Forwarding signal N to job"); mpiexec's exit status
      is the ranks'. A signal before the ranks are launched is lost.
  SIGTERM, SIGINT, SIGHUP: not forwarded: mpiexec kills the job with
      SIGCONT, then SIGTERM odls_base_sigkill_timeout (1) s later, then
      SIGKILL another timeout later, and exits 1 whatever the ranks do.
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
  term     kill -TERM mpiexec: every rank stops cleanly (mpiexec's own exit
           status is 1 in Open MPI 4.1.4, not checked)  (timing: 1 s to checkpoint)
  int      kill -INT mpiexec (Ctrl-C): the same          (timing)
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
  early    SIGTERM to a singleton 0.15 s after its start (inside MPI_Init or
           the scene set-up): not killed by the signal (fails: the handlers
           are installed only before the first step)
"""
import os
import signal
import subprocess
import sys
import time

import h5py

import isolated
import rellib

exe = sys.argv[1]
rep = rellib.Report("signals")
ARGS = ["--max-steps", "12000"] + rellib.sets("output.series_interval=50",
                                                         "output.snapshot_time=0.02")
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


def case(name, sig, how, args=ARGS, when=in_push, env_extra=None, want_rc0=True, required=True):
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
    cks, tmp = state(d)
    stopped = out.count("writing a checkpoint and stopping") >= 1 and "stopped at step" in out
    newest_ok = bool(cks) and complete(cks[-1])
    what = "%s: %s %s (signalled %s)" % (name, "kill -%s" % signal.Signals(sig).name,
                                         {"mpiexec": "mpiexec", "batch": "the batch shell",
                                          "all": "every process",
                                          "wrapper": "scripts/sandsph-mpiexec"}[how],
                                         "in time" if reached else "LATE/EARLY")
    ok = reached and stopped and newest_ok and not tmp and (p.returncode == 0 or not want_rc0)
    if not required:  # Open MPI's own TERM/INT handling: a checkpoint only if it fits in 1 s
        print("signals: info: %s -> exit %s, %s, newest checkpoint %s (not required: mpiexec kills "
              "the ranks 1 s after TERM/INT; docs/cluster.md)" % (
                  what, p.returncode, "stopped" if stopped else "no stop message",
                  os.path.basename(cks[-1]) if cks else "none"))
        return out
    rep.check(ok, "%s -> exit %s%s, %s, newest checkpoint %s%s" % (
        what, p.returncode, "" if want_rc0 else " (not checked)",
        "the run says it stopped" if stopped else "NO stop message",
        os.path.basename(cks[-1]) + (" complete" if newest_ok else " INCOMPLETE") if cks else "none",
        ", .tmp left: %s" % tmp if tmp else ""))
    if not ok:
        print(rellib.tail(out, 1500))
    if cks:
        r = rellib.run(cmd(d, 1, args, ["--restart", d]), env=rellib.FAST_ENV, timeout=180)
        diff = rellib.compare_runs(reference(args), d) if r.returncode == 0 else \
            ["restart exit %d: %s" % (r.returncode, rellib.tail(r.text, 300))]
        rep.check(not diff, "%s: continued on 1 rank, identical to the uninterrupted run%s"
                  % (name, "" if not diff else ": " + "; ".join(diff[:3])))
    else:
        rep.check(False, "%s: continued: no checkpoint to continue from" % name)
    return out


WRAPPER = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                       "scripts", "sandsph-mpiexec")
case("usr1", signal.SIGUSR1, "mpiexec")
case("usr2", signal.SIGUSR2, "mpiexec")
case("term", signal.SIGTERM, "mpiexec", want_rc0=False, required=False)
case("int", signal.SIGINT, "mpiexec", want_rc0=False, required=False)
case("batch", signal.SIGTERM, "batch")
case("scancel", signal.SIGTERM, "all", want_rc0=False,
     env_extra={"OMPI_MCA_odls_base_sigkill_timeout": "5"})
# the launcher that makes kill and Ctrl-C clean: exit 0 required
case("wrapper-term", signal.SIGTERM, "wrapper")
case("wrapper-int", signal.SIGINT, "wrapper")
out = case("geo", signal.SIGUSR1, "mpiexec", args=GEO_ARGS, when=in_geostatic)
rep.check("max_steps reached" not in out,
          "geo: a stop in the geostatic stage is not reported as 'NOT converged (max_steps "
          "reached)' (%s)" % [l for l in out.splitlines() if l.startswith("geostatic ")][:1])

# early: a signal while the program starts (MPI_Init, config, scene set-up)
for delay in (0.15, 0.3):
    d = rellib.tmpdir("early")
    p = isolated.Popen([exe, "run", rellib.QUICK, "--output", d, "--force"] + ARGS, env=rellib.FAST_ENV,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    time.sleep(delay)
    p.send_signal(signal.SIGTERM)
    try:
        out, _ = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        out, _ = p.communicate()
    rellib.reap(p.pid)
    rep.check(p.returncode == 0,
              "early: SIGTERM %.2f s after the start of a singleton: exit %s (a negative exit is "
              "death by the signal)%s" % (delay, p.returncode, ", %d checkpoint(s)" % len(rellib.checkpoints(d))))
rep.finish()
