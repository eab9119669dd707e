#!/usr/bin/env python3
"""Strong and weak scaling curves of run.sh (DIR/strong.csv, DIR/weak.csv).

    plot.py DIR [FIGURE]   (default DIR/scaling.png)

Left: strong-scaling efficiency per problem size, and the per-step phases
(compute max, halo incl. the reduction wait) of the largest one; right:
weak-scaling efficiency. The 80 % line marks where the brief asks why.
"""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    return [{k: (float(v) if k != "spacing" else v) for k, v in r.items()} for r in csv.DictReader(open(path))]


def main():
    d = sys.argv[1]
    fig_path = sys.argv[2] if len(sys.argv) > 2 else os.path.join(d, "scaling.png")
    strong, weak = rows(os.path.join(d, "strong.csv")), rows(os.path.join(d, "weak.csv"))
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    for sp in sorted({r["spacing"] for r in strong}, reverse=True):
        s = [r for r in strong if r["spacing"] == sp]
        n = [r["ranks"] for r in s]
        ax[0].semilogx(n, [r["efficiency"] for r in s], "o-", base=2,
                       label="%s mm, %d particles" % (float(sp) * 1e3, s[0]["particles"]))
        ax[0].semilogx(n, [r["efficiency_amortized"] for r in s], "x--", base=2,
                       label="%s mm, rebuild amortised" % (float(sp) * 1e3))
        ax[1].loglog(n, [r["s_per_step"] for r in s], "o-", base=2, label="%s mm step" % (float(sp) * 1e3))
        ax[1].loglog(n, [r["compute_max"] for r in s], "s:", base=2, label="%s mm compute (max)" % (float(sp) * 1e3))
        ax[1].loglog(n, [r["halo_max"] for r in s], "^:", base=2, label="%s mm halo + wait (max)" % (float(sp) * 1e3))
    n = [r["ranks"] for r in weak]
    ax[2].semilogx(n, [r["efficiency"] for r in weak], "o-", base=2, label="weak, per particle")
    ax[2].semilogx(n, [r["efficiency_amortized"] for r in weak], "x--", base=2, label="rebuild amortised")
    for a, t in zip(ax, ("strong scaling efficiency", "strong scaling: s per step", "weak scaling efficiency")):
        a.set_xlabel("simulated ranks (64 nodes x 16 cores, fat tree)")
        a.set_title(t)
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=7)
    for a in (ax[0], ax[2]):
        a.axhline(0.8, color="k", lw=0.8, ls=":")
        a.set_ylim(0, 1.2)
    fig.tight_layout()
    fig.savefig(fig_path, dpi=120)
    print("wrote", fig_path)


if __name__ == "__main__":
    main()
