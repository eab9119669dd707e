"""What the analysis needs from a run's resolved configuration
(config.ini, or the snapshot's copy): spacing, tilt, materials, walls, the
pusher and its direction, indenters; and the choices made from them (the
mode, the main material, the assumed basal friction)."""
import math

from ..critical_taper import delivered_friction
import os

import numpy as np

from .. import read as sr

NAN = float("nan")
TRUE = ("true", "yes", "on", "1")


def _num(text, default=NAN):
    try:
        return float(str(text).split()[0])
    except (ValueError, IndexError, TypeError):
        return default


def _nums(text):
    try:
        return [float(v) for v in str(text).replace(",", " ").split()]
    except ValueError:
        return []


def load_config(run_dir, first_snapshot=None):
    path = os.path.join(run_dir, "config.ini")
    if os.path.exists(path):
        with open(path) as fh:
            return sr.parse_config(fh.read())
    if first_snapshot is not None:
        return first_snapshot["config"]
    return {}


def scene_info(cfg):
    """What the analysis needs from the resolved configuration."""
    info = {}
    info["name"] = cfg.get("run", {}).get("name", "run")
    info["spacing"] = _num(cfg.get("particles", {}).get("spacing"))
    info["tilt"] = _num(cfg.get("gravity", {}).get("tilt", 0), 0.0)
    info["tilt_rate"] = _num(cfg.get("gravity", {}).get("tilt_rate", 0), 0.0)
    info["tilt_max"] = _num(cfg.get("gravity", {}).get("tilt_max", 90), 90.0)
    info["periodic"] = str(cfg.get("domain", {}).get("periodic_x", "false")).strip().lower() in TRUE
    mats = [s.split(".", 1)[1] for s in cfg if s.startswith("material.")]
    info["materials"] = mats
    info["friction"] = {m: _num(cfg["material." + m].get("friction", 32), 32.0) for m in mats}
    info["dilation"] = {m: _num(cfg["material." + m].get("dilation", 0), 0.0) for m in mats}
    info["cohesion"] = {m: _num(cfg["material." + m].get("cohesion", 10), 10.0) for m in mats}
    info["density"] = [_num(cfg["material." + m].get("density", 1560), 1560.0) for m in mats]
    info["dp_match"] = {m: cfg["material." + m].get("dp_match", "plane_strain").strip() for m in mats}
    walls = []
    for s in cfg:
        if not s.startswith("wall."):
            continue
        w = cfg[s]
        vel = _nums(w.get("velocity", "0 0")) or [0.0, 0.0]
        wall = dict(name=s.split(".", 1)[1], shape=w.get("shape", "box").strip(),
                    box=_nums(w.get("box", "")), segment=_nums(w.get("segment", "")),
                    vertices=_nums(w.get("vertices", "")), centre=_nums(w.get("centre", "")),
                    radius=_num(w.get("radius", "nan")),
                    velocity=vel, mobile=any(abs(v) > 0 for v in vel),
                    slip=w.get("slip", "noslip").strip(),
                    friction_angle=_num(w.get("friction_angle", "nan"), float("nan")))
        wall["bounds"] = wall_bounds(wall)
        walls.append(wall)
    info["walls"] = walls
    info["sand_bounds"] = sand_bounds(cfg)
    mobile = [w for w in walls if w["mobile"]]
    # a rigid indenter: moving segment or polygon walls; its top is their highest point
    seg_y = [v for w in mobile if w["shape"] == "segment" and len(w["segment"]) == 4
             for v in (w["segment"][1], w["segment"][3])]
    seg_y += [v for w in mobile if w["shape"] == "polygon" for v in w["vertices"][1::2]]
    info["indenter_top"] = max(seg_y) if seg_y else None
    info["n_mobile"] = len(mobile)
    pusher, info["pusher_rule"] = find_pusher(cfg, walls)
    info["pusher"] = pusher["name"] if pusher else None
    info.update(pusher_motion(pusher, info["sand_bounds"]))
    info["base_wall"] = base_wall(walls, info["sand_bounds"])
    return info


