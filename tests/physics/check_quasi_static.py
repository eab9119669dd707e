"""The quasi-static monitor ([run] quasi_static_check, run/push.c): the
series columns kinetic_ratio (kinetic / elastic energy of the soil) and
inertial (gamma_rms dx sqrt(rho / p)), and the warning / stop when a run
leaves the quasi-static regime. On the quick taper (first 1 cm):
  - at its own wall speed V = 2 cm/s: no warning; kinetic_ratio 0.02-0.1,
    inertial 1e-3 - 6e-3 after the start (measured 0.04-0.07, 0.003-0.0045);
  - the theory's scaling in V (same E): inertial ~ V and kinetic_ratio ~
    V^2: at 4 V the medians rise 4x (within 25 %) and 16x (within 40 %);
  - at 4 V the default limits are passed: a warning with the step and the
    numbers, exit 0 (warn) or exit 1 with the message and no MPI banner
    (stop), also on 2 ranks.
And the result summary at the end of a run (`--summary`) and from
`sandsph analyze DIR`."""
import os
import sys
import tempfile

import numpy as np

import isolated
import scenelib

exe = sys.argv[1]
scene = os.path.join(scenelib.ROOT, "config", "taper_sand_quick.ini")
rep = scenelib.Report("quasi-static")


def launch(V, extra=(), ranks=1):
    out = tempfile.mkdtemp(prefix="sandsph-test-")
    cmd = [exe, "run", scene, "--output", out, "--force", "--quiet", "--set", "run.shortening=0.01",
           "--set", "wall.mobile.velocity=%g 0" % -V] + list(extra)
    if ranks > 1:
        cmd = ["mpiexec", "-n", str(ranks), "--oversubscribe", "--bind-to", "none"] + cmd
    r = isolated.run(cmd, env=dict(scenelib.ENV, OMP_NUM_THREADS="1"), capture_output=True, text=True)
    return r, out


def medians(out):
    a = np.genfromtxt(os.path.join(out, "series.csv"), delimiter=",", names=True)
    m = (a["stage"] == 1) & (a["shortening"] > 0.002)
    return np.median(a["kinetic_ratio"][m]), np.median(a["inertial"][m]), m.sum()


r1, o1 = launch(0.02, ["--summary"])
k1, i1, n1 = medians(o1)
rep.check(r1.returncode == 0 and "warning" not in r1.stderr and n1 >= 5,
          "V = 2 cm/s: exit %d, no warning (%d series rows)" % (r1.returncode, n1))
rep.check(0.02 < k1 < 0.1 and 1e-3 < i1 < 6e-3,
          "V = 2 cm/s: kinetic/elastic %.3g (0.02-0.1), inertial number %.3g (1e-3 - 6e-3)" % (k1, i1))
# the result summary: `run --summary` prints it (tools/summary.py) and
# `sandsph analyze DIR` prints it again; a missing directory is exit 2
rep.check("slope alpha at" in r1.stdout and os.path.exists(os.path.join(o1, "summary.json")),
          "run --summary prints the result table and writes summary.json")
ra = isolated.run([exe, "analyze", o1], env=scenelib.ENV, capture_output=True, text=True)
rb = isolated.run([exe, "analyze", o1 + "-missing"], env=scenelib.ENV, capture_output=True, text=True)
rep.check(ra.returncode == 0 and "slope alpha at" in ra.stdout and rb.returncode == 2,
          "sandsph analyze DIR: exit %d with the table; a missing directory: exit %d"
          % (ra.returncode, rb.returncode))
r4, o4 = launch(0.08)
k4, i4, _ = medians(o4)
rep.check(abs(i4 / i1 / 4 - 1) < 0.25 and abs(k4 / k1 / 16 - 1) < 0.4,
          "4 V: inertial x%.2f (4 +- 25 %%), kinetic/elastic x%.1f (16 +- 40 %%)" % (i4 / i1, k4 / k1))
rep.check(r4.returncode == 0 and "left the quasi-static regime at step" in r4.stderr
          and r4.stderr.count("sandsph: warning: the run left") == 1,
          "4 V, warn: exit %d, one warning with the step and the numbers" % r4.returncode)
for ranks in (1, 2):
    rs, _ = launch(0.08, ["--set", "run.quasi_static_check=stop"], ranks)
    err = rs.stderr + rs.stdout
    rep.check(rs.returncode == 1 and "sandsph: error: the run left the quasi-static regime" in err
              and "MPI_ABORT" not in err,
              "4 V, stop, %d rank(s): exit %d, the message, no MPI_ABORT banner" % (ranks, rs.returncode))
rep.finish()
