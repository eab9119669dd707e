"""The analysis of a run directory (docs/analysis.md): per snapshot the
wedge slopes, toes, crest, height and length, the soil volume, the thrusts
and the effective indenter, or the basal friction of an infinite-slope
run; written to analysis.csv, thrusts.csv and summary.json in the run
directory. The command line front end is tools/analyze_run.py.

    import sandsph.analysis.analyze_run as ar
    summary = ar.analyze("runs/wedge")          # writes the three files
    summary, rows, thrusts = ar.load_results("runs/wedge")

Modes (auto: from config.ini): 'slope' when [domain] periodic_x is true
(infinite slope, paper eqs. 10-12); 'extension' when the pusher moves
away from the sand (sandsph.analysis.extension: normal faults, grabens);
'double' (doubly vergent wedge: S-point, indenters) when more than one
wall moves; else 'single' (accretionary wedge against the mobile wall).
The pusher is the wall named by [analysis] pusher, else the tallest
mobile wall of any shape (scene.find_pusher); its face at a snapshot is
its initial face towards the sand plus the shortening (the wall's
travel) in the direction of its velocity.
"""
import json
import math
import os

import numpy as np

from .. import critical_taper as ct
from .. import read as sr
from .basal_friction import basal_friction, tilt_ramp_friction
from .effective_indenter import effective_indenter_between
from .results import (SLOPE_COLUMNS, THRUST_COLUMNS, WEDGE_COLUMNS, read_csv, write_csv,
                      write_summary)
from .extension import analyze_extension
from .scene import (assumed_phi_b, base_material, choose_mode, delivered_phi_b, load_config,
                    main_material, scene_info, tilt_at)
from .surface import envelope
from .thrusts import ThrustTracker, detect_bands
from .wedges import doubly_vergent, reference_level, single_wedge

NAN = float("nan")


def _tilt_ramp_summary(run_dir, info, phi, rows, summary, slide, quiet):
    """Tilting table: the static basal friction from the onset of sliding
    (basal_friction.tilt_ramp_friction)."""
    push = [r for r in rows if r["stage"] == 1]
    if not push:
        raise ValueError("%s: no push-stage snapshots" % run_dir)
    a0 = math.radians(push[0]["alpha"])
    n0 = push[0]["N"]
    alpha = [r["alpha"] for r in push]
    n_ref = [n0 * math.cos(math.radians(a)) / math.cos(a0) for a in alpha]
    phib, onset, n = tilt_ramp_friction(alpha, [r["N"] for r in push],
                                           [r["T"] for r in push], n_ref)
    summary.update(calibration="tilting table", alpha=None, tilt_rate=info["tilt_rate"],
                   phi_b=phib, alpha_onset=onset, n_used=n, slide=slide,
                   sliding=bool(np.isfinite(phib)),
                   note="phi_b = median atan(|T|/N) at the base (soil within 2 spacings) over "
                        "the snapshots from the onset of sliding (tilt more than 1 deg above "
                        "atan(|T|/N)) while N >= 0.8 of its static value N0 cos(alpha)/cos("
                        "alpha0); alpha_onset = tilt at the first of them (it lags the true "
                        "onset by the ramp rate times the time the slide takes to show)")
    write_summary(run_dir, summary)
    if not quiet:
        print("%s: tilting table, phi = %g: phi_b = %.2f deg (%d sliding snapshots, from "
              "alpha = %.2f deg), slide %.3g m" % (run_dir, phi, phib, n, onset, slide))
    return summary


