"""Figures of parameter studies over several sandsph runs (paper Figs. 1,
7-9, 12, 13, 15-20, Tables 2-3): slope against shortening with the critical
taper, thrust dips, the basal friction calibration, taper against basal
dip, particle-field panels and the slope table (docs/analysis.md,
"Figures"). A run without summary.json / analysis.csv is analysed first.
The command line front end is tools/plot_studies.py; a caller without a
display selects matplotlib's Agg backend first (the tools do).

    import sandsph.plots.studies as ps
    runs = ps.load(["runs/a", "runs/b"])
    ps.plot_slope(runs, ["a", "b"], "slope.png", 150)
"""
import os

import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np

from .. import critical_taper as ct
from .. import paper as pp
from .. import read as sr
from ..analysis.analyze_run import load_results
from ..analysis.effective_indenter import effective_indenter_between
from ..analysis.results import read_csv
from ..analysis.scene import load_config, scene_info
from . import fields as pf

COLOURS = plt.rcParams["axes.prop_cycle"].by_key()["color"]


def _val(v):
    return float("nan") if v is None else float(v)


def _col(rows, name):
    return np.array([_val(r.get(name)) if not isinstance(r.get(name), str) else np.nan
                     for r in rows], dtype=float)


def load(run_dirs):
    out = []
    for d in run_dirs:
        s, rows, th = load_results(d)
        out.append((d, s, rows, th))
    return out


def labels_for(runs, labels):
    if labels:
        names = [x.strip() for x in labels.split(",")]
        if len(names) != len(runs):
            raise SystemExit("plot_studies.py: --labels needs %d names" % len(runs))
        return names
    return [s.get("name") or os.path.basename(os.path.abspath(d)) for d, s, _, _ in runs]


def _save(fig, path, dpi):
    fig.tight_layout()
    fig.savefig(path, dpi=dpi, bbox_inches="tight")   # the legends outside the axes too
    plt.close(fig)
    print(path)
    return path


def _legend_outside(ax, fontsize=8, ncol=1):
    """A legend right of the axes (it never hides a curve)."""
    h, lab = ax.get_legend_handles_labels()
    if h:
        ax.legend(h, lab, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=fontsize,
                  ncol=ncol, frameon=False, borderaxespad=0.0)


def _legend_below(ax, fontsize=8):
    """A legend under the axes in two columns (it never hides a curve)."""
    h, lab = ax.get_legend_handles_labels()
    if h:
        ax.legend(h, lab, loc="upper center", bbox_to_anchor=(0.5, -0.13), fontsize=fontsize,
                  ncol=2 if len(h) > 2 else 1, frameon=False)


def paper_phi_bs(runs):
    """[(phi_b, what)]: the basal frictions of the benchmarks the paper
    compares these runs with (Fig. 7: Buiter et al. 2006 and Schreurs et
    al. 2006, phi_b = 19 for the shortening benchmark; Fig. 12: Buiter et
    al. 2016, phi_b = 14 for the S-point)."""
    out = []
    names = [str(s.get("name") or "") for _, s, _, _ in runs]
    if any(n.startswith("shortening") for n in names):
        out.append((pp.BUITER_2006_PHI_B, "the benchmark of paper Fig. 7"))
    if any(n in ("spoint_quick", "spoint_paper") for n in names):
        out.append((pp.BUITER_2016_PHI_B, "the benchmark of paper Fig. 12"))
    return out


