"""The one restart check (issue 24): a restart must resume from its
checkpoint, not redo the run or do nothing, and end bit-identical to the
uninterrupted reference.

check(...) restarts a run from a checkpoint, into a fresh --output
directory (sandsph copies the snapshots up to the checkpoint and
series.csv into it, src/io/snapshot.c:output_resume), into a copy of the
run directory, or in place, and fails the case unless
  - there is a checkpoint (no silent fresh rerun) and the restart exits 0;
  - it says "restarted from <that checkpoint>: step N", N the step stored
    in the checkpoint's state attribute;
  - it did only the remaining steps: the snapshots up to the checkpoint
    are byte-for-byte those of the run it restarts (copied or untouched:
    a recomputed one carries another provenance), every checkpoint it
    wrote (log and checkpoints/) is after step N, the series.csv rows up
    to the checkpoint are those of the run, and the first row after them
    is at step N or later and after the last of them (the push-start row
    and the final row may be at step N);
  - it wrote at least one snapshot after the checkpoint, and each of
    those carries its own command line (provenance attribute);
  - every dataset of every snapshot (by global id: position, velocity,
    stress, density, plastic strain...), the step/time attributes and
    series.csv equal the reference's bit for bit (rellib.compare_runs).
"""
import hashlib
import os
import re
import sys

import h5py

import exits  # tests/: exit codes, signal deaths

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "reliability"))
import rellib  # noqa: E402

def ckpt_entries(path):
    """The checkpoint's scalar run state by name (its "state" attribute,
    named by "state_names": src/io/checkpoint.c)."""
    with h5py.File(path, "r") as f:
        st = f.attrs["state"]
        names = f.attrs["state_names"]
    names = (names.decode() if isinstance(names, bytes) else str(names)).strip(",").split(",")
    return dict(zip(names, (float(v) for v in st)))


def ckpt_state(path):
    """(stage, step, snapshots written, series rows) stored in a checkpoint."""
    e = ckpt_entries(path)
    return (int(e["stage"]), int(e["total_steps"]), int(e["snapshots_written"]),
            int(e["series_rows"]))


def newest_checkpoint(d):
    """What `--restart DIR` takes first: the newest complete-looking name."""
    cks = rellib.checkpoints(d)
    return cks[-1] if cks else None


def describe_exit(rc, text=""):
    """An exit status in words; a signal death (tests/exits.py: returncode
    -N, 128+N through mpiexec) is named, not a clean failure."""
    died = exits.signal_death(rc, text)
    return "killed by %s" % died if died else "exit %s" % rc


def _sha(path):
    try:
        with open(path, "rb") as f:
            return hashlib.sha256(f.read()).hexdigest()
    except OSError:
        return None


def _provenance(path):
    try:
        with h5py.File(path, "r") as f:
            p = f.attrs.get("provenance", b"")
        return p.decode() if isinstance(p, bytes) else str(p)
    except Exception:  # noqa: BLE001 - an unreadable snapshot has none
        return ""


def _rows(d):
    text = rellib.read(os.path.join(d, "series.csv"))
    return None if text is None else text.splitlines()


def _snap(k):
    return "snap_%05d.h5" % k


