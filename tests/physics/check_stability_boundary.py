"""The stability boundary of the scheme (benchmarks/stability, docs/
performance.md#stability-map) as a test: the quick taper at the default
scheme blows up in its damped geostatic stage from CFL 0.4 up; at CFL 0.5
it must be stopped by the blow-up check, on 1 and on 2 ranks, with exit 1,
the step, the particle, its position and the reason in one
"sandsph: error:" line, no MPI_ABORT banner, and no result written after
it (the run directory keeps no snapshot of the push)."""
import glob
import os
import sys
import tempfile

import isolated
import scenelib

exe = sys.argv[1]
scene = os.path.join(scenelib.ROOT, "config", "taper_sand_quick.ini")
rep = scenelib.Report("stability-boundary")
for ranks in (1, 2):
    out = tempfile.mkdtemp(prefix="sandsph-test-")
    cmd = [exe, "run", scene, "--output", out, "--force", "--quiet", "--set", "time.cfl=0.5",
           "--set", "run.shortening=0.01"]
    if ranks > 1:
        cmd = ["mpiexec", "-n", str(ranks), "--oversubscribe", "--bind-to", "none"] + cmd
    r = isolated.run(cmd, env=dict(scenelib.ENV, OMP_NUM_THREADS="1"), capture_output=True,
                     text=True, timeout=240)
    err = r.stderr + r.stdout
    lines = [l for l in err.splitlines() if l.startswith("sandsph: error: numerical blow-up at step")]
    push_snaps = []
    for f in glob.glob(os.path.join(out, "snap_*.h5")):
        s = scenelib.load(f)
        if int(s["attrs"].get("stage", 0)) == 1:
            push_snaps.append(f)
    rep.check(r.returncode == 1 and len(lines) == 1 and "particle" in lines[0]
              and "left the domain" in lines[0] and "MPI_ABORT" not in err and not push_snaps,
              "CFL 0.5, %d rank(s): exit %d, %s" % (ranks, r.returncode,
                                                    lines[0][16:120] if lines else err[-200:]))
rep.finish()