def wall_bounds(w):
    """(xmin, xmax, ymin, ymax) of a wall of any shape, or None."""
    if w["shape"] == "box" and len(w["box"]) == 4:
        return tuple(w["box"])
    pts = {"segment": w["segment"], "polygon": w["vertices"]}.get(w["shape"])
    if pts and len(pts) >= 4:
        return (min(pts[0::2]), max(pts[0::2]), min(pts[1::2]), max(pts[1::2]))
    if w["shape"] == "circle" and len(w["centre"]) == 2 and math.isfinite(w["radius"]):
        (cx, cy), r = w["centre"], w["radius"]
        return (cx - r, cx + r, cy - r, cy + r)
    return None


def sand_bounds(cfg):
    """(xmin, xmax, ymin, ymax) of all the soil regions, or None."""
    xs, ys = [], []
    for s in cfg:
        if not s.startswith("region."):
            continue
        r = cfg[s]
        v = _nums(r.get("box", "")) if r.get("shape", "box").strip() == "box" else []
        if len(v) == 4:
            xs += v[:2]
            ys += v[2:]
        else:
            v = _nums(r.get("vertices", ""))
            xs += v[0::2]
            ys += v[1::2]
    return (min(xs), max(xs), min(ys), max(ys)) if xs and ys else None


def find_pusher(cfg, walls):
    """(the pusher's wall dict or None, how it was chosen): the wall named
    by [analysis] pusher (NAME or wall.NAME; auto, the default: none), else
    the tallest mobile wall
    of any shape (box, segment, polygon, circle; the first of equals)."""
    named = str(cfg.get("analysis", {}).get("pusher", "")).split(";")[0].strip()
    if named.startswith("wall."):
        named = named[5:]
    if named and named != "auto":
        for w in walls:
            if w["name"] == named:
                return w, "named in [analysis] pusher"
    mobile = [w for w in walls if w["mobile"] and w["bounds"]]
    if not mobile:
        return None, "no wall moves"
    best = max(mobile, key=lambda w: w["bounds"][3] - w["bounds"][2])
    return best, "the tallest mobile wall (%s)" % best["shape"]


def pusher_motion(pusher, sand):
    """The pusher's side of the sand, its face and the experiment:
    side +1 when the pusher stands at x max of the sand (its centre right
    of the sand's), -1 at x min; face (wall_x0) its extreme x towards the
    sand; experiment 'shortening' when its horizontal velocity points at
    the sand, 'extension' when away from it, None without a pusher or
    horizontal motion. push_direction: the sign of vx (-1 for none)."""
    out = dict(push_direction=-1, wall_x0=None, wall_dir_x=0.0, wall_side=None,
               experiment=None)
    if pusher is None or pusher["bounds"] is None:
        return out
    x0, x1 = pusher["bounds"][:2]
    vx = pusher["velocity"][0]
    if sand is not None:
        side = 1 if 0.5 * (x0 + x1) > 0.5 * (sand[0] + sand[1]) else -1
    else:
        side = 1 if vx < 0 else -1
    speed = math.hypot(*pusher["velocity"][:2])
    out.update(push_direction=-1 if vx < 0 else 1, wall_side=side,
               wall_x0=x0 if side > 0 else x1, wall_dir_x=vx / speed if speed > 0 else 0.0)
    if vx != 0:
        out["experiment"] = "extension" if vx * side > 0 else "shortening"
    return out


def pusher_face(info, shortening):
    """x of the pusher's face towards the sand after `shortening` (the
    largest wall displacement, the snapshots' attribute), or None."""
    if info.get("wall_x0") is None:
        return None
    return info["wall_x0"] + info["wall_dir_x"] * shortening


