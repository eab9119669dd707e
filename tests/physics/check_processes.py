"""Timed processes of the push stage (issue 27 item 2; src/process/):
syn-tectonic sedimentation and erosion on the shortening benchmark, and a
wall removed at a time (a gate lifted out of a sand column).

Each process scene runs shortened (0.6 cm of shortening, one action every
0.2 cm from 0.2 cm on; sedimentation to a flat 5 cm, 0.75 cm above the
sand, instead of the scene's fill_lows, which acts only once the wedge
has grown; the erosion level lowered to 5.5 cm so that the first action
already cuts the initial wedge, crest 6.0 cm) and must:
  - run on 2 ranks, its log naming each action;
  - keep the particle ledger of series.csv at every row: n_initial +
    n_added - n_removed = n_soil + n_wall exactly (integers), and
    mass_initial + mass_added - mass_removed = mass to 1e-8 relative (the
    columns are printed with 10 significant digits, the sums are exact
    counts times the particle mass);
  - add (sedimentation) or remove (erosion) particles, the new ones with
    ids from n_initial on, in x-then-y order, at rest, with the geostatic
    stress of their column (sigma_yy = -rho g depth, sigma_xx = K0 sigma_yy,
    K0 = nu/(1 - nu) = 0.3/0.7: exact to rounding, 1e-9 relative);
  - write snapshots that read back (sandsph.read) with their changing
    particle count, each with vertex = 0..n-1, which snapshots.xdmf uses
    as the connectivity (gid has gaps);
  - be bit-identical on 1 x 1 and 2 x 1 (every dataset of every snapshot
    by global id, series.csv);
  - restarted from its checkpoint after the first action (step 5000 of
    about 7900), end bit-identical to the uninterrupted 2-rank run
    (tests/restartcheck.py), the gid counter and schedules restored: it
    does exactly the run's actions after step 5000;
  - refuse a restart that adds a process which should have acted before
    the checkpoint, and accept one that starts after it.
The gate scene (tests/physics/gate_release.ini): the gate's particles are
all there before its removal at t = 0.02 s and none after, n_removed is
their number, and the sand flows past and into where the gate stood (its
box face, which puts soil back on it, went with it); a restart after the
removal ends bit-identical (the face stays gone).
"""
import csv
import os
import re
import sys

import numpy as np

import restartcheck  # tests/: puts tests/reliability (rellib) on the path
import rellib  # noqa: E402
import scenelib

exe = sys.argv[1]
rep = scenelib.Report("processes")
C = rellib.CONFIG
COMMON = rellib.sets("run.shortening=0.006", "output.snapshot_shortening=0.002",
                                   "output.series_interval=200", "checkpoint.every_steps=5000")
SCENES = {
    "sedimentation": (os.path.join(C, "shortening_sedimentation_quick.ini"),
                      rellib.sets("process.sediment.start=0.002", "process.sediment.interval=0.002",
                                  "process.sediment.surface=flat", "process.sediment.level=0.05",
                                  "process.sediment.margin=0")),
    "erosion": (os.path.join(C, "shortening_erosion_quick.ini"),
                rellib.sets("process.erode.start=0.002", "process.erode.interval=0.002",
                            "process.erode.level=0.055")),
}


def run(scene, extra, ranks, what):
    out = rellib.tmpdir("proc")
    r = rellib.sandsph(exe, ["run", scene, "--output", out, "--force"] + extra, ranks=ranks,
                       timeout=240)
    if r.returncode != 0:
        print(r.text)
        rep.check(False, "%s: the run failed (exit %s)" % (what, r.returncode))
        rep.finish()
    return out, r.text


def ledger(out):
    with open(os.path.join(out, "series.csv")) as f:
        rows = list(csv.DictReader(f))
    bad = []
    for k, r in enumerate(rows):
        n = int(r["n_initial"]) + int(r["n_added"]) - int(r["n_removed"])
        if n != int(r["n_soil"]) + int(r["n_wall"]):
            bad.append("row %d: %d + %s - %s != %s + %s" % (k, int(r["n_initial"]), r["n_added"],
                                                          r["n_removed"], r["n_soil"], r["n_wall"]))
        m = float(r["mass_initial"]) + float(r["mass_added"]) - float(r["mass_removed"])
        if abs(m - float(r["mass"])) > 1e-8 * float(r["mass"]):
            bad.append("row %d: mass %r != %r" % (k, m, r["mass"]))
    return rows, bad


