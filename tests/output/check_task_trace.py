"""The step's task graph, read back from its trace ([parallel] trace_steps):
every task ran once per step and none started before what it depends on
had finished, and timings.json has every rank's and thread's phase times.

The shortening quick scene on 2 ranks x 2 threads (oversubscribed: the
threads interleave, which is when a missing dependency shows), 6 task
blocks per rank, 5 traced steps. Per rank and traced step:
  - prepare, rates and update ran exactly once for each block 0..5;
  - rates(k) started after prepare(k-1), prepare(k), prepare(k+1) ended
    (it reads their pair data), update(k) after rates(k-1), rates(k),
    rates(k+1) (it overwrites what they read);
  - the halo tasks are traced (2 ranks: the state halo's completion, the
    wall halo's post and completion), the edge blocks' prepare started
    after the state halo completed, their rates after the wall halo did;
  - the previous step's reduction ([parallel] overlap_reduction, on by
    default with 2 ranks) completed once per step, after every block's
    rates ended and before any update started (they need its time step);
  - timings.json: per_rank lists both ranks, each with 2 threads and the
    seconds of each phase and idle, busy + idle within the graph's time.
Times are MPI_Wtime at a task's start and end, written to 1 ns; a
dependent may start in the same nanosecond its predecessor ended (2 ns of
slack for the rounding of both).

Usage: check_task_trace.py SANDSPH_EXE CONFIG_DIR TOOLS_DIR
"""
import csv
import glob
import json
import os
import subprocess
import sys
from collections import defaultdict

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "physics"))
import scenelib  # noqa: E402

exe, config_dir, tools_dir = sys.argv[1:4]
rep = scenelib.Report("task-trace")
NB, STEPS, SLACK = 6, 5, 2e-9
out = scenelib.run(exe, os.path.join(config_dir, "shortening_quick.ini"),
                   ["parallel.task_blocks=%d" % NB, "parallel.trace_steps=%d" % STEPS,
                    "run.max_steps=40", "geostatic.max_steps=20", "geostatic.min_steps=1"],
                   ranks=2, threads=2)

events = []
for path in sorted(glob.glob(os.path.join(out, "tasks.rank*.csv"))):
    with open(path) as f:
        events += list(csv.DictReader(f))
rep.check(len(glob.glob(os.path.join(out, "tasks.rank*.csv"))) == 2, "a trace file per rank")
by = defaultdict(list)  # (rank, step) -> events
for e in events:
    by[(int(e["rank"]), int(e["step"]))].append(
        (e["phase"], int(e["block"]), float(e["t0_s"]), float(e["t1_s"]), int(e["thread"])))
rep.check(len(by) == 2 * STEPS, "%d traced (rank, step) pairs (want %d)" % (len(by), 2 * STEPS))

once, order, halos, edges, reds = [], [], [], [], []
for (rank, step), ev in sorted(by.items()):
    task, red = {}, []
    for ph, k, t0, t1, _ in ev:
        if ph == "reduction":
            red.append((t0, t1))
        elif ph != "halo":
            task.setdefault((ph, k), []).append((t0, t1))
    once.append(all(len(task.get((ph, k), [])) == 1
                    for ph in ("prepare", "rates", "update") for k in range(NB))
                and len(task) == 3 * NB)

    def start(ph, k):
        return task[(ph, k)][0][0]

    def end(ph, k):
        return task[(ph, k)][0][1]

    if not once[-1]:
        continue
    late = []
    for k in range(NB):
        near = [j for j in (k - 1, k, k + 1) if 0 <= j < NB]
        if start("rates", k) < max(end("prepare", j) for j in near) - SLACK:
            late.append("rates(%d) before a prepare of %s ended" % (k, near))
        if start("update", k) < max(end("rates", j) for j in near) - SLACK:
            late.append("update(%d) before a rates of %s ended" % (k, near))
    order.append((rank, step, late))
    reds.append(len(red) == 1 and
                red[0][0] >= max(end("rates", k) for k in range(NB)) - SLACK and
                min(start("update", k) for k in range(NB)) >= red[0][1] - SLACK)
    h = sorted((t0, t1) for ph, _, t0, t1, _ in ev if ph == "halo")
    halos.append(len(h))
    if len(h) >= 3:
        state_in, walls_in = h[0][1], h[-1][1]
        bad = [k for k in (0, NB - 1) if start("prepare", k) < state_in - SLACK] + \
              [k for k in (0, NB - 1) if start("rates", k) < walls_in - SLACK]
        edges.append(not bad)
    else:
        edges.append(False)

rep.check(once and all(once), "every block's prepare, rates and update ran once per traced step "
          "(%d of %d rank-steps)" % (sum(once), len(once)))
bad_order = [(r, s, l) for r, s, l in order if l]
rep.check(order and not bad_order, "no task started before its dependencies ended%s"
          % ("" if not bad_order else ": rank %d step %d: %s" % (bad_order[0][0], bad_order[0][1],
                                                                  "; ".join(bad_order[0][2]))))
rep.check(halos and min(halos) >= 3, "the halo tasks traced in every rank-step (at least %s)"
          % (min(halos) if halos else "none"))
rep.check(edges and all(edges), "the edge blocks waited for the state halo (prepare) and the "
          "wall halo (rates)")
rep.check(reds and all(reds), "the previous step's reduction completed once per step, after "
          "every rates and before every update (%d of %d rank-steps)" % (sum(reds), len(reds)))
threads = {int(e["thread"]) for e in events}
rep.check(threads == {0, 1}, "both threads ran tasks (threads seen: %s)" % sorted(threads))

with open(os.path.join(out, "timings.json")) as f:
    tj = json.load(f)
per = tj.get("per_rank", [])
rep.check(len(per) == 2 and all(len(r["threads"]) == 2 for r in per),
          "timings.json per_rank: 2 ranks x 2 threads")
keys = ("prepare_s", "halo_s", "rates_s", "update_s", "reduction_s", "idle_s")
ok = all(all(k in th and th[k] >= 0 for k in keys) for r in per for th in r["threads"])
rep.check(ok, "every thread has the seconds of each phase and idle, none negative")
busy = max(sum(th[k] for k in keys) for r in per for th in r["threads"]) if per else 0
rep.check(0 < busy <= tj["wall_s"] * 1.001, "a thread's busy + idle (%.3g s) within the push's "
          "wall time (%.3g s)" % (busy, tj["wall_s"]))
rep.check("reduction_s_max" in tj, "timings.json has the reduction's time apart from the halo")

fig = os.path.join(out, "tasks.png")
r = subprocess.run([sys.executable, os.path.join(tools_dir, "plot_tasks.py"), out, "--out", fig],
                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
print(r.stdout)
rep.check(r.returncode == 0 and os.path.getsize(fig) > 10000, "tools/plot_tasks.py drew the timeline")
rep.finish()
