"""A wall motion that ends (issue 27 item 7: [wall] stop_travel /
stop_time) on config/example_gate.ini: a thin gate lifted along its own
face at 5 m/s (no ramp) with stop_travel = 0.06 m, so it stops at push
time t_s = 0.06 / 5 = 0.012 s and rests there; the run goes on to 0.03 s
(the geostatic stage cut to 20 steps: the test is of the wall, not of the
sand's state).

- `sandsph check` accepts the 5 m/s gate (it moves along its face: the
  normal speed 0 is below 0.1 c_p = 1.3 m/s; its travel per step
  5 m/s x cfl h / c_p = 0.25 mm is below 0.25 spacing = 0.62 mm), and
  refuses the same gate pushed across its face at 5 m/s (normal speed
  above 0.1 c_p), with file:line or the --set location;
- in every push snapshot each gate particle is at its rest position moved
  by (0, 5 t) before t_s and by (0, stop_travel) after, to 1e-12 m
  (walls/motion.c: the ramp evaluated at min(t, t_s); the expected value
  5 x 0.012 = 0.06 is exact to round-off, 1e-17 m), with velocity (0, 5)
  before and exactly 0 after; at least two snapshots on each side;
- every other wall particle never moves (bit for bit);
- a checkpoint after the stop (t = 0.02 s) restarts and ends bit for bit
  like the uninterrupted run (tests/restartcheck.py).
"""
import os
import subprocess
import sys

import numpy as np

import isolated  # tests/: a private Open MPI session directory per launch
import restartcheck
import scenelib

exe = sys.argv[1]
scene = os.path.join(scenelib.ROOT, "config", "example_gate.ini")
rep = scenelib.Report("wall-stop")
V, TRAVEL = 5.0, 0.06
T_STOP = TRAVEL / V


def check(*sets):
    cmd = [exe, "check", scene] + [a for s in sets for a in ("--set", s)]
    return isolated.run(cmd, env=scenelib.ENV, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                        text=True)


r = check()
rep.check(r.returncode == 0, "sandsph check accepts the gate lifted along its face at 5 m/s (exit %d)"
          % r.returncode)
r = check("wall.gate.velocity=5 0", "wall.gate.stop_travel=0")
msg = [l for l in r.stdout.splitlines() if "[wall.gate] velocity: normal speed 5 m/s" in l]
rep.check(r.returncode == 2 and msg, "the same gate pushed across its face at 5 m/s is refused "
          "(exit %d: %s)" % (r.returncode, (msg or ["-"])[0][:150]))

SETS = ["run.end_time=0.03", "geostatic.max_steps=20", "geostatic.min_steps=1",
        "output.snapshot_time=0.004", "checkpoint.every_time=0.01", "checkpoint.keep=10"]
out = scenelib.run(exe, scene, sets=SETS)
snaps = scenelib.snapshots(out)
rest = scenelib.load(snaps[0])
x0 = rest["position"][:, :2]
wall = rest["kind"] == 1
gate = wall & (x0[:, 0] > 0.0575) & (x0[:, 0] < 0.065) & (x0[:, 1] > 0.0075)
others = wall & ~gate
worst = 0.0
vbad = moved = 0
before = after = 0
for path in snaps[1:]:
    s = scenelib.load(path)
    if int(s["attrs"].get("stage", 1)) != 1:
        continue
    t = float(s["attrs"]["time"])
    stopped = t >= T_STOP
    after += stopped
    before += not stopped
    dy = TRAVEL if stopped else V * t
    d = s["position"][gate, :2] - x0[gate]
    worst = max(worst, float(np.max(np.abs(d[:, 1] - dy))), float(np.max(np.abs(d[:, 0]))))
    vy = 0.0 if stopped else V
    vbad += int(np.count_nonzero(s["velocity"][gate, 0] != 0.0) +
                np.count_nonzero(s["velocity"][gate, 1] != vy))
    moved += int(np.count_nonzero(s["position"][others] != rest["position"][others]))
rep.check(before >= 2 and after >= 2 and worst < 1e-12,
          "%d gate particles in %d snapshots before and %d after the stop at %.3f s: displacement "
          "(0, 5 t), then (0, stop_travel = %g m), to %.1e m (< 1e-12)"
          % (gate.sum(), before, after, T_STOP, TRAVEL, worst))
rep.check(vbad == 0, "gate velocity (0, 5) m/s before the stop and exactly 0 after (%d components "
          "differ)" % vbad)
rep.check(moved == 0, "the other walls never moved (%d coordinates moved)" % moved)

cks = sorted(scenelib.glob.glob(os.path.join(out, "checkpoints", "ckpt_*.h5")))
late = [c for c in cks if restartcheck.ckpt_entries(c).get("time", 0.0) > T_STOP
        and int(restartcheck.ckpt_entries(c)["stage"]) == 1]
restartcheck.check(rep, "restart after the stop", exe,
                   ["run", scene] + [a for s in SETS for a in ("--set", s)], out,
                   late[0] if late else out)
rep.finish()