def base_wall(walls, sand):
    """The name of the wall the sand rests on: a fixed wall whose top is
    within a few mm of the sand's bottom and that spans most of it (the
    longest such), or None."""
    if sand is None:
        return None
    best, blen = None, 0.0
    for w in walls:
        b = w["bounds"]
        if b is None or w["mobile"]:
            continue
        span = min(b[1], sand[1]) - max(b[0], sand[0])
        if abs(b[3] - sand[2]) < 0.01 and span > blen:
            best, blen = w["name"], span
    return best if blen > 0.3 * (sand[1] - sand[0]) else None


def coulomb_base(info):
    """(name, friction angle) of a Coulomb base wall, or (None, nan)."""
    for w in info["walls"]:
        if w["name"] == info.get("base_wall") and w.get("slip") == "coulomb" \
                and math.isfinite(w["friction_angle"]):
            return w["name"], w["friction_angle"]
    return None, NAN


def tilt_at(info, t):
    """Slope angle (deg) at push time t: [gravity] tilt + tilt_rate t,
    bounded by tilt_max (src/simulation.c); only for snapshots older than
    the gravity_tilt attribute, which gives the angle applied."""
    a = info["tilt"] + info["tilt_rate"] * t
    if info["tilt_rate"] != 0 and abs(a) > info["tilt_max"]:
        a = math.copysign(info["tilt_max"], a)
    return a


def choose_mode(info, mode):
    if mode != "auto":
        return mode
    if info["periodic"]:
        return "slope"
    if info.get("experiment") == "extension":
        return "extension"
    return "double" if info["n_mobile"] > 1 else "single"


def base_material(snap, info, base_top, spacing):
    """The name of the material with most soil particles within 2
    spacings of the sand base in a snapshot, or None."""
    soil = snap["kind"] == 0
    near = soil & (snap["position"][:, 1] < base_top + 2.0 * spacing)
    if not near.any() or not info["materials"]:
        return None
    vals, cnt = np.unique(snap["material"][near], return_counts=True)
    i = int(vals[np.argmax(cnt)])
    return info["materials"][i] if 0 <= i < len(info["materials"]) else None


def main_material(snap, info):
    """(index, name) of the material with most soil particles."""
    soil = snap["kind"] == 0
    mat = snap["material"][soil]
    if len(mat) == 0 or not info["materials"]:
        return 0, (info["materials"][0] if info["materials"] else "sand")
    vals, cnt = np.unique(mat, return_counts=True)
    i = int(vals[np.argmax(cnt)])
    name = info["materials"][i] if 0 <= i < len(info["materials"]) else info["materials"][0]
    return i, name


def weak_base_material(info):
    """The material of a weak basal layer: [material.weak_base], else the
    material that base_material found on the base when it is weaker than
    the main one (info['base_material'], info['main_material'], set by
    the analysis from the first snapshot), or None."""
    if "weak_base" in info["friction"]:
        return "weak_base"
    bm, mm = info.get("base_material"), info.get("main_material")
    if bm and mm and bm != mm and info["friction"].get(bm, 99.0) < info["friction"].get(mm, 0.0):
        return bm
    return None


def delivered_phi_b(info, mat):
    """The basal friction the model delivers (docs/theory.md): the band
    friction of the soil on the base (of the weak basal layer when there
    is one), or a Coulomb base's own friction where that is lower."""
    m = weak_base_material(info) or mat
    _, band = delivered_friction(info["friction"][m], info["dilation"].get(m, 0.0),
                                 info.get("dp_match", {}).get(m, "plane_strain"))
    _, fb = coulomb_base(info)
    return min(band, fb) if math.isfinite(fb) else band


def assumed_phi_b(info, phi):
    """The basal friction expected for the scene: the friction of a weak
    basal layer when there is one (weak_base_material), else 0.79 phi
    (paper eq. 13); a Coulomb base wall with a lower friction angle
    gives its own."""
    m = weak_base_material(info)
    pb, rule = ((info["friction"][m], "material.%s friction" % m) if m
                else (0.79 * phi, "0.79 phi (paper eq. 13)"))
    name, fb = coulomb_base(info)
    if math.isfinite(fb) and fb < pb:
        return fb, "friction_angle of the Coulomb base wall.%s" % name
    return pb, rule
