"""The analysis of an extension run (mode 'extension': the pusher moves
away from the sand; docs/analysis.md, "Extension"): per snapshot the
normal faults that reach the surface (plastic_rate bands, labelled by dip
direction against the receding wall) and the surface drop; at the end the
fault pattern of the accumulated plastic strain with each fault's dip,
near-surface dip and throw, and the grabens between conjugate faults,
against the Coulomb, Roscoe and Arthur dips. Called by
analyze_run.analyze; writes analysis.csv, thrusts.csv (the faults in the
order they reached the surface) and summary.json."""
import os

import numpy as np

from .. import read as sr
from .normal_faults import dip_direction, extension_dips, grabens, throw
from .results import EXTENSION_COLUMNS, THRUST_COLUMNS, write_csv, write_summary
from .scene import pusher_face
from .surface import envelope
from .thrusts import ThrustTracker, detect_bands

NAN = float("nan")
CONVENTION = ("dips from the base; sigma_1 vertical: Coulomb 45 + phi/2, Roscoe 45 + psi/2, "
              "Arthur 45 + (phi + psi)/4 (the band at 45 - phi/2 etc. from sigma_1)")


def _sand(s, info, d):
    """(x, y, plastic_rate, plastic_strain, gid, wall face) of the soil on
    the sand side of the pusher's face in a snapshot."""
    soil = s["kind"] == 0
    x, y = s["position"][soil, 0], s["position"][soil, 1]
    sh = float(s["attrs"].get("shortening", 0.0))
    wx = pusher_face(info, sh)
    inside = (x < wx) if info["wall_side"] > 0 else (x > wx)
    return (x[inside], y[inside], np.asarray(s["plastic_rate"][soil][inside], float),
            np.asarray(s["plastic_strain"][soil][inside], float), s["gid"][soil][inside], wx)


def _bands(x, y, act, d, base_top, surf, bopt):
    # the rows on the base slide or are dragged by the sheet: their rates
    # are not a fault's (docs/analysis.md, "Thrusts")
    act = np.where(y < base_top + 2.0 * d, 0.0, act)
    return detect_bands(x, y, act, d, surface=surf, **bopt)


def analyze_extension(run_dir, snaps, first, info, summary, d, ref, field="rate",
                      band_options=None, quiet=False):
    """The extension analysis (module docstring); returns the summary."""
    bopt = dict(band_options or {})
    side = info["wall_side"]
    phi, psi = summary["phi"], summary["psi"]
    rho0 = np.array(info["density"] or [1560.0])
    tracker = ThrustTracker(d)
    rows, volume0, prev = [], None, None
    s = first
    for k, sn in enumerate(snaps):
        s = first if k == 0 else sr.load_snapshot(sn.path)
        sh = float(s["attrs"].get("shortening", 0.0))
        stage = int(s["attrs"].get("stage", 1))
        soil = s["kind"] == 0
        mi = np.clip(s["material"][soil].astype(int), 0, len(rho0) - 1)
        volume = float((rho0[mi] / s["density"][soil]).sum()) * d * d
        volume0 = volume if volume0 is None else volume0
        x, y, rate, eps, gid, wx = _sand(s, info, d)
        row = dict(snapshot=os.path.basename(sn.path), time=float(s["attrs"].get("time", NAN)),
                   shortening=sh, extension=sh, stage=stage, wall_x=wx,
                   volume_change=volume / volume0 - 1.0)
        if len(x) > 10:
            surf = envelope(x, y, d)
            row["surface_drop"] = float(ref.y_ref - surf[1].min()) if len(surf[1]) else NAN
            if field == "increment" and prev is not None:
                act = eps - np.array([prev.get(g, e) for g, e in zip(gid.tolist(), eps.tolist())])
            else:
                act = rate
            nt = na = 0
            if stage == 1 and sh >= 0.5 * d:
                bands = _bands(x, y, act, d, ref.base_top, surf, bopt)
                for b in bands:
                    if b["reaches_surface"]:
                        lab = dip_direction(b, side)
                        nt += lab == "towards"
                        na += lab == "away"
                tracker.update(sh, bands)
            row.update(n_faults_towards=nt, n_faults_away=na)
            prev = dict(zip(gid.tolist(), eps.tolist()))
        rows.append(row)
    write_csv(os.path.join(run_dir, "analysis.csv"), EXTENSION_COLUMNS, rows)
    # the tracker registers forward / backward bands; written as towards / away
    order = {"towards": 0, "away": 0}
    faults_seen = []
    for th in tracker.thrusts:
        t = dict(th)
        t["vergence"] = dip_direction(th, side)
        order[t["vergence"]] += 1
        t["order"] = order[t["vergence"]]
        t["dip_top_horizontal"] = th["dip_top"]
        faults_seen.append(t)
    write_csv(os.path.join(run_dir, "thrusts.csv"), THRUST_COLUMNS, faults_seen)
    # the fault pattern at the end: bands of the accumulated plastic strain
    x, y, rate, eps, gid, wx = _sand(s, info, d)
    faults, gr = [], []
    if len(x) > 10 and int(s["attrs"].get("stage", 1)) == 1:
        surf = envelope(x, y, d)
        for b in _bands(x, y, eps, d, ref.base_top, surf, bopt):
            if not b["reaches_surface"] or dip_direction(b, side) not in ("towards", "away"):
                continue
            f = {k: b[k] for k in ("dip", "dip_top", "x_top", "y_top", "x_bottom", "y_bottom",
                                   "length", "vergence")}
            f["direction"] = dip_direction(b, side)
            f["throw"] = throw(b, surf, d)
            faults.append(f)
        faults.sort(key=lambda f: f["x_top"])
        gr = grabens(faults)
    summary.update(experiment="extension", pusher=info["pusher"], pusher_rule=info["pusher_rule"],
                   wall_x0=info["wall_x0"], wall_side=side,
                   extension=dict(faults=faults, grabens=gr, predicted_dips=extension_dips(phi, psi),
                                  convention=CONVENTION,
                                  n_seen=dict(towards=order["towards"], away=order["away"])))
    summary["final"] = rows[-1] if rows else {}
    summary["thrusts"] = [{c: t.get(c) for c in THRUST_COLUMNS} for t in faults_seen]
    write_summary(run_dir, summary)
    if not quiet:
        last = rows[-1]
        print("%s: extension, %d snapshots, last (extension %.4g m): %d normal faults at the "
              "surface (dips %s from the base), grabens %s; Coulomb / Arthur / Roscoe %s"
              % (run_dir, len(rows), last["shortening"], len(faults),
                 ", ".join("%.0f" % f["dip"] for f in faults) or "none",
                 ", ".join("%.1f cm" % (100 * g["width"]) for g in gr) or "none",
                 " / ".join("%.0f" % extension_dips(phi, psi)[k]
                            for k in ("coulomb", "arthur", "roscoe"))))
    return summary
