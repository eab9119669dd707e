"""Issue 12, defect 9: docs/config.md says the [parallel] settings leave the
results bit-identical. They must, on 1 x 1 as on 2 ranks, and a restart
that changes them must continue to the same result.

shortening_quick, 1 500 push steps (geostatic.max_steps capped to keep it
short), balance_interval 25 and 0 against the default 500, task_blocks
and balance_trigger changed; every dataset of every snapshot and
series.csv compared. Then a restart from the reference's checkpoint
(step 2500) with another balance_interval, into a fresh directory: it must
resume there (tests/restartcheck.py) and end bit-identical.

Fails now: balance_interval changes the result (every balance check
forces a neighbour rebuild, simulation.c:simulation_step, so the rebuild
steps and with them the summation order depend on the interval).
"""
import sys

import rellib
import restartcheck

exe = sys.argv[1]
rep = rellib.Report("parallel-settings")
SCENE = rellib.os.path.join(rellib.CONFIG, "shortening_quick.ini")
BASE = ["--max-steps", "1500", "--quiet"] + rellib.sets(
    "geostatic.max_steps=1500", "output.snapshot_shortening=0", "output.snapshot_time=0.01",
    "checkpoint.every_steps=2500")


def run(extra, ranks=1):
    out = rellib.tmpdir("par")
    args = ["run", SCENE, "--output", out, "--force"] + BASE + extra
    r = rellib.sandsph(exe, args, ranks=ranks, timeout=300)
    if r.returncode != 0:
        print(r.text)
        raise RuntimeError("run failed")
    return out


ref = run([])
for label, extra, ranks in [("balance_interval=25", rellib.sets("parallel.balance_interval=25"), 1),
                            ("balance_interval=0", rellib.sets("parallel.balance_interval=0"), 1),
                            ("balance_interval=25 on 2 ranks", rellib.sets("parallel.balance_interval=25"), 2),
                            ("task_blocks=3", rellib.sets("parallel.task_blocks=3"), 1),
                            ("balance_interval=100, balance_trigger=0 on 2 ranks", rellib.sets("parallel.balance_trigger=0",
                                                              "parallel.balance_interval=100"), 2)]:
    d = run(extra, ranks)
    diff = rellib.compare_runs(ref, d)
    rep.check(not diff, "%s: bit-identical to the defaults on 1 x 1%s"
              % (label, "" if not diff else ": " + "; ".join(diff[:2])))

# a restart may change [parallel]: from the reference's push-stage
# checkpoint at step 2500, into a fresh directory (tests/restartcheck.py)
restartcheck.check(rep, "balance_interval=25 on restart", exe,
                   ["run", SCENE] + BASE + rellib.sets("parallel.balance_interval=25"), ref, ref)
rep.finish()
