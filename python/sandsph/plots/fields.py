"""Figures of one snapshot's particle fields and of a run's time series,
drawn as the paper draws them (its Figs. 3, 5, 6, 10, 14, 16-20): axes in
cm, the view cropped to the sand (not the empty base behind the mobile
wall), each particle a disc whose area follows its volume m/rho (the discs
of neighbours overlap, so a field reads as continuous, without the white
gaps of lattice squares), the walls in grey, the colour layers in two
colours, field names in words with their units, and a colour scale set by
robust percentiles of the soil away from the walls (a few particles at the
foot of the mobile wall carry strains and stresses many times those of
the shear bands and would wash them out; the colour bar's arrows show
that values beyond are clipped). The command line front end is
tools/plot_run.py; a caller without a display selects matplotlib's Agg
backend first (the tools do).

    import sandsph.read as sr
    import sandsph.plots.fields as pf
    snap = sr.load_snapshot(sr.list_snapshots("runs/wedge")[-1].path)
    pf.draw_field(snap, "eps_p", pf.particle_spacing(snap), "eps_p.png")
"""
import os
from collections import namedtuple

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection
from matplotlib.colors import ListedColormap, Normalize, TwoSlopeNorm

from .. import read as sr

DEFAULT_FIELDS = "markers,eps_p,pressure,von_mises,vy,dvol,dxy"
# The colour layers: two alternating colours (light sand, dark blue) as
# the layers of the paper's figures alternate two colours; 4: for many thin
# layers.
PALETTES = {
    2: ["#e8d5a9", "#3c5a82"],
    4: ["#e8d5a9", "#3c5a82", "#d08c3c", "#8c2d2d"],
}
# A second material's layers (a weak base, microbeads) in their own two
# colours, so that it shows in the colour-layer figure; a third, fourth ...
MATERIAL_PALETTES = [None, ["#a8c69f", "#2f6b3a"], ["#d9a0c0", "#7a2e5c"],
                     ["#c0c0c0", "#404040"]]
# the material figure: one colour per material
MATERIAL_COLOURS = ["#e8d5a9", "#2f6b3a", "#8c2d2d", "#3c5a82", "#d08c3c", "#7a2e5c"]
WALL_COLOUR = "0.55"
CM = 100.0                 # the figures' length unit: cm
# percentiles of the soil away from the walls that set the colour limits
CLIP = 99.0
# soil within this many spacings of a wall particle does not set the scale
WALL_MARGIN = 3.0

# One field: how to get its values from a snapshot, its name in words with
# the unit, its kind (marker, sequential, sequential0: from 0, diverging:
# symmetric about 0) and the factor to the unit shown.
Field = namedtuple("Field", "get label kind scale")
FIELDS = {
    "markers": Field(lambda s: s["marker"], "colour layers", "marker", 1.0),
    "material": Field(lambda s: s["material"], "material", "category", 1.0),
    "eps_p": Field(lambda s: s["plastic_strain"],
                   r"accumulated plastic strain $\varepsilon^p_{acc}$ (–)", "sequential0", 1.0),
    "plastic_rate": Field(lambda s: s["plastic_rate"],
                          r"plastic strain rate $\Vert d^p \Vert$ (1/s)", "sequential0", 1.0),
    "pressure": Field(lambda s: s["pressure"],
                      r"pressure $p = \mathrm{tr}\,\sigma/3$ (Pa; < 0 in compression)",
                      "sequential", 1.0),
    "von_mises": Field(lambda s: s["von_mises"], r"von Mises stress $q = \sqrt{3 J_2}$ (Pa)",
                       "sequential0", 1.0),
    "vx": Field(lambda s: s["velocity"][:, 0], r"horizontal velocity $v_x$ (cm/s)", "diverging", CM),
    "vy": Field(lambda s: s["velocity"][:, 1], r"vertical velocity $v_y$ (cm/s)", "diverging", CM),
    "dvol": Field(lambda s: s["dvol"],
                  r"volumetric strain rate $d_{vol} = l_{xx} + l_{yy}$ (1/s)", "diverging", 1.0),
    "dxy": Field(lambda s: s["dxy"],
                 r"shear strain rate $d_{xy} = (l_{xy} + l_{yx})/2$ (1/s)", "diverging", 1.0),
    "density": Field(lambda s: s["density"], r"density $\rho$ (kg/m$^3$)", "sequential", 1.0),
}
TITLES = {"markers": "colour layers", "material": "materials", "eps_p": "plastic strain", "plastic_rate": "plastic strain rate",
          "pressure": "pressure", "von_mises": "von Mises stress", "vx": "horizontal velocity",
          "vy": "vertical velocity", "dvol": "volumetric strain rate", "dxy": "shear strain rate",
          "density": "density"}


