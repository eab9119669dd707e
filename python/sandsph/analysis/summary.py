"""The result of a run in a few numbers (docs/analysis.md, "The result
summary"): the measured slopes at the end (alpha, or alpha_p / alpha_r
for a doubly vergent wedge; mean and spread over the last 2 cm of
shortening), the taper against the critical taper, the rms velocity
against the push velocity, the thrusts and their dips, and the paper's own
numbers for the scene where it gives them (Tables 2-3, the stable wedge's
20 deg); for an infinite-slope run the basal friction against the
paper's 0.79 phi. Written into summary.json as its "result" entry and
printed as a short table. The command line front end is tools/summary.py.

    import sandsph.analysis.summary as su
    res = su.summarize("runs/wedge")     # analyses the run first if needed
    print(su.table(res))
"""
import json
import math
import os

import numpy as np

from .. import paper as pp
from .. import read as sr
from .analyze_run import analyze, load_results
from .results import clean
from .scene import load_config, scene_info

NAN = float("nan")
WINDOW = 0.02   # m of shortening at the end over which the slopes are averaged


def _f(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return NAN
    return v


def _mean_std(rows, key, end, window):
    v = np.array([_f(r.get(key)) for r in rows
                  if end - window - 1e-9 <= _f(r.get("shortening")) <= end + 1e-9], float)
    v = v[np.isfinite(v)]
    return (float(v.mean()), float(v.std()), int(len(v))) if len(v) else (NAN, NAN, 0)


def push_velocity(info):
    """|V| (m/s) of the pusher, or NaN."""
    for w in info["walls"]:
        if w["name"] == info["pusher"]:
            return float(math.hypot(*w["velocity"][:2]))
    return NAN


def vrms_ratio(run_dir, info):
    """(mean, last) of v_rms / V over the push stage after the velocity
    ramp (series.csv), or NaN without a pusher or rows."""
    V = push_velocity(info)
    path = os.path.join(run_dir, "series.csv")
    if not (V > 0) or not os.path.exists(path):
        return NAN, NAN
    s = sr.load_series(run_dir)
    ramp = 0.0
    for w in info["walls"]:
        if w["name"] == info["pusher"]:
            cfg = load_config(run_dir).get("wall." + w["name"], {})
            try:
                ramp = float(str(cfg.get("ramp_time", 0)).split()[0])
            except ValueError:
                ramp = 0.0
    push = s[(s["stage"] == 1) & (s["time"] >= ramp)] if len(s) else s
    if not len(push):
        return NAN, NAN
    return float(push["v_rms"].mean() / V), float(push["v_rms"][-1] / V)


def verdict(alpha, amin, amax):
    """Where a slope stands against the critical taper."""
    if not (np.isfinite(alpha) and np.isfinite(amin) and np.isfinite(amax)):
        return "not measured"
    if alpha < amin:
        return "below alpha_min (sub-critical)"
    if alpha > amax:
        return "above alpha_max (super-critical)"
    return "within [alpha_min, alpha_max] (stable)"


def summarize(run_dir, reanalyze=False, quiet=True, write=True):
    """The result summary of a run: analyses it first when summary.json or
    analysis.csv is missing (or reanalyze), adds the 'result' entry to
    summary.json (write) and returns it."""
    if reanalyze or not (os.path.exists(os.path.join(run_dir, "summary.json"))
                         and os.path.exists(os.path.join(run_dir, "analysis.csv"))):
        analyze(run_dir, quiet=quiet)
    s, rows, thrusts = load_results(run_dir, analyze_missing=False)
    info = scene_info(load_config(run_dir))
    name = s.get("name")
    res = dict(name=name, mode=s.get("mode"), n_snapshots=s.get("n_snapshots"))
    if s.get("mode") == "slope":
        phi = _f(s.get("phi"))
        res.update(phi=phi, alpha=_f(s.get("alpha")), phi_b=_f(s.get("phi_b")),
                   phi_b_paper=0.79 * phi, sliding=s.get("sliding"),
                   calibration=s.get("calibration"))
        _write(run_dir, s, res, write)
        return res
    push = [r for r in rows if _f(r.get("stage", 1)) == 1] or rows
    end = max([_f(r.get("shortening")) for r in push] or [NAN])
    res.update(experiment=s.get("experiment"), pusher=s.get("pusher"),
               pusher_rule=s.get("pusher_rule"))
    if s.get("mode") == "extension":
        _extension_result(res, s, thrusts, end, run_dir, info)
        _write(run_dir, s, res, write)
        return res
    window = min(WINDOW, 0.25 * end) if np.isfinite(end) and end > 0 else 0.0
    ct = s.get("critical_taper") or {}
    amin, amax = _f(ct.get("alpha_min")), _f(ct.get("alpha_max"))
    beta = _f(s.get("tilt", 0.0))
    res.update(shortening=end, window=window, phi=_f(s.get("phi")), phi_b=_f(s.get("phi_b")),
               beta=beta, alpha_min=amin, alpha_max=amax, angle_of_repose=_f(s.get("phi")))
    ce = s.get("critical_taper_effective") or {}
    if ce:  # the material the model delivers (docs/theory.md)
        res.update(phi_eff=_f(ce.get("phi")), phi_b_eff=_f(ce.get("phi_b")),
                   alpha_min_eff=_f(ce.get("alpha_min")), alpha_max_eff=_f(ce.get("alpha_max")))
    if s.get("mode") == "double":
        for k in ("alpha_p", "alpha_r", "alpha_p_mean", "alpha_r_mean", "alpha_p_tangent",
                  "alpha_r_tangent"):
            m, sd, n = _mean_std(push, k, end, window)
            res[k], res[k + "_std"] = m, sd
            if k == "alpha_p":
                res["n_window"] = n
        res["alpha_p_vs_critical"] = verdict(res["alpha_p"], amin, amax)
        res["alpha_r_vs_repose"] = ("above" if res["alpha_r"] > res["angle_of_repose"] else
                                    "below") + " the angle of repose" \
            if np.isfinite(res["alpha_r"]) else "not measured"
        res["taper_p"] = res["alpha_p"] + beta if np.isfinite(res["alpha_p"]) else NAN
        t = pp.table_slopes(name)
        if t is not None:
            res["paper"] = dict(source=pp.table_label(name), shortening=pp.TABLE_SHORTENING,
                                alpha_p=t[0], alpha_r=t[1])
    else:
        m, sd, n = _mean_std(push, "alpha", end, window)
        mm, msd, _ = _mean_std(push, "alpha_mean", end, window)
        res.update(alpha_mean=mm, alpha_mean_std=msd)
        mt, tsd, _ = _mean_std(push, "alpha_tangent", end, window)
        res.update(alpha_tangent=mt, alpha_tangent_std=tsd)
        res.update(alpha=m, alpha_std=sd, n_window=n, taper=m + beta if np.isfinite(m) else NAN,
                   critical_taper_min=amin + beta, critical_taper_max=amax + beta,
                   alpha_vs_critical=verdict(m, amin, amax))
        if str(name or "").startswith("stable_wedge"):
            res["paper"] = dict(source="paper section 4.1: the stable wedge keeps its slope",
                                alpha=pp.STABLE_WEDGE_ALPHA)
        last = push[-1] if push else {}
        res.update(height=_f(last.get("height")), toe_x=_f(last.get("toe_x")),
                   y_ref=_f(s.get("y_ref")), base_top=_f(s.get("base_top")))
    res["not_measured"] = not_measured(res, s)
    mean, last = vrms_ratio(run_dir, info)
    res.update(push_velocity=push_velocity(info), vrms_over_V=mean, vrms_over_V_last=last)
    fw = [t for t in thrusts if t.get("vergence") == "forward"]
    bw = [t for t in thrusts if t.get("vergence") == "backward"]
    res["thrusts"] = dict(
        forward=len(fw), backward=len(bw),
        forward_dips=[round(_f(t.get("dip_top")), 1) for t in fw],
        backward_dips=[round(_f(t.get("dip_top")), 1) for t in bw],
        forward_shortening=[round(_f(t.get("shortening")), 4) for t in fw],
        backward_shortening=[round(_f(t.get("shortening")), 4) for t in bw])
    pred = s.get("thrust_predictions") or {}
    res["thrust_predictions"] = {v: {k: round(_f(x), 1) for k, x in (pred.get(v) or {}).items()}
                                 for v in ("forward", "backward")}
    res["thrust_angles"] = {k: round(_f(x), 1) for k, x in (s.get("thrust_angles") or {}).items()}
    _write(run_dir, s, res, write)
    return res


def not_measured(res, s):
    """{measure: why} for the measures of a wedge run that are NaN."""
    why = {}
    if s.get("pusher") is None:
        nope = "no wall moves: there is no pusher (name one with [analysis] pusher)"
        for k in ("slope", "height", "vrms"):
            why[k] = nope
        return why
    slope = res.get("alpha_p" if res.get("mode") == "double" else "alpha")
    if not np.isfinite(_f(slope)):
        why["slope"] = ("the surface has no flank above the toe threshold %.2g cm over the "
                        "initial layer top in the last %.1f cm of shortening"
                        % (100 * _f(s.get("toe_threshold")), 100 * _f(res.get("window"))))
    if res.get("mode") != "double" and not np.isfinite(_f(res.get("height"))):
        why["height"] = "no wedge crest was found (see the slope)"
    if not np.isfinite(_f(res.get("vrms_over_V"))):
        why["vrms"] = "the run has no series.csv rows after the pusher's ramp"
    return why


def _extension_result(res, s, thrusts, end, run_dir, info):
    """The result of an extension run: the normal faults when they reached
    the surface and at the end (dips, throws), the grabens, against the
    Coulomb / Roscoe / Arthur dips."""
    e = s.get("extension") or {}
    res.update(extension=end, phi=_f(s.get("phi")), psi=_f(s.get("psi")),
               predicted_dips={k: round(_f(v), 1) for k, v in (e.get("predicted_dips") or {}).items()},
               convention=e.get("convention"))
    res["faults_formed"] = [dict(direction=t.get("vergence"), dip=round(_f(t.get("dip")), 1),
                                 dip_top=round(_f(t.get("dip_top")), 1),
                                 extension=round(_f(t.get("shortening")), 4),
                                 x_top=round(_f(t.get("x_top")), 4)) for t in thrusts]
    res["faults"] = [dict(direction=f.get("direction"), dip=round(_f(f.get("dip")), 1),
                          dip_top=round(_f(f.get("dip_top")), 1), throw=_f(f.get("throw")),
                          x_top=round(_f(f.get("x_top")), 4)) for f in e.get("faults") or []]
    res["grabens"] = [dict(width=_f(g.get("width")), x_left=_f(g.get("x_left")),
                           x_right=_f(g.get("x_right"))) for g in e.get("grabens") or []]
    res["graben_width"] = res["grabens"][0]["width"] if res["grabens"] else NAN
    mean, last = vrms_ratio(run_dir, info)
    res.update(push_velocity=push_velocity(info), vrms_over_V=mean, vrms_over_V_last=last)
    why = {"wedge": "the pusher moves away from the sand (extension): no wedge, no critical "
                    "taper, no thrusts"}
    if not res["faults"]:
        why["faults"] = "no band of the accumulated plastic strain reaches the surface at the end"
    if not res["grabens"]:
        why["graben"] = ("no two neighbouring faults at the end dip towards each other "
                         "(a half-graben or a single fault)")
    if not np.isfinite(_f(mean)):
        why["vrms"] = "the run has no series.csv rows after the pusher's ramp"
    res["not_measured"] = why


def _extension_table(res, add):
    add(("experiment", "extension: wall.%s moves away from the sand (%s)"
         % (res.get("pusher"), res.get("pusher_rule"))))
    add(("wedge slope, taper, thrusts", "not measured because "
         + res["not_measured"]["wedge"]))
    fm = res.get("faults_formed") or []
    ext = 100 * _f(res.get("extension"))
    for dirn in ("towards", "away"):
        f = [t for t in fm if t["direction"] == dirn]
        add(("normal faults dipping %s the wall: count, first dips"
             % ("towards" if dirn == "towards" else "away from"),
             "%d: %s" % (len(f), ", ".join("%.0f° (at %.1f cm)" % (t["dip_top"], 100 * t["extension"])
                                           for t in f) or "none")))
    if res.get("faults"):
        add(("faults after %.1f cm: dip / top dip, throw" % ext,
             "; ".join("%s at x %.1f cm: %.0f° / %.0f°, %.2f cm" % (
                 f["direction"], 100 * f["x_top"], f["dip"], f["dip_top"], 100 * f["throw"])
                 for f in res["faults"])))
    else:
        add(("faults after %.1f cm" % ext,
             "not measured because " + res["not_measured"]["faults"]))
    if res.get("grabens"):
        g = res["grabens"][0]
        add(("graben width at the surface", "%.1f cm (x %.1f to %.1f cm)"
             % (100 * g["width"], 100 * g["x_left"], 100 * g["x_right"])))
    else:
        add(("graben width", "not measured because " + res["not_measured"]["graben"]))
    p = res.get("predicted_dips") or {}
    if p:
        add(("Coulomb / Arthur / Roscoe dips",
             "%.0f° / %.0f° / %.0f° (sigma_1 vertical: 45 + phi/2, 45 + (phi+psi)/4, "
             "45 + psi/2; phi %g°, psi %g°)"
             % (p["coulomb"], p["arthur"], p["roscoe"], res["phi"], res["psi"])))


def _write(run_dir, s, res, write):
    if not write:
        return
    s["result"] = clean(res)
    with open(os.path.join(run_dir, "summary.json"), "w") as fh:
        json.dump(clean(s), fh, indent=1, sort_keys=True)
        fh.write("\n")


def _deg(v, sd=None):
    if not np.isfinite(_f(v)):
        return "–"
    return ("%.1f° ± %.1f°" % (v, sd)) if sd is not None and np.isfinite(_f(sd)) else "%.1f°" % v


def table(res):
    """The summary as a short plain-text table (one line per measure)."""
    rows = []
    add = rows.append
    why = res.get("not_measured") or {}

    def because(key, text):
        return ("not measured because " + why[key]) if key in why else text
    if res.get("mode") == "extension":
        _extension_table(res, add)
        v = res.get("vrms_over_V")
        add(("v_rms / V (push stage; last)", "%.3f; %.3f" % (v, res.get("vrms_over_V_last"))
             if np.isfinite(_f(v)) else because("vrms", "–")))
    elif res.get("mode") == "slope":
        add(("basal friction phi_b (measured)", _deg(res.get("phi_b"))))
        add(("paper: phi_b = 0.79 phi (eq. 13)", _deg(res.get("phi_b_paper"))))
        add(("slope alpha / friction phi", "%s / %s" % (_deg(res.get("alpha")), _deg(res.get("phi")))))
        add(("layer slides", "yes" if res.get("sliding") else "no (phi_b only a lower bound)"))
    else:
        w = 100 * _f(res.get("window"))
        at = "at %.1f cm (mean of the last %.1f cm)" % (100 * _f(res.get("shortening")), w)
        if res.get("mode") == "double":
            add(("prowedge slope alpha_p " + at, _deg(res.get("alpha_p"), res.get("alpha_p_std"))))
            add(("retrowedge slope alpha_r", _deg(res.get("alpha_r"), res.get("alpha_r_std"))))
            add(("mean slopes (toe-crest chords) alpha_p / alpha_r",
                 "%s / %s" % (_deg(res.get("alpha_p_mean")), _deg(res.get("alpha_r_mean")))))
            add(("toe tangents alpha_p / alpha_r",
                 "%s / %s" % (_deg(res.get("alpha_p_tangent")), _deg(res.get("alpha_r_tangent")))))
            p = res.get("paper")
            if p:
                add(("%s, at %.0f cm" % (p["source"], 100 * p["shortening"]),
                     "alpha_p %s, alpha_r %s" % (_deg(p["alpha_p"]), _deg(p["alpha_r"]))))
            add(("critical taper (phi_b %.3g°, beta %g°)" % (res["phi_b"], res["beta"]),
                 "alpha_min %s, alpha_max %s" % (_deg(res["alpha_min"]), _deg(res["alpha_max"]))))
            add(("alpha_p against it", res.get("alpha_p_vs_critical")))
            add(("alpha_r against the angle of repose %s" % _deg(res["angle_of_repose"]),
                 res.get("alpha_r_vs_repose")))
        else:
            if "slope" in why:
                add(("slope alpha " + at, because("slope", "")))
            add(("pusher", "wall.%s (%s)" % (res.get("pusher"), res.get("pusher_rule"))
                 if res.get("pusher") else because("slope", "none")))
            add(("slope alpha " + at, _deg(res.get("alpha"), res.get("alpha_std"))))
            add(("mean slope (toe-crest chord)", _deg(res.get("alpha_mean"), res.get("alpha_mean_std"))))
            add(("toe tangent", _deg(res.get("alpha_tangent"), res.get("alpha_tangent_std"))))
            add(("taper alpha + beta (beta %g°)" % res["beta"], _deg(res.get("taper"))))
            add(("critical taper (phi_b %.3g°)" % res["phi_b"],
                 "alpha_min %s, alpha_max %s" % (_deg(res["alpha_min"]), _deg(res["alpha_max"]))))
            add(("alpha against it", res.get("alpha_vs_critical")))
            if np.isfinite(res.get("alpha_min_eff", NAN)):
                add(("critical taper of the delivered sand (phi_eff %.3g°, phi_b %.3g°)"
                     % (res["phi_eff"], res["phi_b_eff"]),
                     "alpha_min %s, alpha_max %s" % (_deg(res["alpha_min_eff"]),
                                                   _deg(res["alpha_max_eff"]))))
            p = res.get("paper")
            if p:
                add((p["source"], _deg(p["alpha"])))
            if np.isfinite(_f(res.get("height"))):
                add(("wedge height (above the layer top y_ref %.2f cm) / toe x at the end"
                     % (100 * _f(res.get("y_ref"))), "%.2f cm / %.1f cm"
                     % (100 * res["height"], 100 * _f(res.get("toe_x")))))
            else:
                add(("wedge height / toe x at the end", because("height", "–")))
        v = res.get("vrms_over_V")
        add(("v_rms / V (push stage; last)", "%.3f; %.3f" % (v, res.get("vrms_over_V_last"))
             if np.isfinite(_f(v)) else because("vrms", "–")))
        t = res.get("thrusts") or {}
        pr = res.get("thrust_predictions") or {}
        th = res.get("thrust_angles") or {}
        for verg in ("forward", "backward"):
            dips = t.get(verg + "_dips") or []
            p = pr.get(verg) or {}
            add(("%s thrusts: count, dips from the base" % verg,
                 "%d: %s" % (t.get(verg, 0), ", ".join("%.0f°" % d for d in dips) if dips else "none")))
            if p and th:
                add(("  Roscoe / Arthur / Coulomb dip",
                     "%s (sigma_1 // base), %s (at Psi_b)"
                     % (" / ".join("%.0f°" % th[k] for k in ("roscoe", "arthur", "coulomb")),
                        " / ".join("%.0f°" % p[k] for k in ("roscoe", "arthur", "coulomb")))))
    width = max(len(a) for a, _ in rows)
    head = "%s (%s, %s snapshots)" % (res.get("name"), res.get("mode"), res.get("n_snapshots"))
    return "\n".join([head, "-" * len(head)] + ["%-*s  %s" % (width, a, b) for a, b in rows])
