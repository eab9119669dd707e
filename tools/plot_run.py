#!/usr/bin/python3
"""Figures of a sandsph run: particle fields at chosen shortenings and the
time series of the global measures. Needs no display (Agg backend).

    tools/plot_run.py RUN_DIR [--shortening 0.02 0.04 ...] [--all]
        [--fields markers,eps_p,pressure,von_mises,vy,dvol,dxy]
        [--sigma1] [--palette 2|4] [--out DIR] [--dpi 150] [--no-series]

For each requested shortening (m) the nearest snapshot is drawn; without
--shortening the last snapshot is (--all: every snapshot). Each field is a
scatter of square markers one particle spacing wide (data units, equal
aspect): soil coloured by the field, walls in grey. PNGs go to
RUN_DIR/figures unless --out is given; their paths are printed. See
docs/output.md.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.colors import ListedColormap, Normalize, TwoSlopeNorm  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandsph_read as sr  # noqa: E402

DEFAULT_FIELDS = "markers,eps_p,pressure,von_mises,vy,dvol,dxy"
PALETTES = {
    2: ["#e8d5a9", "#3c5a82"],
    4: ["#e8d5a9", "#3c5a82", "#d08c3c", "#8c2d2d"],
}
WALL_COLOUR = "0.6"


def field_values(snap, name):
    """(values, label, kind) with kind 'marker', 'sequential' or 'diverging'."""
    u = snap["units"]
    if name == "markers":
        return snap["marker"], "marker (colour layer)", "marker"
    if name == "eps_p":
        return snap["plastic_strain"], r"accumulated plastic strain $\varepsilon^p_{acc}$", "sequential0"
    if name == "pressure":
        return snap["pressure"], r"pressure $p = \mathrm{tr}\,\sigma/3$ (Pa)", "sequential"
    if name == "von_mises":
        return snap["von_mises"], r"von Mises $q = \sqrt{3 J_2}$ (Pa)", "sequential"
    if name in ("vx", "vy"):
        return snap["velocity"][:, 0 if name == "vx" else 1], f"$v_{name[1]}$ (m/s)", "diverging"
    if name == "dvol":
        return snap["dvol"], r"volumetric rate $l_{xx}+l_{yy}$ (1/s)", "diverging"
    if name == "dxy":
        return snap["dxy"], r"shear rate $(l_{xy}+l_{yx})/2$ (1/s)", "diverging"
    if name in snap and isinstance(snap[name], np.ndarray) and snap[name].ndim == 1:
        return snap[name], f"{name} ({u.get(name, '?')})", "sequential"
    raise KeyError(name)


def squares(xy, spacing):
    h = 0.5 * spacing
    offs = np.array([[-h, -h], [h, -h], [h, h], [-h, h]])
    return xy[:, None, :] + offs[None, :, :]


def particle_spacing(snap):
    s = sr.config_float(snap, "particles", "spacing")
    if s and s > 0:
        return s
    pos = snap["position"]
    soil = snap["kind"] == 0
    p = pos[soil] if soil.any() else pos
    if len(p) < 2:
        return 1.0
    area = np.ptp(p[:, 0]) * np.ptp(p[:, 1])
    return float(np.sqrt(area / len(p))) if area > 0 else 1.0


def limits(pos, spacing):
    lo = pos[:, :2].min(axis=0) - spacing
    hi = pos[:, :2].max(axis=0) + spacing
    return lo, hi


def new_figure(lo, hi):
    w = 10.0
    aspect = (hi[1] - lo[1]) / max(hi[0] - lo[0], 1e-300)
    h = float(np.clip(w * aspect + 1.6, 2.8, 12.0))
    return plt.figure(figsize=(w, h))


def field_norm(values, kind, clip=99.5):
    """(norm, cmap) of a field kind for the soil values (one array or a
    list of arrays: a scale shared by several panels). clip: the
    percentile that sets the top (a few particles at a wall corner carry
    the largest plastic strains and would wash out the bands)."""
    v = np.concatenate([np.ravel(np.asarray(a, float)) for a in values]) if isinstance(values, list) \
        else np.ravel(np.asarray(values, float))
    finite = v[np.isfinite(v)]
    if kind == "diverging":
        m = float(np.percentile(np.abs(finite), min(clip, 99.0))) if finite.size else 0.0
        m = m if m > 0 else 1e-30
        return TwoSlopeNorm(0.0, -m, m), "RdBu_r"
    if kind == "sequential0":
        top = float(np.percentile(finite, clip)) if finite.size else 0.0
        top = top if top > 0 else (float(finite.max()) if finite.size and finite.max() > 0 else 1e-30)
        return Normalize(0.0, top), "viridis"
    a = float(np.percentile(finite, 100.0 - clip)) if finite.size else 0.0
    b = float(np.percentile(finite, clip)) if finite.size else 1.0
    if not b > a:
        a, b = a - 1e-30, a + 1e-30
    return Normalize(a, b), "viridis"


def draw_axis(fig, ax, snap, name, spacing, palette=2, sigma1=False, lo=None, hi=None,
              colorbar=True, title=True, norm=None):
    """Draws one field of a snapshot on ax (particles as squares of the
    lattice spacing, walls grey); returns the collection of the soil.
    norm: (Normalize, cmap) from field_norm, e.g. shared by panels; else
    the snapshot's own."""
    values, label, kind = field_values(snap, name)
    pos = snap["position"]
    soil = snap["kind"] == 0
    wall = ~soil
    if lo is None or hi is None:
        lo, hi = limits(pos, spacing) if len(pos) else (np.zeros(2), np.ones(2))
    if wall.any():
        ax.add_collection(PolyCollection(squares(pos[wall, :2], spacing),
                                         facecolors=WALL_COLOUR, edgecolors="none",
                                         antialiased=False))
    v = np.asarray(values[soil], dtype=float)
    coll = None
    if soil.any():
        coll = PolyCollection(squares(pos[soil, :2], spacing), edgecolors="none",
                              antialiased=False)
        if kind == "marker":
            colours = PALETTES[palette]
            k = len(colours)
            coll.set_array(np.mod(v, k))
            coll.set_cmap(ListedColormap(colours))
            coll.set_norm(Normalize(vmin=-0.5, vmax=k - 0.5))
        else:
            nrm, cmap = norm if norm is not None else field_norm(v, kind)
            coll.set_array(v)
            coll.set_cmap(cmap)
            coll.set_norm(nrm)
        ax.add_collection(coll)
        if kind != "marker" and colorbar:
            fig.colorbar(coll, ax=ax, label=label, shrink=0.9, pad=0.02)
    if name == "pressure" and sigma1 and soil.any():
        order = np.argsort(snap["gid"][soil], kind="stable")[::3]
        xy = pos[soil][order, :2]
        e = snap["sigma1"][soil][order]
        ax.quiver(xy[:, 0], xy[:, 1], e[:, 0], e[:, 1], pivot="middle",
                  angles="xy", scale_units="xy", scale=1.0 / (2.5 * spacing),
                  headwidth=0, headlength=0, headaxislength=0, width=0.0015,
                  color="k")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    if title:
        a = snap["attrs"]
        ax.set_title(f"{label if kind == 'marker' else name} - shortening "
                     f"{1e3 * a.get('shortening', 0.0):.2f} mm, t = {a.get('time', 0.0):.4g} s, "
                     f"step {a.get('step', 0)}", fontsize=10)
    return coll