def plot_slope(runs, labels, out, dpi, phi_bs=None, phi=None):
    """Slope vs shortening (Figs. 4d, 7, 12, 15) with the critical taper
    (alpha_min, alpha_max) for the runs' basal friction (or --phi-b) and
    for the benchmarks the paper compares with, the angle of repose, and
    the paper's own numbers where it gives them: Tables 2-3 (alpha_p and
    alpha_r after 30 cm, backstops and the double-length S-point) and the
    stable wedge's 20 deg."""
    fig, ax = plt.subplots(figsize=(10, 5.5))
    betas, phis, pbs = set(), set(), set()
    xmax = 0.0
    for i, ((d, s, rows, _), lab) in enumerate(zip(runs, labels)):
        c = COLOURS[i % len(COLOURS)]
        push = [r for r in rows if r.get("stage", 1) == 1] or rows
        x = 100 * _col(push, "shortening")
        if len(x) and np.isfinite(x).any():
            xmax = max(xmax, float(np.nanmax(x)))
        if s.get("mode") == "double":
            ax.plot(x, _col(push, "alpha_p"), "-o", ms=3, color=c, label=lab + r": prowedge $\alpha_p$")
            ax.plot(x, _col(push, "alpha_r"), "--s", ms=3, color=c, label=lab + r": retrowedge $\alpha_r$")
        else:
            ax.plot(x, _col(push, "alpha"), "-o", ms=3, color=c, label=lab + r": slope $\alpha$")
        t = pp.table_slopes(s.get("name"))
        if t is not None:
            ax.plot([100 * pp.TABLE_SHORTENING], [t[0]], "D", ms=8, color=c, mec="k",
                    label=r"%s: $\alpha_p$ = %.1f°" % (pp.table_label(s.get("name")), t[0]))
            ax.plot([100 * pp.TABLE_SHORTENING], [t[1]], "D", ms=8, mfc="none", mec=c, mew=1.5,
                    label=r"%s: $\alpha_r$ = %.1f°" % (pp.table_label(s.get("name")), t[1]))
            xmax = max(xmax, 100 * pp.TABLE_SHORTENING)
        if str(s.get("name") or "").startswith("stable_wedge"):
            ax.axhline(pp.STABLE_WEDGE_ALPHA, color=c, ls="-.", lw=1,
                       label="paper §4.1: a stable wedge keeps its %g°" % pp.STABLE_WEDGE_ALPHA)
        betas.add(round(_val(s.get("tilt", 0.0)), 6))
        phis.add(_val(s.get("phi", 32.0)))
        pbs.add(round(_val(s.get("phi_b", 25.3)), 6))
    ph = phi if phi is not None else sorted(phis)[0]
    lines = [(pb, "") for pb in sorted(phi_bs if phi_bs else pbs)]
    lines += [(pb, what) for pb, what in paper_phi_bs(runs) if round(pb, 3) not in
              [round(q, 3) for q, _ in lines]]
    for k, (pb, what) in enumerate(lines):
        for b in sorted(betas):
            try:
                amin, amax = ct.critical_taper(ph, min(pb, ph), b)
            except ValueError:
                continue
            tag = r"$\phi_b$ = %g°" % pb + (r", $\beta$ = %g°" % b if len(betas) > 1 else "")
            col = "k" if not what else "0.55"
            ls = (0, (6, 2)) if k == 0 else (0, (2, 1 + k))
            ax.axhline(amin, color=col, ls=ls, lw=1.2 if not what else 1.0,
                       label=r"critical taper (%s%s): $\alpha_{min}$ %.2f°, $\alpha_{max}$ %.2f°"
                       % (tag, "; " + what if what else "", amin, amax))
            ax.axhline(amax, color=col, ls=ls, lw=1.2 if not what else 1.0)
    ax.axhline(ph, color="tab:red", ls=":", lw=1.2, label="angle of repose %g°" % ph)
    ax.set_xlabel("shortening (cm)")
    ax.set_ylabel("topographic slope (deg, from the horizontal)")
    if xmax > 0:
        ax.set_xlim(0, xmax * 1.04)
    ax.grid(True, alpha=0.3)
    _legend_below(ax)
    return _save(fig, out, dpi)