def field_values(snap, name):
    """(values in the unit shown, label in words with the unit, kind) with
    kind 'marker', 'sequential', 'sequential0' (from 0) or 'diverging'
    (KeyError: unknown field)."""
    if name in FIELDS:
        f = FIELDS[name]
        return np.asarray(f.get(snap), float) * f.scale \
            if f.kind not in ("marker", "category") else f.get(snap), \
            f.label, f.kind
    if name in snap and isinstance(snap[name], np.ndarray) and snap[name].ndim == 1:
        return snap[name], "%s (%s)" % (name.replace("_", " "), snap["units"].get(name, "?")), \
            "sequential"
    raise KeyError(name)


def title_of(name):
    return TITLES.get(name, name.replace("_", " "))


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


def particle_volumes(snap, spacing):
    """Volume (area in 2D, m^2) of every particle, m / rho with the mass
    rho0 spacing^2 of the lattice (rho0 the material's reference density);
    walls: spacing^2."""
    vol = np.full(len(snap["kind"]), spacing * spacing)
    soil = snap["kind"] == 0
    if not soil.any() or "density" not in snap:
        return vol
    cfg = snap.get("config") or {}
    mats = [s for s in cfg if s.startswith("material.")]
    rho0 = []
    for m in mats:
        try:
            rho0.append(float(str(cfg[m].get("density", 1560)).split()[0]))
        except ValueError:
            rho0.append(1560.0)
    rho0 = np.array(rho0 or [1560.0])
    mi = np.clip(np.asarray(snap["material"][soil], int), 0, len(rho0) - 1)
    rho = np.asarray(snap["density"][soil], float)
    ok = rho > 0
    v = np.full(len(rho), spacing * spacing)
    v[ok] = spacing * spacing * rho0[mi][ok] / rho[ok]
    vol[soil] = v
    return vol


def disc_diameters(snap, spacing):
    """Disc diameters (m): sqrt(2 V), the diagonal of the particle's square,
    so that the discs of a lattice cover it without gaps."""
    return np.sqrt(2.0 * particle_volumes(snap, spacing))


def limits(pos, spacing):
    lo = pos[:, :2].min(axis=0) - spacing
    hi = pos[:, :2].max(axis=0) + spacing
    return lo, hi


def view_limits(snaps, spacing, margin=4.0):
    """(lo, hi) in m: the box of the soil of one snapshot or a list,
    `margin` spacings wider in x (the left wall and the pusher's face
    show), from the bottom of the base (y = 0) to a little above the
    highest soil. The walls beyond (the empty base behind the mobile wall,
    the walls' tops) are left out."""
    snaps = snaps if isinstance(snaps, (list, tuple)) else [snaps]
    lo, hi = np.array([np.inf, np.inf]), np.array([-np.inf, -np.inf])
    for s in snaps:
        soil = s["kind"] == 0
        p = s["position"][soil if soil.any() else slice(None), :2]
        if len(p):
            lo, hi = np.minimum(lo, p.min(axis=0)), np.maximum(hi, p.max(axis=0))
            # the pusher's face stays in view (a receding wall leaves the sand)
            face = pusher_face_of(s)
            if face is not None:
                lo[0], hi[0] = min(lo[0], face), max(hi[0], face)
    if not np.all(np.isfinite(lo)):
        return np.zeros(2), np.ones(2)
    h = hi[1] - min(lo[1], 0.0)
    lo = np.array([lo[0] - margin * spacing, min(0.0, lo[1] - margin * spacing)])
    hi = np.array([hi[0] + margin * spacing, hi[1] + max(margin * spacing, 0.08 * h)])
    return lo, hi