def draw_field(snap, name, spacing, args, path):
    pos = snap["position"]
    lo, hi = limits(pos, spacing) if len(pos) else (np.zeros(2), np.ones(2))
    fig = new_figure(lo, hi)
    ax = fig.add_subplot(111)
    draw_axis(fig, ax, snap, name, spacing, args.palette, args.sigma1, lo, hi)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.tight_layout()
    fig.savefig(path, dpi=args.dpi, bbox_inches="tight")
    plt.close(fig)


def draw_series(run_dir, path, dpi):
    s = sr.load_series(run_dir)
    push = s[s["stage"] == 1] if len(s) else s
    if len(push):
        rows, x, xlabel = push, push["shortening"] * 1e3, "shortening (mm)"
    else:
        rows, x, xlabel = s, s["step"] if len(s) else np.zeros(0), "step (geostatic stage)"
    panels = [("kinetic", "kinetic energy (J/m)", True),
              ("w_internal", r"$\dot W_i$ (W/m)", False),
              ("w_gravity", r"$\dot W_g$ (W/m)", False),
              ("v_rms", r"$v_{rms}$ (m/s)", True)]
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 9), sharex=True)
    for ax, (col, label, logy) in zip(axes, panels):
        y = rows[col] if len(rows) else np.zeros(0)
        ax.plot(x, y, lw=1.0)
        if logy and len(y) and np.all(y > 0):
            ax.set_yscale("log")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel(xlabel)
    axes[0].set_title(f"{os.path.basename(os.path.abspath(run_dir))}: time series", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--shortening", type=float, nargs="+", metavar="M",
                    help="shortenings (m); the nearest snapshot of each is drawn")
    ap.add_argument("--all", action="store_true", help="draw every snapshot")
    ap.add_argument("--fields", default=DEFAULT_FIELDS,
                    help=f"comma-separated (default {DEFAULT_FIELDS}); also vx and "
                         "any scalar dataset name, e.g. density, plastic_rate")
    ap.add_argument("--sigma1", action="store_true",
                    help="sigma1 directions (every 3rd particle) on the pressure plot")
    ap.add_argument("--palette", type=int, choices=(2, 4), default=2,
                    help="colours of the repeating marker palette")
    ap.add_argument("--out", help="output directory (default RUN_DIR/figures)")
    ap.add_argument("--dpi", type=int, default=150)
    ap.add_argument("--no-series", action="store_true", help="skip series.png")
    args = ap.parse_args(argv)

    if not os.path.isdir(args.run_dir):
        print(f"plot_run.py: {args.run_dir}: not a directory", file=sys.stderr)
        return 2
    out = args.out or os.path.join(args.run_dir, "figures")
    os.makedirs(out, exist_ok=True)
    fields = [f.strip() for f in args.fields.split(",") if f.strip()]

    snaps = sr.list_snapshots(args.run_dir)
    chosen = []
    if args.all:
        chosen = list(snaps)
    elif args.shortening:
        for s in args.shortening:
            if not snaps:
                break
            n = sr.nearest_snapshot(snaps, s)
            print(f"shortening {s:g} m -> {os.path.basename(n.path)} "
                  f"(shortening {n.shortening:g} m)")
            if n not in chosen:
                chosen.append(n)
    elif snaps:
        chosen = [snaps[-1]]
    if not snaps and not args.no_series:
        print(f"plot_run.py: no snapshots in {args.run_dir}", file=sys.stderr)

    status = 0
    for sn in chosen:
        snap = sr.load_snapshot(sn.path)
        spacing = particle_spacing(snap)
        base = os.path.splitext(os.path.basename(sn.path))[0]
        for f in fields:
            path = os.path.join(out, f"{f}_{base}.png")
            try:
                draw_field(snap, f, spacing, args, path)
            except KeyError:
                print(f"plot_run.py: unknown field {f!r}", file=sys.stderr)
                status = 2
                continue
            print(path)
    if not args.no_series and os.path.exists(os.path.join(args.run_dir, "series.csv")):
        path = os.path.join(out, "series.png")
        draw_series(args.run_dir, path, args.dpi)
        print(path)
    return status


if __name__ == "__main__":
    sys.exit(main())