for kind, (scene, sets) in SCENES.items():
    args = ["run", scene] + COMMON + sets
    ref, log = run(scene, COMMON + sets, 2, kind)
    acts = re.findall(r"process \S+ \(%s\) at step (\d+).*?(\d+) particles added, (\d+) removed" % kind, log)
    rep.check(len(acts) == 3, "%s on 2 ranks: %d actions logged (3 due: 0.2, 0.4, 0.6 cm)" % (kind, len(acts)))
    rows, bad = ledger(ref)
    last = rows[-1]
    rep.check(not bad and len(rows) > 10,
              "%s: the ledger balances at all %d rows of series.csv%s" % (kind, len(rows), "" if not bad else ": " + "; ".join(bad[:3])))
    col = "n_added" if kind == "sedimentation" else "n_removed"
    rep.check(int(last[col]) > 0 and int(last["n_added" if kind == "erosion" else "n_removed"]) == 0,
              "%s: %s particles %s at the end" % (kind, last[col], col[2:]))
    snap = scenelib.load(scenelib.snapshots(ref)[-1])
    n0 = int(last["n_initial"])
    if kind == "sedimentation":
        first = scenelib.load([p for p in scenelib.snapshots(ref)
                               if int(scenelib.load(p)["gid"].max()) >= n0][0])
        new = first["gid"] >= n0
        g = first["gid"][new]
        pos = first["position"][new]
        sig = first["stress"][new]
        order = np.lexsort((pos[:, 1], pos[:, 0]))
        nu = 0.3
        ok_ids = np.array_equal(g, np.arange(n0, n0 + len(g))) and np.array_equal(order, np.arange(len(g)))
        rep.check(ok_ids, "sedimentation: the %d new particles of the first action have ids %d.. in "
                  "x-then-y order" % (len(g), n0))
        k0 = sig[:, 0] / sig[:, 1]
        rep.check(np.all(sig[:, 1] < 0) and np.allclose(k0, nu / (1 - nu), rtol=1e-9, atol=0) and
                  np.all(first["marker"][new] == 20),
                  "sedimentation: new particles compressed (sigma_yy %.3g..%.3g Pa), sigma_xx/sigma_yy "
                  "= %.6f..%.6f (K0 = nu/(1-nu) = %.6f), marker 20"
                  % (sig[:, 1].min(), sig[:, 1].max(), k0.min(), k0.max(), nu / (1 - nu)))
    # snapshots whose particle count changes stay readable: sandsph.read,
    # and the XDMF connectivity from each file's own vertex = 0..n-1
    import sandsph.read as sr
    paths = scenelib.snapshots(ref)
    counts = []
    ok = True
    for path in paths:
        sn = sr.load_snapshot(path)
        n = len(sn["gid"])
        counts.append(n)
        ok = ok and int(sn["attrs"]["n_particles"]) == n and np.array_equal(sn["vertex"], np.arange(n))
    xdmf = open(os.path.join(ref, "snapshots.xdmf")).read()
    topo = re.findall(r'<Topology[^>]*>\s*<DataItem[^>]*>([^<]*)</DataItem>', xdmf)
    ok = ok and topo == ["%s:/vertex" % os.path.basename(q) for q in paths]
    rep.check(ok and len(set(counts)) > 1,
              "%s: %d snapshots of %s particles read back (sandsph.read), each with vertex = 0..n-1, "
              "the XDMF connectivity" % (kind, len(paths), "/".join(str(c) for c in sorted(set(counts)))))
    one, _ = run(scene, COMMON + sets, 1, kind + " 1x1")
    diff = rellib.compare_runs(ref, one)
    rep.check(not diff, "%s: 1 x 1 bit-identical to 2 x 1%s" % (kind, "" if not diff else ": " + "; ".join(diff[:2])))
    _, rr = restartcheck.check(rep, "%s: restart from step 5000 on 2 ranks" % kind, exe, args, ref, ref,
                               ranks=2)
    # the schedules came back: the restart does exactly the actions after
    # step 5000 (an action of a fill already made changes no bit)
    again = re.findall(r"process \S+ \(%s\) at step (\d+)" % kind, rr.text if rr else "")
    rep.check(again == [a[0] for a in acts if int(a[0]) > 5000],
              "%s: the restart's actions at steps %s, the run's after 5000: %s"
              % (kind, again, [a[0] for a in acts if int(a[0]) > 5000]))
    if kind == "sedimentation":
        # the same scene with one more process (--set cannot add a section)
        late = os.path.join(rellib.tmpdir("proc-add"), "late.ini")
        with open(late, "w") as f:
            f.write(open(scene).read() + "\n[process.late]\nkind = erosion\nlevel = 0.055\n")
        for start, ok in ((0.001, False), (0.005, True)):
            r = rellib.sandsph(exe, ["run", late] + COMMON + sets + rellib.sets("process.late.start=%g" % start)
                               + ["--restart", ref, "--output", rellib.tmpdir("proc-add")],
                               ranks=1, timeout=240)
            if ok:
                rep.check(r.returncode == 0 and "process late (erosion)" in r.text,
                          "a restart adding an erosion from 0.5 cm, after the checkpoint: runs and "
                          "erodes (exit %s)" % r.returncode)
            else:
                rep.check(r.returncode == 2 and "would have acted already" in r.text,
                          "a restart adding an erosion that starts at 0.1 cm, before the checkpoint: "
                          "refused (exit %s: %s)" % (r.returncode, (r.text.strip().splitlines() or ["?"])[-1][:200]))

