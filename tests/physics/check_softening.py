"""drucker_prager_softening in the quick shortening scene: the sand of
config/shortening_quick.ini (phi 32 deg, c 10 Pa) softened to phi 27 deg
(c kept, as in Buiter et al. 2016, whose sand goes 36 -> 31 deg) between
eps_p 0.5 and 1, pushed 1 cm (about 8 s). From the last snapshot:

(a) the run pushed the 1 cm;
(b) plastic strain localises: some sand reached softening_end, but at most
    10 % of it, and the 10 % most strained sand particles carry at least
    half of the sand's plastic strain (measured 0.77, the same as the
    default model's, 2026-12-22);
(c) yielding sand (plastic_rate > 0) with eps_p >= softening_end lies on
    the residual cone: median |F_27| <= 1e-5 of the stress scale (measured
    2e-8; not 0: the Jaumann rotation after the return and the snapshot's
    eps_p being one increment later), and inside the peak cone, median F_32
    <= -0.03 (measured -0.070; the default model puts the same particles
    at F_32 = 0);
(d) yielding sand with eps_p < softening_start lies on the peak cone, and
    yielding sand in between on the cone of phi(eps_p) interpolated
    linearly here, with eps_p before the last step (the model's explicit
    state; time.dt is fixed for that) (median |F| <= 1e-5 each);
(e) the microbeads, still drucker_prager (phi 21), yield on their own cone.

F is the plane-strain Drucker-Prager fit of docs/theory.md written again
here: alpha = sqrt(6) tan(phi) / sqrt(3 + 4 tan^2 phi), k = sqrt(6) c /
sqrt(3 + 4 tan^2 phi), F = (||s|| + alpha p - k) / (||s|| + |alpha p| + k).
The slope against the default model's is in docs/results.md, not here.

    check_softening.py SANDSPH_EXE [--set KEY=VALUE ...]
"""
import argparse
import os
import shutil
import subprocess

import numpy as np

import isolated  # noqa: E402  (tests/, on the path through scenelib)
import scenelib

PEAK, RESIDUAL, COHESION, START, END = 32.0, 27.0, 10.0, 0.5, 1.0
DT = 4.9e-5  # fixed (the CFL step is 4.94e-5): eps_p before the last step = eps_p - rate dt
SOFT = ["material.quartz_sand.model=drucker_prager_softening",
        "material.quartz_sand.friction_residual=%g" % RESIDUAL,
        "material.quartz_sand.cohesion_residual=%g" % COHESION,
        "material.quartz_sand.softening_start=%g" % START,
        "material.quartz_sand.softening_end=%g" % END,
        "run.shortening=0.01", "output.snapshot_shortening=0.01", "time.dt=%g" % DT]
TOL_F = 1e-5


def yield_f(sig, phi, c):
    t = np.tan(np.radians(phi))
    d = np.sqrt(3 + 4 * t * t)
    a, k = np.sqrt(6) * t / d, np.sqrt(6) * c / d
    p = sig[:, :3].sum(1) / 3
    s = sig.copy()
    s[:, :3] -= p[:, None]
    ns = np.sqrt((s[:, :3] ** 2).sum(1) + 2 * (s[:, 3:] ** 2).sum(1))
    return (ns + a * p - k) / (ns + abs(a * p) + k)