def check(rep, label, exe, run_args, ref, source, ranks=1, into="fresh", env=None, timeout=300):
    """Restarts `sandsph run_args --restart SOURCE` (run_args: the scene and
    options, without --output/--force/--restart; SOURCE a run directory,
    its newest checkpoint is taken, or a checkpoint file) and checks it as
    the module docstring says. into: "fresh" (a new --output directory),
    "copy" (a copy of the checkpoint's run directory) or "inplace".
    Reports one check; returns (ok, the restart's rellib.Result, with
    .problems the list of what failed; None when there was no checkpoint)."""
    ck = source if os.path.isfile(source) else newest_checkpoint(source)
    if not ck:
        rep.check(False, "%s: there is no checkpoint to restart from in %s" % (label, source))
        return False, None
    stage, step, nsnap, nrows = ckpt_state(ck)
    run_dir = os.path.dirname(os.path.dirname(os.path.abspath(ck)))
    if into == "copy":
        run_dir = rellib.copy_run(run_dir, "restart-copy")
        ck = os.path.join(run_dir, "checkpoints", os.path.basename(ck))
        source = ck if os.path.isfile(source) else run_dir
    before = {k: _sha(os.path.join(run_dir, _snap(k))) for k in range(nsnap)}
    rows_before = _rows(run_dir)
    out = os.path.join(rellib.tmpdir("restart-fresh"), "run") if into == "fresh" else run_dir
    args = [a for a in run_args if a not in ("--quiet", "-q")]  # its log is evidence
    r = rellib.sandsph(exe, args + ["--restart", source, "--output", out], ranks=ranks,
                       timeout=timeout, env=env)
    bad = []
    if r.returncode != 0 or r.timed_out:
        bad.append("the restart: %s%s" % (describe_exit(r.returncode, r.text), ", timed out" if r.timed_out else ""))
    m = re.search(r"restarted from (\S+): step (\d+)", r.stdout or "")
    if not m or os.path.basename(m.group(1)) != os.path.basename(ck) or int(m.group(2)) != step:
        bad.append("no 'restarted from %s: step %d' (%s)" % (os.path.basename(ck), step,
                                                            m.group(0) if m else "nothing"))
    early = sorted({int(s) for s in re.findall(r"^checkpoint \S+ \(step (\d+)", r.stdout or "", re.M)
                    if int(s) <= step} |
                   {rellib.ckpt_step(c) for c in rellib.checkpoints(out)
                    if into == "fresh" and rellib.ckpt_step(c) <= step})
    if early:
        bad.append("it wrote checkpoints at or before step %d: %s (recomputed?)" % (step, early))
    redone = [k for k in range(nsnap) if _sha(os.path.join(out, _snap(k))) != before[k] or before[k] is None]
    if redone:
        bad.append("snapshots up to the checkpoint not those of the run (%d of %d, first %s)"
                   % (len(redone), nsnap, _snap(redone[0])))
    new = [n for n in rellib.snapshot_names(out) if int(n[5:10]) >= nsnap]
    mine = "--restart %s --output %s" % (source, out)  # its command line, in every file it wrote
    foreign = [n for n in new if mine not in _provenance(os.path.join(out, n))]
    if not new or foreign:
        bad.append("snapshots after the checkpoint written by the restart: %d, by something else: %s"
                   % (len(new) - len(foreign), foreign[:3]))
    rows = _rows(out)
    if rows is None or rows_before is None or len(rows_before) < nrows + 1 or rows[:nrows + 1] != rows_before[:nrows + 1]:
        bad.append("series.csv rows up to the checkpoint (%d) not those of the run" % nrows)
    else:
        # (step, stage): the push-start row and the final row may share the
        # checkpoint's step, never a row already written
        key = [(int(float(x.split(",")[0])), int(float(x.split(",")[1]))) for x in rows[1:]]
        if len(key) > nrows and not (key[nrows][0] >= step and (nrows == 0 or key[nrows] > key[nrows - 1])):
            bad.append("the first series row after the checkpoint is at (step, stage) %s, not after "
                       "step %d and %s" % (key[nrows], step, key[nrows - 1] if nrows else "-"))
    if r.returncode == 0:
        bad += rellib.compare_runs(ref, out)[:4]
    ok = rep.check(not bad, "%s: restart from %s (%s stage, step %d) on %d rank(s) into %s resumed there "
                   "and ends bit-identical to the uninterrupted run (every dataset, series.csv)%s"
                   % (label, os.path.basename(ck), "push" if stage == 1 else "geostatic", step, ranks,
                      {"fresh": "a fresh directory", "copy": "a copy of the run", "inplace": "the run"}[into],
                      "" if not bad else ": " + "; ".join(bad)))
    if not ok:
        print(rellib.tail(r.text, 1500))
    r.problems = bad
    return ok, r