def plot_thrusts(runs, labels, out, dpi):
    """Thrust dips and shortening per thrust (Figs. 8, 13)."""
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.5))
    s0 = runs[0][1]
    phi, psi = _val(s0.get("phi", 32.0)), _val(s0.get("psi", 0.0))
    psib = _val((s0.get("critical_taper") or {}).get("psi_b", ct.psi_b(phi, 0.79 * phi)))
    th = ct.thrust_angles(phi, psi)
    styles = {"roscoe": "-", "arthur": "--", "coulomb": ":"}
    for ax, verg, sgn in ((axes[0], "forward", -1), (axes[1], "backward", +1)):
        nmax = 1
        for i, ((d, s, rows, thr), lab) in enumerate(zip(runs, labels)):
            t = [r for r in thr if r.get("vergence") == verg]
            if not t:
                continue
            order = np.array([r["order"] for r in t])
            ax.plot(order, [r["dip_top"] for r in t], "o-", color=COLOURS[i % len(COLOURS)],
                    label=lab)
            nmax = max(nmax, int(order.max()))
        for k, v in th.items():
            ax.axhline(v, color="k", ls=styles[k], lw=1,
                       label=r"%s %.1f ($\sigma_1$ // base)" % (k.capitalize(), v))
            ax.axhline(v + sgn * psib, color="tab:blue", ls=styles[k], lw=1,
                       label=r"%s %.1f (%s$\Psi_b$)" % (k.capitalize(), v + sgn * psib,
                                                        "-" if sgn < 0 else "+"))
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
        ax.set_xlabel("%s thrust, in order of reaching the surface" % verg)
        ax.set_ylabel("dip near the surface, from the base (deg)")
        ax.set_xlim(0.5, nmax + 0.5)
        ax.grid(True, alpha=0.3)
        ax.set_title("%s thrusts: dip against the paper's predictions (%s)"
                     % (verg.capitalize(), r"$\Psi_b$ = %.2f°" % psib), fontsize=9)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2,
                  frameon=False)
    ax = axes[2]
    for i, ((d, s, rows, thr), lab) in enumerate(zip(runs, labels)):
        for verg, mk in (("forward", "o-"), ("backward", "s--")):
            t = [r for r in thr if r.get("vergence") == verg]
            if t:
                ax.plot([r["order"] for r in t], [100 * r["shortening"] for r in t], mk,
                        color=COLOURS[i % len(COLOURS)], label="%s %s" % (lab, verg))
    ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax.set_xlabel("thrust (order)")
    ax.set_ylabel("shortening when it reached the surface (cm)")
    ax.grid(True, alpha=0.3)
    ax.set_title("When each thrust reached the surface", fontsize=9)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, frameon=False)
    return _save(fig, out, dpi)


def calibration_fit(runs, include_static=False):
    """{alpha: (k, phis, phibs, static flags)} and the overall k of
    phi_b = k phi through the origin (least squares: k = sum(phi phi_b) /
    sum(phi^2)) over the fixed-slope runs that slide (all with
    include_static); tilting-table runs have their own k only."""
    groups = {}
    for d, s, rows, _ in runs:
        # fixed slopes group by alpha; tilting-table runs form their own group
        a = s.get("calibration") or round(_val(s.get("alpha", s.get("tilt"))), 6)
        g = groups.setdefault(a, ([], [], []))
        g[0].append(_val(s.get("phi")))
        g[1].append(_val(s.get("phi_b")))
        g[2].append(not s.get("sliding", True))
    res, allp, allb = {}, [], []
    for a, (p, b, st) in sorted(groups.items(), key=lambda kv: str(kv[0])):
        p, b, st = np.array(p), np.array(b), np.array(st, bool)
        use = np.isfinite(p) & np.isfinite(b) & (include_static | ~st)
        k = float((p[use] * b[use]).sum() / (p[use] ** 2).sum()) if use.any() else float("nan")
        res[a] = (k, p, b, st)
        if not isinstance(a, str):  # the paper's fit: its fixed slopes together
            allp.extend(p[use])
            allb.extend(b[use])
    allp, allb = np.array(allp), np.array(allb)
    kall = float((allp * allb).sum() / (allp ** 2).sum()) if len(allp) else float("nan")
    return res, kall


def steady_shear_phi_b(phi_deg):
    """Basal friction (deg) of a layer in steady simple shear along the
    base for the plane-strain Drucker-Prager match with psi = 0: sigma_zz
    goes to the in-plane mean, ||s|| = sqrt(2) tau, so tan(phi_b) =
    alpha_phi / sqrt(2) = sqrt(3) tan(phi) / sqrt(3 + 4 tan^2 phi)
    (src/constitutive/drucker_prager.c, tests/unit/test_drucker_prager.c)."""
    t = np.tan(np.radians(phi_deg))
    return np.degrees(np.arctan(np.sqrt(3.0) * t / np.sqrt(3.0 + 4.0 * t * t)))