def _scene(snap):
    """scene_info of a snapshot's configuration (cached on the snapshot)."""
    if "_scene_info" not in snap:
        from ..analysis.scene import scene_info
        try:
            snap["_scene_info"] = scene_info(snap.get("config") or {})
        except (KeyError, ValueError, TypeError, IndexError):
            snap["_scene_info"] = None
    return snap["_scene_info"]


def pusher_face_of(snap):
    """x (m) of the pusher's face in a snapshot, or None."""
    from ..analysis.scene import pusher_face
    info = _scene(snap)
    return pusher_face(info, float(snap["attrs"].get("shortening", 0.0))) if info else None


def experiment_word(snap):
    """'extension' when the snapshot's pusher moves away from the sand,
    else 'shortening' (the word of the titles)."""
    info = _scene(snap)
    return "extension" if info and info.get("experiment") == "extension" else "shortening"


def material_names(snap):
    info = _scene(snap)
    return list(info["materials"]) if info and info["materials"] else []


def _legend(ax, colours, names):
    from matplotlib.patches import Patch
    ax.legend(handles=[Patch(facecolor=c, edgecolor="0.3", label=n) for c, n in zip(colours, names)],
              fontsize=8, loc="upper left", framealpha=0.8)


def new_figure(lo, hi, width=None, extra=1.9):
    aspect = (hi[1] - lo[1]) / max(hi[0] - lo[0], 1e-300)
    if width is None:   # a long scene (the 70-80 cm boxes) gets a wider page
        width = 10.0 if aspect > 1.0 / 6.0 else 14.0
    h = float(np.clip(width * aspect + extra, 2.6, 12.0))
    return plt.figure(figsize=(width, h))


def away_from_walls(snap, spacing, margin=WALL_MARGIN):
    """Mask of the soil particles (over the soil only) farther than about
    `margin` spacings from every wall particle (cells of margin spacings:
    a particle in a cell next to a cell with a wall particle is near)."""
    soil = snap["kind"] == 0
    pos = snap["position"][:, :2]
    ps, pw = pos[soil], pos[~soil]
    if not len(pw) or not len(ps):
        return np.ones(len(ps), bool)
    c = margin * spacing
    o = np.minimum(ps.min(axis=0), pw.min(axis=0))
    iw = np.floor((pw - o) / c).astype(int)
    isl = np.floor((ps - o) / c).astype(int)
    n = np.maximum(iw.max(axis=0), isl.max(axis=0)) + 3
    grid = np.zeros(n, bool)
    grid[iw[:, 0] + 1, iw[:, 1] + 1] = True
    near = grid.copy()
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            near[1:-1, 1:-1] |= grid[1 + dx:n[0] - 1 + dx, 1 + dy:n[1] - 1 + dy]
    far = ~near[isl[:, 0] + 1, isl[:, 1] + 1]
    # a scene with soil only near walls (a thin layer): keep them all
    return far if far.sum() >= 0.2 * len(ps) else np.ones(len(ps), bool)


def scale_values(snap, name, spacing=None):
    """The soil values of a field that set its colour scale: those away
    from the walls (away_from_walls)."""
    v, _, _ = field_values(snap, name)
    soil = snap["kind"] == 0
    v = np.asarray(v, float)[soil]
    sp = spacing or particle_spacing(snap)
    return v[away_from_walls(snap, sp)]


def field_norm(values, kind, clip=CLIP):
    """(norm, cmap) of a field kind for the soil values (one array or a
    list of arrays: a scale shared by several panels): sequential fields
    from the (100 - clip)th to the clip-th percentile (sequential0 from 0),
    diverging ones symmetric about 0 to the clip-th percentile of |v|.
    Pass the values away from the walls (scale_values): the corner at the
    foot of the mobile wall would set the scale otherwise."""
    v = np.concatenate([np.ravel(np.asarray(a, float)) for a in values]) if isinstance(values, list) \
        else np.ravel(np.asarray(values, float))
    finite = v[np.isfinite(v)]
    if kind == "diverging":
        m = float(np.percentile(np.abs(finite), clip)) if finite.size else 0.0
        m = m if m > 0 else (float(np.abs(finite).max()) if finite.size and np.abs(finite).max() > 0
                             else 1e-30)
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


