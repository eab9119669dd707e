#!/usr/bin/env python3
"""A task timeline of a few steps, as SWIFT's task plots: one row per rank
and thread, one bar per task, coloured by phase.

    tools/plot_tasks.py RUN_DIR [--out FIGURE] [--steps N]

RUN_DIR is a run made with `--set parallel.trace_steps=N` (its
tasks.rank<R>.csv). FIGURE may be .png or .pdf (default
RUN_DIR/tasks.png). Prints, per rank and thread, the busy fraction of the
traced span and the time in each phase."""
import argparse
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PHASES = ("prepare", "halo", "rates", "update", "reduction")
COLOURS = {"prepare": "#4c72b0", "halo": "#dd8452", "rates": "#55a868", "update": "#c44e52",
           "reduction": "#8172b2"}


def read(run_dir):
    rows = []
    for path in sorted(glob.glob(os.path.join(run_dir, "tasks.rank*.csv"))):
        with open(path) as f:
            for r in csv.DictReader(f):
                rows.append({"step": int(r["step"]), "rank": int(r["rank"]),
                             "thread": int(r["thread"]), "phase": r["phase"],
                             "block": int(r["block"]), "t0": float(r["t0_s"]),
                             "t1": float(r["t1_s"])})
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", help="figure path (.png or .pdf); default RUN_DIR/tasks.png")
    ap.add_argument("--steps", type=int, default=0, help="only the first N traced steps")
    a = ap.parse_args(argv)
    rows = read(a.run_dir)
    if not rows:
        sys.exit("%s: no tasks.rank*.csv with tasks: run with --set parallel.trace_steps=3"
                 % a.run_dir)
    steps = sorted({r["step"] for r in rows})
    if a.steps > 0:
        keep = set(steps[: a.steps])
        rows = [r for r in rows if r["step"] in keep]
        steps = sorted(keep)
    lanes = sorted({(r["rank"], r["thread"]) for r in rows})
    y = {lane: i for i, lane in enumerate(lanes)}
    t_lo = min(r["t0"] for r in rows)
    t_hi = max(r["t1"] for r in rows)
    fig, ax = plt.subplots(figsize=(11, 1.0 + 0.45 * len(lanes)))
    for ph in PHASES:
        for lane in lanes:
            bars = [((r["t0"] - t_lo) * 1e3, (r["t1"] - r["t0"]) * 1e3)
                    for r in rows if r["phase"] == ph and (r["rank"], r["thread"]) == lane]
            if bars:
                ax.broken_barh(bars, (y[lane] - 0.4, 0.8), facecolors=COLOURS[ph],
                               edgecolor="black", linewidth=0.2)
    for st in steps:  # the first task of each step
        t = min(r["t0"] for r in rows if r["step"] == st)
        ax.axvline((t - t_lo) * 1e3, color="grey", linewidth=0.6, linestyle=":")
    ax.set_yticks(range(len(lanes)))
    ax.set_yticklabels(["rank %d thread %d" % lane for lane in lanes])
    ax.invert_yaxis()
    ax.set_xlabel("time (ms) from the first traced task; dotted: a step's first task")
    ax.set_title("%s: tasks of steps %d-%d" % (os.path.basename(os.path.normpath(a.run_dir)),
                                                steps[0], steps[-1]))
    handles = [matplotlib.patches.Patch(color=COLOURS[p], label=p) for p in PHASES]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
    fig.tight_layout()
    out = a.out or os.path.join(a.run_dir, "tasks.png")
    fig.savefig(out, dpi=130)
    span = t_hi - t_lo
    for lane in lanes:
        mine = [r for r in rows if (r["rank"], r["thread"]) == lane]
        busy = sum(r["t1"] - r["t0"] for r in mine)
        per = {p: sum(r["t1"] - r["t0"] for r in mine if r["phase"] == p) * 1e3 for p in PHASES}
        print("rank %d thread %d: busy %.0f%% of %.2f ms; %s" % (
            lane[0], lane[1], 100 * busy / span, span * 1e3,
            ", ".join("%s %.2f ms" % (p, per[p]) for p in PHASES)))
    print("wrote", out)


if __name__ == "__main__":
    main()