def median_abs(x):
    return float(np.median(abs(x))) if len(x) else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("--set", dest="sets", action="append", default=[])
    a = ap.parse_args()
    rep = scenelib.Report("softening")
    out = scenelib.run(a.exe, os.path.join(scenelib.ROOT, "config", "shortening_quick.ini"),
                       SOFT + a.sets)
    s = scenelib.load(scenelib.snapshots(out)[-1])
    shortening = float(s["attrs"]["shortening"])
    rep.check(shortening >= 0.0099, "pushed %.4f m (asked 0.01)" % shortening)

    soil = s["kind"] == 0
    sand, beads = soil & (s["material"] == 0), soil & (s["material"] == 1)
    e, rate, sig = s["plastic_strain"], s["plastic_rate"], s["stress"]
    es = np.sort(e[sand])[::-1]
    share = es[: len(es) // 10].sum() / es.sum()
    n_end = int((e[sand] >= END).sum())
    rep.check(5 <= n_end <= 0.1 * sand.sum(),
              "%d of %d sand particles reached eps_p >= %g (>= 5, <= 10 %%)"
              % (n_end, sand.sum(), END, ))
    rep.check(share >= 0.5, "the most strained 10 %% of the sand carry %.2f of its eps_p (>= 0.5)"
              % share)

    yielding = rate > 0
    res = sand & yielding & (e >= END)
    f_res, f_peak = yield_f(sig[res], RESIDUAL, COHESION), yield_f(sig[res], PEAK, COHESION)
    rep.check(res.sum() >= 5 and median_abs(f_res) <= TOL_F,
              "%d yielding beyond softening_end: median |F(phi %g)| = %.2e (<= %g)"
              % (res.sum(), RESIDUAL, median_abs(f_res), TOL_F))
    med_peak = float(np.median(f_peak)) if len(f_peak) else float("nan")
    rep.check(med_peak <= -0.03, "  the same inside the peak cone: median F(phi %g) = %.3f (<= -0.03)"
              % (PEAK, med_peak))
    peak = sand & yielding & (e < START)
    f = yield_f(sig[peak], PEAK, COHESION)
    rep.check(peak.sum() >= 5 and median_abs(f) <= TOL_F,
              "%d yielding below softening_start: median |F(phi %g)| = %.2e (<= %g)"
              % (peak.sum(), PEAK, median_abs(f), TOL_F))
    mid = sand & yielding & (e >= START) & (e < END)
    e_before = e[mid] - rate[mid] * DT  # the strength of the last step is that of its start
    phi = PEAK + (e_before - START) / (END - START) * (RESIDUAL - PEAK)
    f = np.array([yield_f(sig[mid][j:j + 1], phi[j], COHESION)[0] for j in range(mid.sum())])
    rep.check(mid.sum() >= 1 and median_abs(f) <= TOL_F,
              "%d yielding in the softening range: median |F(phi(eps_p))| = %.2e (<= %g)"
              % (mid.sum(), median_abs(f), TOL_F))
    b = beads & yielding
    f = yield_f(sig[b], 21.0, COHESION)
    rep.check(b.sum() >= 5 and median_abs(f) <= TOL_F,
              "microbeads (drucker_prager): %d yielding, median |F(phi 21)| = %.2e (<= %g)"
              % (b.sum(), median_abs(f), TOL_F))

    # The model's own state variable (issue 25): the same sum of ||deps^p||
    # as eps_p for its particles, bit for bit (so the law sees what it saw
    # when eps_p was its state), its initial 0 on the others; a restart on
    # another layout continues it bit for bit (every dataset of the last
    # snapshot equal).
    ss = s.get("softening_strain")
    rep.check(ss is not None and np.array_equal(ss[sand], e[sand]) and not ss[~sand].any(),
              "softening_strain (its state variable): = eps_p on the sand (bits), 0 elsewhere")
    # the last 100 steps on 2 ranks (2 ranks run slower on the test machine)
    k = int(s["attrs"]["step"]) - 100
    ck = ["checkpoint.every_steps=%d" % k]
    half = scenelib.run(a.exe, os.path.join(scenelib.ROOT, "config", "shortening_quick.ini"),
                        SOFT + a.sets + ck, max_steps=k)
    cmd = ["mpiexec", "-n", "2", "--oversubscribe", "--bind-to", "none", a.exe, "run",
           os.path.join(scenelib.ROOT, "config", "shortening_quick.ini"), "--restart", half, "--quiet"]
    for x in SOFT + a.sets + ck:
        cmd += ["--set", x]
    r = isolated.run(cmd, env=dict(scenelib.ENV, OMP_NUM_THREADS="1"), stdout=subprocess.PIPE,
                     stderr=subprocess.STDOUT, text=True)
    t = scenelib.load(scenelib.snapshots(half)[-1]) if r.returncode == 0 else {}
    diff = [k for k in s if k != "attrs" and (k not in t or not np.array_equal(s[k], t[k]))]
    rep.check(r.returncode == 0 and not diff and "softening_strain" in t,
              "restart 100 steps before the end on 2 ranks: every dataset of the last snapshot identical "
              "(softening_strain included)%s" % (" -- differs: %s" % diff if diff else ""))
    if r.returncode:
        print(r.stdout[-3000:])
    shutil.rmtree(half, ignore_errors=True)
    shutil.rmtree(out, ignore_errors=True)
    rep.finish()


if __name__ == "__main__":
    main()