def extend_of(values, norm):
    """The colour bar's arrows: which ends of `values` the norm clips."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if not v.size:
        return "neither"
    lo, hi = v.min() < norm.vmin - 1e-12 * abs(norm.vmin), v.max() > norm.vmax + 1e-12 * abs(norm.vmax)
    return {(True, True): "both", (True, False): "min", (False, True): "max"}.get((lo, hi), "neither")


def _discs(ax, xy, diam):
    """Discs of the given diameters (m) at xy (m), drawn in cm."""
    d = diam * CM
    return EllipseCollection(d, d, np.zeros(len(d)), units="xy", offsets=xy * CM,
                             offset_transform=ax.transData, edgecolors="none", antialiased=True)


def draw_axis(fig, ax, snap, name, spacing, palette=2, sigma1=False, lo=None, hi=None,
              colorbar=True, title=True, norm=None, labels=True):
    """Draws one field of a snapshot on ax in cm (particles as discs of
    their volume, walls grey); returns the collection of the soil.
    lo, hi: the view in m (default view_limits: the soil). norm:
    (Normalize, cmap) from field_norm, e.g. shared by panels; else the
    snapshot's own from the soil away from the walls."""
    values, label, kind = field_values(snap, name)
    pos = snap["position"][:, :2]
    soil = snap["kind"] == 0
    wall = ~soil
    if lo is None or hi is None:
        lo, hi = view_limits(snap, spacing)
    diam = disc_diameters(snap, spacing)
    # only what is in view (a 0.8 m backstop base is mostly out of it)
    pad = 2 * spacing
    inview = ((pos[:, 0] > lo[0] - pad) & (pos[:, 0] < hi[0] + pad)
              & (pos[:, 1] > lo[1] - pad) & (pos[:, 1] < hi[1] + pad))
    w = wall & inview
    if w.any():
        c = _discs(ax, pos[w], diam[w])
        c.set_facecolor(WALL_COLOUR)
        ax.add_collection(c)
    s = soil & inview
    v = np.asarray(values, dtype=float)[s]
    coll = None
    if s.any():
        coll = _discs(ax, pos[s], diam[s])
        if kind == "marker":
            # each material its own pair of layer colours (material 0: the
            # palette), a legend when there are several
            mat = np.asarray(snap["material"], int)[s]
            names = material_names(snap)
            used = sorted(set(mat.tolist()))
            colours = list(PALETTES[palette])
            k = len(colours)
            idx = np.mod(v, k)
            if len(used) > 1:
                for m in used[1:]:
                    pal = MATERIAL_PALETTES[1 + (m - 1) % (len(MATERIAL_PALETTES) - 1)] \
                        if m > 0 else None
                    pal = (pal * k)[:k] if pal else PALETTES[palette]
                    colours += pal
                    idx = np.where(mat == m, len(colours) - k + np.mod(v, k), idx)
            coll.set_array(idx)
            coll.set_cmap(ListedColormap(colours))
            coll.set_norm(Normalize(vmin=-0.5, vmax=len(colours) - 0.5))
            if len(used) > 1 and labels:
                _legend(ax, [colours[0]] + [colours[k * (i + 1)] for i in range(len(used) - 1)],
                        [names[m] if m < len(names) else "material %d" % m for m in used])
        elif kind == "category":
            names = material_names(snap)
            n = max(len(names), int(v.max()) + 1 if len(v) else 1)
            colours = [MATERIAL_COLOURS[i % len(MATERIAL_COLOURS)] for i in range(n)]
            coll.set_array(v)
            coll.set_cmap(ListedColormap(colours))
            coll.set_norm(Normalize(vmin=-0.5, vmax=n - 0.5))
            used = sorted(set(int(a) for a in v))
            _legend(ax, [colours[m] for m in used],
                    [names[m] if m < len(names) else "material %d" % m for m in used])
        else:
            if norm is None:
                norm = field_norm(scale_values(snap, name, spacing), kind)
            nrm, cmap = norm
            coll.set_array(v)
            coll.set_cmap(cmap)
            coll.set_norm(nrm)
        ax.add_collection(coll)
        if kind not in ("marker", "category") and colorbar:
            wide = (hi[0] - lo[0]) > 2.5 * (hi[1] - lo[1])
            cb = fig.colorbar(coll, ax=ax, extend=extend_of(v, coll.norm),
                              orientation="horizontal" if wide else "vertical",
                              fraction=0.06 if wide else 0.05, pad=0.2 if wide else 0.02,
                              aspect=50 if wide else 20)
            cb.set_label(label)
    if name == "pressure" and sigma1 and soil.any():
        # the paper's Fig. 6a: sigma_1 directions at every 3rd particle
        order = np.argsort(snap["gid"][s], kind="stable")[::3]
        xy = pos[s][order] * CM
        e = snap["sigma1"][s][order]
        ax.quiver(xy[:, 0], xy[:, 1], e[:, 0], e[:, 1], pivot="middle",
                  angles="xy", scale_units="xy", scale=1.0 / (2.5 * spacing * CM),
                  headwidth=0, headlength=0, headaxislength=0, width=0.0012,
                  color="k")
    ax.set_xlim(lo[0] * CM, hi[0] * CM)
    ax.set_ylim(lo[1] * CM, hi[1] * CM)
    ax.set_aspect("equal")
    if labels:
        ax.set_xlabel("x (cm)")
        ax.set_ylabel("y (cm)")
    if title:
        a = snap["attrs"]
        ax.set_title("%s after %.1f cm of %s (t = %.3g s)"
                     % (title_of(name).capitalize(), CM * a.get("shortening", 0.0),
                        experiment_word(snap), a.get("time", 0.0)), fontsize=10)
    return coll