def analyze(run_dir, mode="auto", field="rate", lo=0.2, hi=0.8, threshold=None, phi_b=None,
            quiet=False, band_options=None):
    """Analyses a run directory; writes analysis.csv, thrusts.csv (wedge
    modes) and summary.json; returns the summary dict."""
    snaps = sr.list_snapshots(run_dir)
    if not snaps:
        raise ValueError("%s: no snapshots" % run_dir)
    snaps = sorted(snaps, key=lambda s: (s.time, s.path))
    first = sr.load_snapshot(snaps[0].path)
    cfg = load_config(run_dir, first)
    info = scene_info(cfg)
    d = info["spacing"]
    if not np.isfinite(d) or d <= 0:
        d = 0.0025
    mode = choose_mode(info, mode)
    soil0 = first["kind"] == 0
    p0 = first["position"][soil0]
    # the base top, and the level wedge heights and toes are measured from:
    # the initial layer top, or the base itself under a wedge on a bare base
    ref = reference_level(p0[:, 0], p0[:, 1], d, info["push_direction"])
    base_top, y_ref = ref.base_top, ref.y_ref
    toe_threshold = ref.threshold if threshold is None else threshold
    mi, mname = main_material(first, info)
    info["main_material"] = mname
    info["base_material"] = base_material(first, info, base_top, d)
    phi = info["friction"].get(mname, 32.0)
    psi = info["dilation"].get(mname, 0.0)
    coh = info["cohesion"].get(mname, 10.0)
    pb, pb_rule = (phi_b, "--phi-b") if phi_b is not None else assumed_phi_b(info, phi)
    summary = dict(run_dir=os.path.abspath(run_dir), name=info["name"], mode=mode, spacing=d,
                   tilt=info["tilt"], beta=info["tilt"], base_top=base_top, y_ref=y_ref,
                   layer=ref.layer, toe_threshold=toe_threshold,
                   material=mname, phi=phi, psi=psi, cohesion=coh, n_snapshots=len(snaps),
                   field=field if mode != "slope" else None,
                   experiment=info["experiment"], pusher=info["pusher"],
                   pusher_rule=info["pusher_rule"])
    if mode == "extension":
        if info["wall_x0"] is None:
            raise ValueError("%s: mode extension needs a mobile wall (none moves)" % run_dir)
        return analyze_extension(run_dir, snaps, first, info, summary, d, ref, field,
                                 band_options, quiet)
    rows = []
    if mode == "slope":
        prev_t, prev_v, slide = None, None, 0.0
        for k, sn in enumerate(snaps):
            s = first if k == 0 else sr.load_snapshot(sn.path)
            soil = s["kind"] == 0
            pos = s["position"][soil]
            fb, N, T, nb = basal_friction(pos[:, 1], s["stress"][soil], d, base_top)
            vx = float(s["velocity"][soil, 0].mean()) if soil.any() else NAN
            t = float(s["attrs"].get("time", NAN))
            stage = int(s["attrs"].get("stage", 1))
            if stage == 1 and prev_t is not None and np.isfinite(vx):
                slide += 0.5 * (vx + prev_v) * (t - prev_t)
            if stage == 1:
                prev_t, prev_v = t, vx
            rows.append(dict(snapshot=os.path.basename(sn.path), time=t, stage=stage,
                             alpha=float(s["attrs"]["gravity_tilt"]) if "gravity_tilt" in s["attrs"]
                             else tilt_at(info, t if stage == 1 else 0.0), phi_b=fb,
                             N=N, T=T, n_base=nb, vx_mean=vx))
        write_csv(os.path.join(run_dir, "analysis.csv"), SLOPE_COLUMNS, rows)
        if info["tilt_rate"] != 0:
            return _tilt_ramp_summary(run_dir, info, phi, rows, summary, slide, quiet)
        push = [r for r in rows if r["stage"] == 1 and np.isfinite(r["N"])]
        if push:
            t_end = push[-1]["time"]
            use = [r for r in push if r["time"] >= 0.25 * t_end] or push
        else:
            use = [r for r in rows if np.isfinite(r["N"])]
        Ns = np.array([r["N"] for r in use]) if use else np.zeros(0)
        Ts = np.array([r["T"] for r in use]) if use else np.zeros(0)
        angles = np.array([r["phi_b"] for r in use if np.isfinite(r["phi_b"])])
        nbar, tbar = (float(Ns.mean()), float(Ts.mean())) if len(Ns) else (NAN, NAN)
        phib = float(np.degrees(np.arctan2(abs(tbar), nbar))) if nbar > 0 else NAN
        summary.update(alpha=info["tilt"], phi_b=phib, N_mean=nbar, T_mean=tbar,
                       phi_b_mean=float(angles.mean()) if len(angles) else NAN,
                       phi_b_std=float(angles.std()) if len(angles) else NAN, n_used=len(Ns),
                       n_detached=int((Ns <= 0).sum()), slide=slide, sliding=bool(abs(slide) > d),
                       note="phi_b = atan(|mean T| / mean N), T and N from the mean stress of the "
                            "soil within 2 spacings of the base, averaged over the push snapshots "
                            "after the first quarter of the push time (phi_b_mean, phi_b_std: the "
                            "per-snapshot angles where N > 0; n_detached: snapshots with N <= 0, "
                            "the base rows lifted off); a layer that does not slide (slide < 1 "
                            "spacing) only shows phi_b >= alpha (static equilibrium gives "
                            "T/N = tan alpha)")
        write_summary(run_dir, summary)
        if not quiet:
            print("%s: slope alpha = %g, phi = %g: phi_b = %.2f deg (per snapshot %.2f +- %.2f, "
                  "%d snapshots, %d detached), slide %.3g m%s"
                  % (run_dir, info["tilt"], phi, summary["phi_b"], summary["phi_b_mean"],
                     summary["phi_b_std"], len(Ns), summary["n_detached"], slide,
                     "" if summary["sliding"] else " (static: lower bound)"))
        return summary

    try:
        amin, amax = ct.critical_taper(phi, min(pb, phi), info["tilt"])
    except ValueError:
        amin = amax = NAN
    psib = ct.psi_b(phi, min(pb, phi))
    # the same for the material the model delivers (docs/theory.md)
    phi_eff, _ = ct.delivered_friction(phi, psi, info["dp_match"].get(mname, "plane_strain"))
    pb_eff = delivered_phi_b(info, mname)
    try:
        emin, emax = ct.critical_taper(phi_eff, min(pb_eff, phi_eff), info["tilt"])
    except ValueError:
        emin = emax = NAN
    summary.update(critical_taper_effective=dict(phi=phi_eff, phi_b=pb_eff, alpha_min=emin,
                                                 alpha_max=emax))
    summary.update(phi_b=pb, phi_b_rule=pb_rule, push_direction=info["push_direction"],
                   wall_x0=info["wall_x0"], pusher=info["pusher"],
                   critical_taper=dict(alpha_min=amin, alpha_max=amax, psi_b=psib,
                                       angle_of_repose=phi),
                   thrust_predictions=ct.thrust_dips(phi, psi, psib),
                   thrust_angles=ct.thrust_angles(phi, psi))
    tracker = ThrustTracker(d)
    rho0 = np.array(info["density"] or [1560.0])
    volume0 = None
    prev_eps = None
    prev_ei = None   # the snapshot before, for the effective indenter
    bopt = dict(band_options or {})
    for k, sn in enumerate(snaps):
        s = first if k == 0 else sr.load_snapshot(sn.path)
        soil = s["kind"] == 0
        pos = s["position"][soil]
        x, y = pos[:, 0], pos[:, 1]
        sh = float(s["attrs"].get("shortening", 0.0))
        t = float(s["attrs"].get("time", NAN))
        stage = int(s["attrs"].get("stage", 1))
        if info["wall_x0"] is not None:
            wall_x = info["wall_x0"] + info["wall_dir_x"] * sh
        else:
            wall_x = float(x.max() + d) if len(x) else NAN
        # soil volume m / rho (masses from the reference densities of the
        # particles' materials on the lattice: m = rho0 spacing^2)
        mi = np.clip(s["material"][soil].astype(int), 0, len(rho0) - 1)
        volume = float((rho0[mi] / s["density"][soil]).sum()) * d * d
        volume0 = volume if volume0 is None else volume0
        row = dict(snapshot=os.path.basename(sn.path), time=t, shortening=sh, stage=stage,
                   wall_x=wall_x, volume_change=volume / volume0 - 1.0)
        if mode == "single":
            r = single_wedge(x, y, d, y_ref, wall_x, tilt=info["tilt"], lo=lo, hi=hi,
                                threshold=toe_threshold)
            row.update(alpha=r["alpha"], taper=r["taper"], alpha_mean=r["alpha_mean"],
                       alpha_tangent=r["alpha_tangent"], toe_x=r["toe_x"],
                       toe_fit_x=r["toe_fit_x"], crest_x=r["crest_x"], crest_y=r["crest_y"],
                       height=r["height"], length=r["length"])
        else:
            xmin, xmax = (None, wall_x) if info["push_direction"] < 0 else (wall_x, None)
            r = doubly_vergent(x, y, d, y_ref, x_min=xmin, x_max=xmax, tilt=info["tilt"],
                                  lo=lo, hi=hi, threshold=toe_threshold,
                                  push_direction=info["push_direction"])
            row.update(alpha_p=r["alpha_p"], alpha_r=r["alpha_r"], taper_p=r["taper_p"],
                       taper_r=r["taper_r"], alpha_p_mean=r["alpha_p_mean"],
                       alpha_r_mean=r["alpha_r_mean"], alpha_p_tangent=r["alpha_p_tangent"],
                       alpha_r_tangent=r["alpha_r_tangent"], toe_x=r["toe_p_x"], toe_fit_x=r["toe_p_fit_x"],
                       toe_r_x=r["toe_r_x"], crest_x=r["crest_x"], crest_y=r["crest_y"],
                       height=r["height"], length=r["length"])
        # thrusts
        inside = (x < wall_x) if info["push_direction"] < 0 else (x > wall_x)
        eps = dict(zip(s["gid"][soil].tolist(), s["plastic_strain"][soil].tolist()))
        if field == "increment" and prev_eps is not None:
            act = np.array([e - prev_eps.get(g, e) for g, e in
                            zip(s["gid"][soil].tolist(), s["plastic_strain"][soil].tolist())])
        else:
            act = np.asarray(s["plastic_rate"][soil], float)
        prev_eps = eps
        nf = nbk = 0
        # no thrust can form before the wall has moved half a spacing (the
        # first steps of the ramp carry elastic transients only)
        if stage == 1 and sh >= 0.5 * d and inside.sum() > 10:
            surf = envelope(x[inside], y[inside], d)
            # the corner at the foot of the pusher and the rows sliding on
            # the base carry the largest plastic rates of a run; they are
            # not thrusts and would set the activity threshold far above
            # the bands (docs/analysis.md)
            quiet_zone = (y < base_top + 2.0 * d) | (np.abs(x - wall_x) < 3.0 * d)
            act_b = np.where(quiet_zone, 0.0, act)
            bands = detect_bands(x[inside], y[inside], act_b[inside], d, surface=surf, **bopt)
            for b in bands:
                if b["reaches_surface"]:
                    nf += b["vergence"] == "forward"
                    nbk += b["vergence"] == "backward"
            tracker.update(sh, bands)
        row.update(n_bands_forward=nf, n_bands_backward=nbk)
        if info["indenter_top"] is not None and stage == 1:
            if prev_ei is not None and sh - prev_ei["attrs"]["shortening"] >= 0.25 * d:
                e = effective_indenter_between(info, prev_ei, s, base_top)
                row.update(ei_angle=e["angle"], ei_area=e["area"])
            prev_ei = s
        rows.append(row)
    write_csv(os.path.join(run_dir, "analysis.csv"), WEDGE_COLUMNS, rows)
    thrusts = []
    for verg in ("forward", "backward"):
        for i, th in enumerate(tracker.ordered(verg)):
            t = dict(th)
            t["order"] = i + 1
            # dip from the horizontal: a forward thrust dips towards the
            # backstop, i.e. with the base when tilt > 0 and the backstop at +x
            sgn = 1.0 if (verg == "forward") == (info["push_direction"] < 0) else -1.0
            t["dip_top_horizontal"] = th["dip_top"] + sgn * info["tilt"]
            thrusts.append(t)
    write_csv(os.path.join(run_dir, "thrusts.csv"), THRUST_COLUMNS, thrusts)
    summary["final"] = rows[-1] if rows else {}
    summary["thrusts"] = [{c: t.get(c) for c in THRUST_COLUMNS} for t in thrusts]
    write_summary(run_dir, summary)
    if not quiet:
        last = rows[-1]
        if mode == "single":
            print("%s: %d snapshots, last (shortening %.4g m): alpha = %.2f deg, toe x = %.4g m, "
                  "height %.4g m; critical taper %.2f / %.2f (phi_b %.3g); %d forward, %d backward "
                  "thrusts" % (run_dir, len(rows), last["shortening"], last["alpha"],
                               last["toe_x"], last["height"], amin, amax, pb,
                               len(tracker.ordered("forward")), len(tracker.ordered("backward"))))
        else:
            print("%s: %d snapshots, last (shortening %.4g m): alpha_p = %.2f, alpha_r = %.2f deg, "
                  "height %.4g m; %d forward, %d backward thrusts"
                  % (run_dir, len(rows), last["shortening"], last["alpha_p"], last["alpha_r"],
                     last["height"], len(tracker.ordered("forward")),
                     len(tracker.ordered("backward"))))
    return summary


def load_results(run_dir, analyze_missing=True):
    """(summary dict, analysis rows, thrust rows) of a run; runs the
    analysis first when summary.json or analysis.csv is missing."""
    sp = os.path.join(run_dir, "summary.json")
    ap = os.path.join(run_dir, "analysis.csv")
    if analyze_missing and not (os.path.exists(sp) and os.path.exists(ap)):
        analyze(run_dir, quiet=True)
    with open(sp) as fh:
        summary = json.load(fh)
    rows = read_csv(ap)
    tp = os.path.join(run_dir, "thrusts.csv")
    thrusts = read_csv(tp) if os.path.exists(tp) else []
    return summary, rows, thrusts