# the gate: a sand column held by a box wall that is removed at t = 0.02 s
GATE = ["run", os.path.join(scenelib.HERE, "gate_release.ini")] + rellib.sets("checkpoint.every_steps=7500")
gate, log = run(GATE[1], GATE[2:], 2, "gate")
snaps = [scenelib.load(p) for p in scenelib.snapshots(gate)]
before = [s for s in snaps if float(s["attrs"]["time"]) < 0.02]
after = [s for s in snaps if float(s["attrs"]["time"]) > 0.02]
n_gate = [int(np.sum((s["kind"] == 1) & (s["position"][:, 0] > 0.05) & (s["position"][:, 1] > 0.0075)))
          for s in snaps]
rows, bad = ledger(gate)
removed = int(rows[-1]["n_removed"])
toe = after[-1]["position"][after[-1]["kind"] == 0][:, 0].max() if after else 0
rep.check(before and after and all(n == removed for n, s in zip(n_gate, snaps) if float(s["attrs"]["time"]) < 0.02)
          and all(n == 0 for n, s in zip(n_gate, snaps) if float(s["attrs"]["time"]) > 0.02)
          and removed > 0 and not bad,
          "gate: %d gate particles before t = 0.02 s, 0 after, n_removed = %d, ledger balances"
          % (n_gate[0], removed))
# the box face went with the particles (time/: a box wall puts soil that
# enters it back on its face): sand now lies where the gate stood
xy = after[-1]["position"][after[-1]["kind"] == 0] if after else np.zeros((0, 3))
inside = int(np.sum((xy[:, 0] > 0.0601) & (xy[:, 0] < 0.0674) & (xy[:, 1] < 0.06)))
rep.check(toe > 0.0675 and inside > 0,
          "gate: the sand flowed past the gate (toe at x = %.4f m > 0.0675, the gate's far face; "
          "%d soil particles where the gate stood)" % (toe, inside))
# a restart after the removal (step 7500; removed at about 6900): the
# wall stays removed, its box face too (remove_wall's resume)
restartcheck.check(rep, "gate: restart from step 7500, after the removal", exe, GATE, gate, gate, ranks=2)
rep.finish()
