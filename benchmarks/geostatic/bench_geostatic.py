#!/usr/bin/python3
"""Geostatic methods compared on one scene at several spacings and rank
counts: wall time of the geostatic stage (as sandsph prints it) and the
residual acceleration the explicit push starts with (one evaluation of the
explicit rates at rest, printed by every method).

For each spacing and rank count it runs
  damped                  the default damped relaxation: time T_d, residual R_d
  implicit                the implicit method with its defaults
  implicit to R_d         implicit with force_tol = R_d, no settle: the time
                          the implicit method needs to reach the damped residual
  k0, k0 settle=1000      the K0 state with 200 / 1000 settle steps
Each run is repeated (--repeat, the smallest wall time is kept) because the
machine may be shared; the CPU seconds of the whole process are given too.

usage: bench_geostatic.py SANDSPH [--scene INI] [--spacings 0.0025,0.00125]
                          [--ranks 1,2] [--repeat 2] [--set s.k=v ...]
Writes a Markdown table on stdout (docs/geostatic.md has the results)."""
import argparse
import os
import re
import resource
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMP_NUM_THREADS="1", OMPI_MCA_rmaps_base_oversubscribe="1",
           OMPI_MCA_mpi_yield_when_idle="1", OMP_WAIT_POLICY="passive")

DONE = re.compile(r"geostatic (\w+) done in ([0-9.eE+-]+) s wall: the push starts with rms "
                  r"residual acceleration ([0-9.eE+-]+) g, max ([0-9.eE+-]+) g")
DAMPED = re.compile(r"geostatic (?:converged|NOT converged.*?) after (\d+) steps")
IMPL = re.compile(r"geostatic implicit: (\d+) solves \((\d+) iterations, ([0-9.]+) s\)")
SETUP = re.compile(r"(\d+) unknowns.*assembly and products ([0-9.]+) s, BoomerAMG setup ([0-9.]+) s")
COUNT = re.compile(r"(\d+) soil \+ (\d+) wall particles")


def run_once(exe, scene, sets, ranks):
    out = tempfile.mkdtemp(prefix="sandsph-bench-")
    cmd = [exe, "run", scene, "--output", out, "--force", "--max-steps", "1",
           "--set", "run.progress_interval=0", "--set", "output.snapshot_geostatic=false"]
    for s in sets:
        cmd += ["--set", s]
    if ranks > 1:
        cmd = ["mpiexec", "-n", str(ranks), "--oversubscribe", "--bind-to", "none"] + cmd
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run(cmd, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        sys.stdout.write(r.stdout)
        raise RuntimeError("failed: " + " ".join(cmd))
    m = DONE.search(r.stdout)
    row = {"wall": float(m.group(2)), "a_rms": float(m.group(3)), "a_max": float(m.group(4)),
           "cpu": (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime), "detail": ""}
    n = COUNT.search(r.stdout)
    row["particles"] = int(n.group(1)) if n else 0
    d = DAMPED.search(r.stdout)
    if d:
        row["detail"] = "%s steps" % d.group(1)
    i = IMPL.search(r.stdout)
    if i:
        st = SETUP.search(r.stdout)
        row["detail"] = ("%s unknowns; assembly+products %s s, AMG setup %s s; %s solves, %s "
                         "iterations, %s s" % (st.group(1), st.group(2), st.group(3),
                                               i.group(1), i.group(2), i.group(3)))
    return row


def run(exe, scene, sets, ranks, repeat):
    rows = [run_once(exe, scene, sets, ranks) for _ in range(repeat)]
    return min(rows, key=lambda r: r["wall"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("--scene", default=os.path.join(ROOT, "config", "shortening_quick.ini"))
    ap.add_argument("--spacings", default="0.0025,0.00125,0.000625")
    ap.add_argument("--ranks", default="1,2")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--set", action="append", default=[], help="extra section.key=value")
    a = ap.parse_args()
    print("| spacing (mm) | soil particles | ranks | method | geostatic wall (s) | process CPU (s) "
          "| rms / max residual at rest (g) | details |")
    print("|---|---|---|---|---|---|---|---|")

    def line(sp, ranks, name, row):
        print("| %g | %d | %d | %s | %.2f | %.1f | %.2e / %.2e | %s |" % (
            1000 * sp, row["particles"], ranks, name, row["wall"], row["cpu"], row["a_rms"],
            row["a_max"], row["detail"]), flush=True)

    for sp in [float(x) for x in a.spacings.split(",")]:
        for ranks in [int(x) for x in a.ranks.split(",")]:
            base = a.set + ["particles.spacing=%g" % sp]
            d = run(a.exe, a.scene, base + ["geostatic.method=damped"], ranks, a.repeat)
            line(sp, ranks, "damped", d)
            line(sp, ranks, "implicit", run(a.exe, a.scene, base + ["geostatic.method=implicit"],
                                           ranks, a.repeat))
            target = ["geostatic.method=implicit", "geostatic.force_tol=%.3g" % d["a_rms"],
                      "geostatic.settle_steps=0", "geostatic.corrections=1000"]
            line(sp, ranks, "implicit to %.2e" % d["a_rms"],
                 run(a.exe, a.scene, base + target, ranks, a.repeat))
            line(sp, ranks, "k0", run(a.exe, a.scene, base + ["geostatic.method=k0"], ranks,
                                     a.repeat))
            line(sp, ranks, "k0 settle=1000", run(a.exe, a.scene, base + [
                "geostatic.method=k0", "geostatic.settle_steps=1000"], ranks, a.repeat))


if __name__ == "__main__":
    main()