def plot_calibration(runs, labels, out, dpi, include_static=False):
    """phi_b vs phi through the origin (Fig. 1)."""
    res, kall = calibration_fit(runs, include_static)
    fig, ax = plt.subplots(figsize=(6, 5))
    pmax = 1.0
    for i, (a, (k, p, b, st)) in enumerate(res.items()):
        c = COLOURS[i % len(COLOURS)]
        name = a if isinstance(a, str) else r"$\alpha$ = %g" % a
        ax.plot(p[~st], b[~st], "o", color=c, label=name)
        if st.any():
            ax.plot(p[st], b[st], "o", mfc="none", color=c,
                    label=name + ", no sliding (lower bound)")
        if np.isfinite(p).any():
            pmax = max(pmax, float(np.nanmax(p)))
        if np.isfinite(k):
            xx = np.array([0, pmax * 1.1])
            ax.plot(xx, k * xx, "-", color=c, lw=1, label=r"$\phi_b$ = %.3f $\phi$ (%s)" % (k, name))
        for pp, bb in zip(p, b):
            print("calibration: %s: phi = %g: phi_b = %.2f" % (a, pp, bb))
        print("calibration: %s: phi_b = %.4f phi (%d runs)" % (a, k, len(p)))
    xx = np.array([0, pmax * 1.1])
    if np.isfinite(kall):
        ax.plot(xx, kall * xx, "k--", lw=1, label=r"fixed slopes together: $\phi_b$ = %.3f $\phi$" % kall)
    ax.plot(xx, 0.79 * xx, ":", color="0.5", lw=1, label=r"paper: $\phi_b$ = 0.79 $\phi$")
    ff = np.linspace(0.0, min(pmax * 1.1, 89.0), 100)
    ax.plot(ff, steady_shear_phi_b(ff), "-.", color="0.3", lw=1,
            label=r"DP plane-strain match, $\psi$ = 0, steady simple shear")
    print("calibration: fixed slopes together: phi_b = %.4f phi" % kall)
    ax.set_xlim(0, pmax * 1.1)
    ax.set_ylim(0, pmax * 1.1)
    ax.set_xlabel(r"internal friction angle $\phi$ (deg)")
    ax.set_ylabel(r"basal friction angle $\phi_b$ (deg)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    return _save(fig, out, dpi), kall


def taper_points(runs, shortening=None):
    """[(beta, taper, phi_b, phi, label)] from each run's row nearest to
    `shortening` (default: the last row)."""
    pts = []
    for d, s, rows, _ in runs:
        push = [r for r in rows if r.get("stage", 1) == 1] or rows
        if not push:
            continue
        if shortening is None:
            r = push[-1]
        else:
            r = min(push, key=lambda q: abs(_val(q.get("shortening")) - shortening))
        tap = _val(r.get("taper")) if s.get("mode") != "double" else _val(r.get("taper_p"))
        pts.append((_val(s.get("tilt", 0.0)), tap, _val(s.get("phi_b")), _val(s.get("phi", 32.0)),
                    s.get("name")))
    return pts


def plot_taper(runs, labels, out, dpi, phi_bs=None, shortening=None):
    """Taper alpha + beta vs beta with both critical taper curves (Fig. 9)."""
    pts = taper_points(runs, shortening)
    fig, ax = plt.subplots(figsize=(9, 5))
    groups = {}
    for (b, tap, pb, ph, name), lab in zip(pts, labels):
        groups.setdefault(round(pb, 3), []).append((b, tap, ph))
        print("taper: %s: beta = %g, taper = %.2f deg (phi_b %.3g)" % (lab, b, tap, pb))
    pbs = sorted(phi_bs) if phi_bs else sorted(groups)
    phi = pts[0][3] if pts else 32.0
    bb = np.linspace(-10, 30, 161)
    for i, pb in enumerate(pbs):
        c = COLOURS[i % len(COLOURS)]
        amin, amax = ct.taper_curves(phi, min(pb, phi), bb)
        ax.plot(bb, amin + bb, "-", color=c, lw=1, label=r"minimum critical taper, $\phi_b$ = %g" % pb)
        ax.plot(bb, amax + bb, "--", color=c, lw=1, label=r"maximum critical taper, $\phi_b$ = %g" % pb)
        g = groups.get(round(pb, 3), [])
        if g:
            g = sorted(g)
            ax.plot([q[0] for q in g], [q[1] for q in g], "o", color=c, ms=6,
                    label=r"measured, $\phi_b$ = %g" % pb)
    for pb, g in groups.items():
        if pb not in [round(p, 3) for p in pbs]:
            ax.plot([q[0] for q in g], [q[1] for q in g], "x", color="k",
                    label=r"measured, $\phi_b$ = %g" % pb)
    ax.set_xlabel(r"basal dip $\beta$ (deg)")
    ax.set_ylabel(r"taper $\alpha + \beta$ (deg)")
    ax.grid(True, alpha=0.3)
    _legend_outside(ax)
    return _save(fig, out, dpi)


def _effective_indenters(run_dir, snaps, row):
    """{snapshot path: effective indenter since the snapshot before} for
    the snapshots of a panel row (empty unless it is an indenter scene)."""
    info = scene_info(load_config(run_dir, row[0]))
    if info.get("indenter_top") is None:
        return {}
    first = sr.load_snapshot(snaps[0].path)
    base_top = float(first["position"][first["kind"] == 0, 1].min() - 0.5 * info["spacing"])
    paths = [sn.path for sn in snaps]
    out = {}
    for snap in row:
        k = paths.index(snap["path"])
        if k > 0 and snap["path"] not in out:
            out[snap["path"]] = effective_indenter_between(
                info, sr.load_snapshot(paths[k - 1]), snap, base_top)
    return out


def _measured_slopes(run_dir, shortening):
    """'alpha_p 21.3°, alpha_r 30.1°' (or 'alpha 14.2°') from the run's
    analysis.csv at the row nearest `shortening`, or '' (not analysed)."""
    ap = os.path.join(run_dir, "analysis.csv")
    if not os.path.exists(ap):
        return ""
    try:
        rows = [r for r in read_csv(ap) if r.get("stage", 1) == 1]
    except (OSError, ValueError):
        return ""
    if not rows:
        return ""
    r = min(rows, key=lambda q: abs(_val(q.get("shortening")) - shortening))
    if abs(_val(r.get("shortening")) - shortening) > 0.006:
        return ""
    if np.isfinite(_val(r.get("alpha_p"))):
        return r"$\alpha_p$ %.1f°, $\alpha_r$ %.1f°" % (_val(r.get("alpha_p")), _val(r.get("alpha_r")))
    if np.isfinite(_val(r.get("alpha"))):
        return r"$\alpha$ %.1f°" % _val(r.get("alpha"))
    return ""


def plot_panels(run_dirs, labels, out, dpi, shortenings, fields, palette=2, xlim=None,
                clip=97.0, ei=False):
    """A grid of particle fields: one row per run, one column per (field,
    shortening); the paper's Figs. 16-20. All panels share one view (the
    soil's, or xlim in m) in cm, with axis labels on the outer panels; one
    colour scale per field for all its panels, topped at the `clip`
    percentile of their soil away from the walls. Each panel's title: the
    run, the field in words, the shortening, the slopes measured there
    (when the run has analysis.csv) and the paper's Table 2-3 slopes at
    30 cm."""
    shortenings = shortenings or [None]
    cols = [(f, sh) for sh in shortenings for f in fields]
    picked, eis = [], []
    for d in run_dirs:
        snaps = sr.list_snapshots(d)
        if not snaps:
            raise SystemExit("plot_studies.py: %s: no snapshots" % d)
        row, loaded = [], {}
        for f, sh in cols:  # several fields share one snapshot: read it once
            sn = snaps[-1] if sh is None else sr.nearest_snapshot(snaps, sh)
            if sn.path not in loaded:
                loaded[sn.path] = sr.load_snapshot(sn.path)
            row.append(loaded[sn.path])
        picked.append(row)
        if ei:
            eis.append(_effective_indenters(d, snaps, row))
    spacing = pf.particle_spacing(picked[0][0])
    lo, hi = pf.view_limits([snap for row in picked for snap in row], spacing, margin=2.0)
    if xlim:
        lo[0], hi[0] = xlim
    w = 4.8 * len(cols)
    aspect = (hi[1] - lo[1]) / (hi[0] - lo[0])
    # a row: the panel (equal aspect, about 0.9 of its column wide) and two
    # title lines above it
    row_h = (w / len(cols)) * 0.9 * aspect + 0.6
    h = len(run_dirs) * row_h + 0.5
    # one colour scale per field, shared by all its panels (so that runs and
    # shortenings compare), its top at the `clip` percentile of them all
    # away from the walls
    norms, cbar_label = {}, {}
    for f in fields:
        vals, kind = [], None
        for row in picked:
            for (g, _), snap in zip(cols, row):
                if g == f:
                    _, cbar_label[f], kind = pf.field_values(snap, f)
                    vals.append(pf.scale_values(snap, f, spacing))
        if kind not in ("marker", "category"):
            norms[f] = pf.field_norm(vals, kind, clip)
    nr = len(run_dirs)
    if norms:  # a thin row of colour bars under the panels
        h += 0.9
        fig, grid = plt.subplots(nr + 1, len(cols), figsize=(w, max(h, 2.5)), squeeze=False,
                                 gridspec_kw=dict(height_ratios=[row_h] * nr + [0.15]))
        axes, caxes = grid[:nr], grid[nr]
    else:
        fig, axes = plt.subplots(nr, len(cols), figsize=(w, max(h, 2.5)), squeeze=False)
        caxes = None
    last = {}
    for i, row in enumerate(picked):
        for j, snap in enumerate(row):
            ax = axes[i][j]
            f, _ = cols[j]
            last[j] = pf.draw_axis(fig, ax, snap, f, pf.particle_spacing(snap), palette, lo=lo,
                                   hi=hi, colorbar=False, title=False, norm=norms.get(f),
                                   labels=False)
            sh = snap["attrs"].get("shortening", 0.0)
            title = "%s: %s, %.1f cm" % (labels[i], pf.title_of(f), 100 * sh)
            e = eis[i].get(snap["path"]) if ei else None
            if e is not None and len(e["front_x"]):
                # the paper's Fig. 18: the effective indenter's front as black dots
                ax.plot(pf.CM * np.asarray(e["front_x"]), pf.CM * np.asarray(e["front_y"]), "o",
                        ms=2.0, mfc="k", mec="none")
                title += ", E.I. %.0f°" % e["angle"]
            meas = _measured_slopes(run_dirs[i], sh) if j % len(fields) == 0 else ""
            name = (snap.get("config") or {}).get("run", {}).get("name")
            t = pp.table_slopes(name)
            if meas:
                title += "\n" + meas
                if t is not None and abs(sh - pp.TABLE_SHORTENING) < 0.006:
                    title += r" (paper Table %d: %.1f°, %.1f°)" % (pp.table_key(name)[0], t[0], t[1])
            ax.set_title(title, fontsize=8)
            ax.tick_params(labelsize=7)
            if j == 0:
                ax.set_ylabel("y (cm)", fontsize=8)
            if i == nr - 1:
                ax.set_xlabel("x (cm)", fontsize=8)
    for j, (f, _) in enumerate(cols):
        if caxes is None:
            break
        if f in norms and last.get(j) is not None:
            cb = fig.colorbar(last[j], cax=caxes[j], orientation="horizontal", extend="both"
                              if pf.FIELDS.get(f, pf.FIELDS["density"]).kind == "diverging" else "max")
            cb.set_label(cbar_label[f], fontsize=8)
            cb.ax.tick_params(labelsize=7)
        else:
            caxes[j].set_axis_off()
    return _save(fig, out, dpi)


def slope_table(runs, labels, shortening=None, window=0.02):
    """Markdown table of the slopes at a shortening (default: each run's
    last), as the mean and standard deviation over the snapshots within
    `window` (m) below it (one snapshot is noisy: a retro flank is a few
    surface bins long at the quick spacing). Returns the rows."""
    out = []
    print("| run | shortening (cm) | n | alpha or alpha_p (deg) | alpha_r (deg) | height (cm) |")
    print("|---|---|---|---|---|---|")
    for (d, s, rows, _), name in zip(runs, labels):
        sh = _col(rows, "shortening")
        if not len(sh):
            continue
        end = float(np.nanmax(sh)) if shortening is None else shortening
        sel = (sh <= end + 1e-4) & (sh >= end - window - 1e-4)
        double = s.get("mode") == "double"
        a = _col(rows, "alpha_p" if double else "alpha")[sel]
        ar = _col(rows, "alpha_r")[sel] if double else np.array([np.nan])
        h = _col(rows, "height")[sel]

        def ms(v):
            v = v[np.isfinite(v)]
            return (float(v.mean()), float(v.std())) if len(v) else (np.nan, np.nan)
        r = dict(name=name, shortening=end, n=int(sel.sum()), alpha=ms(a), alpha_r=ms(ar),
                 height=ms(h))
        out.append(r)
        fmt = lambda m: "%.1f ± %.1f" % m if np.isfinite(m[0]) else "–"  # noqa: E731
        print("| %s | %.1f | %d | %s | %s | %.1f |" % (name, 100 * end, r["n"], fmt(r["alpha"]),
                                                     fmt(r["alpha_r"]), 100 * r["height"][0]))
    return out