def draw_field(snap, name, spacing, path, palette=2, sigma1=False, dpi=150, lo=None, hi=None):
    """One field of a snapshot as a PNG at `path` (KeyError: unknown
    field). lo, hi: the view in m (default: the soil's)."""
    if lo is None or hi is None:
        lo, hi = view_limits(snap, spacing)
    fig = new_figure(lo, hi)
    ax = fig.add_subplot(111)
    draw_axis(fig, ax, snap, name, spacing, palette, sigma1, lo, hi)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)


def draw_series(run_dir, path, dpi=150):
    """The time series of a run (series.csv) as a PNG at `path`: the
    paper's measures of Fig. 4 (kinetic energy, W_i, W_g, v_rms against
    the push velocity V)."""
    s = sr.load_series(run_dir)
    push = s[s["stage"] == 1] if len(s) else s
    if len(push):
        rows, x, xlabel = push, push["shortening"] * CM, "shortening (cm)"
    else:
        rows, x, xlabel = s, s["step"] if len(s) else np.zeros(0), "step (geostatic stage)"
    panels = [("kinetic", "kinetic energy (J/m)", True),
              ("w_internal", r"internal dissipation $\dot W_i$ (W/m)", False),
              ("w_gravity", r"gravitational work rate $\dot W_g$ (W/m)", False),
              ("v_rms", r"rms velocity $v_{rms}$ (cm/s)", True)]
    V = _push_velocity(run_dir)
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 9), sharex=True)
    for ax, (col, label, logy) in zip(axes, panels):
        y = rows[col] if len(rows) else np.zeros(0)
        if col == "v_rms":
            y = y * CM
        ax.plot(x, y, lw=1.0, label="this run")
        if col == "v_rms" and V and len(push):
            ax.axhline(V * CM, color="k", ls="--", lw=1,
                       label="push velocity V = %.3g cm/s (paper: $v_{rms}$ → V)" % (V * CM))
            ax.legend(fontsize=8)
        if col in ("w_internal", "w_gravity") and len(push):
            ax.axhline(0.0, color="0.4", lw=0.8)
        if logy and len(y) and np.all(y > 0):
            ax.set_yscale("log")
        ax.set_ylabel(label, fontsize=9)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel(xlabel)
    axes[0].set_title("%s: time series" % os.path.basename(os.path.abspath(run_dir)), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def _push_velocity(run_dir):
    """|V| of the pusher (m/s) from config.ini, or None."""
    try:
        from ..analysis.scene import load_config, scene_info
        info = scene_info(load_config(run_dir))
        for w in info["walls"]:
            if w["name"] == info["pusher"]:
                return float(np.hypot(*w["velocity"][:2]))
    except (OSError, KeyError, ValueError, TypeError):
        pass
    return None
