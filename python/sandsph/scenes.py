"""The scene files of config/, written from their geometry: every paper
scene at quick and at paper settings (docs/scenes.md). The twins differ
in the spacing Δ (every coordinate that sits on the lattice: the base and
wall thicknesses 3Δ, the soil's start), Young's modulus, the push velocity
and the snapshot interval; everything else comes from one description.
The command line front end is tools/make_scenes.py; the test
tests/config/check_scene_files.py checks that config/ holds exactly what
this module writes, byte for byte.

    import sandsph.scenes as sc
    text = sc.render("backstop_type2_30_weak_quick")   # the file's text
    sc.names()                                        # every scene
    sc.write_all("config")                            # write them all

A new scene family is a function returning the text for a resolution
(QUICK or PAPER) and its entry in SCENES.
"""
import math
import os
from collections import OrderedDict, namedtuple

# One resolution: spacing (m), sand Young's modulus (Pa), push velocity
# (m/s, towards -x), suffix of the file name.
Resolution = namedtuple("Resolution", "name spacing young velocity")
QUICK = Resolution("quick", 0.0025, 200000.0, 0.02)
PAPER = Resolution("paper", 0.00125, 5e6, 0.0001)

QUICK_NOTE = """\
; QUICK settings (not the paper's): spacing 2.5 mm instead of 1.25 mm,
; E = 0.2 MPa instead of 5 MPa, V = 2 cm/s instead of 0.01 cm/s
; (strain rate V/L < 0.1 1/s). The _paper.ini twin has Table 1 settings.
"""
PAPER_NOTE = """\
; PAPER settings (Table 1): spacing 1.25 mm, E = 5 MPa, V = 0.01 cm/s.
; Expensive: see docs/scenes.md for the cost; the _quick.ini twin is the
; cheap variant.
"""
SAND_COMMENT = "; Table 1: rho 1560, nu 0.3, phi 32, psi 0, c 10 Pa\n"
WEAK_MATERIAL = """\
[material.weak_base]
; weak basal layer (paper 4.2, 5.1): phi = 10 gives phi_b = 10
young = {young}
friction = 10

"""
LAYER = 0.035        # the sand layer, m
WEAK = 0.005         # the weak basal layer, m


def num(v):
    """A coordinate as the files write it: at most 6 decimals, no
    trailing zeros ("0.0075", "0.718122", "0")."""
    s = "%.6f" % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def young(v):
    return "%g" % v


def note(res):
    return QUICK_NOTE if res is QUICK else PAPER_NOTE


def velocity(res):
    return "%s 0" % num(-res.velocity)


def _pairs(points):
    """Polygon vertices: "x y" pairs two spaces apart."""
    return "  ".join("%s %s" % (num(x), num(y)) for x, y in points)


def _quad(*v):
    """A box or segment: four numbers two spaces apart."""
    return "  ".join(num(a) for a in v)


def _mobile_section(name, comment, x0, x1, y0, y1, res, sep="  ", down=False):
    c = "; %s\n" % comment if comment else ""
    if down:   # the wall reaches into the base (no gap at the corner)
        box = "box = %s %s 0.0 %s     ; down into the base: no gap at the corner" % (
            num(x0), num(x1), num(y1))
    else:
        box = "box = %s" % sep.join(num(a) for a in (x0, x1, y0, y1))
    return ("[wall.%s]\n%sshape = box\n%s\nvelocity = %s\nramp_time = 0.05\n\n"
            % (name, c, box, velocity(res)))


def _segment_section(name, comments, seg, side, res):
    c = "".join("; %s\n" % line for line in comments)
    return ("[wall.%s]\n%sshape = segment\nsegment = %s\nside = %s\nlayers = 3\n"
            "velocity = %s\nramp_time = 0.05\n\n" % (name, c, _quad(*seg), side, velocity(res)))


# ---------------------------------------------------------------- backstops

BACKSTOP_TYPES = {
    1: """\
; Type I: the indenter face rises from its toe on the base (the decollement)
; towards the backstop at {a} deg, so the sediment accretes above it; flat top
; at the layer top from the end of the face to the mobile wall.
""",
    2: """\
; Type II: type I upside down - the tip (toe) is at the top of the layer,
; far above the decollement, and the face descends from it towards the
; backstop at {a} deg to the base, so the sediment beneath it is
; underthrust; flat top from the tip to the mobile wall.
""",
    3: """\
; Type III: a taper-shaped (arrowhead) indenter with its tip at mid-depth
; (1.75 cm above the base): faces at +-{a} deg from the tip up to the layer
; top and down to the base; flat top to the mobile wall.
""",
}
ROMAN = {1: "I", 2: "II", 3: "III"}
HEEL_NOTE = """\
; HEEL VARIANT (a numerical test, not a paper scene): the face stops 2
; spacings above the base and a vertical heel closes it there, so the sand
; under the overhang does not end in a 15 deg sliver one particle thick
; (where backstop_type2_15_quick crushes particles at the foot).
"""
FILLED_NOTE = """\
; FILLED VARIANT (a numerical test, not a paper scene): the indenter is one
; mobile polygon wall filled with particles (rows along its edges, the
; lattice inside) instead of hollow segment walls, so no sand can leak
; into it along the base (docs/results.md, backstops).
"""
# a run at the quick settings that needs a smaller time step (docs/results.md)
BACKSTOP_TIME = {(2, 15, False, "quick"): """\
[time]
; at the default 0.2 this run blows up at 26 cm: particles are crushed in
; the 15 deg sliver of sand at the foot of the face (docs/results.md)
cfl = 0.1

"""}
# ... and a note on its paper twin
BACKSTOP_DOMAIN_NOTE = {(2, 15, False, "paper"): """\
; The quick twin needs [time] cfl = 0.1 to reach 30 cm (docs/results.md);
; not tried at these settings.

"""}


def _polygon_section(name, comments, vertices, res):
    c = "".join("; %s\n" % line for line in comments)
    return ("[wall.%s]\n%sshape = polygon\nvertices = %s\nlayers = 3\n"
            "velocity = %s\nramp_time = 0.05\n\n" % (name, c, _pairs(vertices), velocity(res)))


def backstop(kind, angle, weak, res, heel=False, filled=False):
    """Paper section 5.2: a rigid indenter of type 1, 2 or 3 inclined at
    `angle` deg, 58 cm of sand in front of its tip, 30 cm of shortening;
    weak: a phi = 10 layer 0.5 cm thick on the base in front of and under
    the face; heel (type 2 only): the face stops 2 spacings above the base
    and a vertical heel closes it; filled: the indenter is one polygon wall
    filled with particles instead of hollow segments."""
    d = res.spacing
    b = 3 * d                      # base top, left wall face
    x0 = b
    top = b + LAYER
    tip = x0 + 0.58                # the indenter's tip (toe)
    xw = x0 + 0.78                 # the mobile wall's face
    t = math.tan(math.radians(angle))
    key = (kind, angle, weak, res.name)
    name = "backstop_type%d_%d%s%s%s_%s" % (kind, angle, "_weak" if weak else "",
                                            "_heel" if heel else "", "_filled" if filled else "",
                                            res.name)
    out = ["""\
; Backstop indenter type %s at %d deg (paper section 5.2, Byrne et al.
; 1993; Figs. 16-18, Tables 2-3): a 3.5 cm quartz sand layer, 58 cm long in
; front of the indenter, shortened 30 cm by a rigid indenter (mobile segment
; walls, 3 layers) attached to the mobile wall at x max, all moving at V
; towards -x. The indenter is 3.5 cm high (the layer thickness) and 20 cm
; long (tip to mobile wall); geometry assumed from the text, docs/scenes.md.
""" % (ROMAN[kind], angle)]
    if heel:
        out.append(HEEL_NOTE)
    if filled:
        out.append(FILLED_NOTE)
    out.append(BACKSTOP_TYPES[kind].format(a=angle))
    out.append("; Basal friction: 0.5 cm weak layer (phi = 10) on the base in front of and "
               "under the indenter, phi_b = 10.\n" if weak else
               "; Basal friction: sand on the base, phi_b = 25.3.\n")
    out.append(note(res))
    out.append("""
[run]
name = %s
shortening = 0.3
progress_interval = 10

[domain]
xmin = 0.0
xmax = %s
ymin = 0.0
ymax = 0.18

%s[particles]
spacing = %s

""" % (name, num(xw + 3 * d + 0.01), BACKSTOP_DOMAIN_NOTE.get(key, ""), num(d)))
    if not heel and not filled:
        out.append(BACKSTOP_TIME.get(key, ""))
    out.append("[material.quartz_sand]\n" + SAND_COMMENT + "young = %s\n\n" % young(res.young))
    if weak:
        out.append(WEAK_MATERIAL.format(young=young(res.young)))
    # the sand polygon and the foot of the face on the base
    if kind == 1:
        xe = tip + LAYER / t               # the face's top end
        sand = [(x0, b), (tip, b), (xe, top), (x0, top)]
        foot, weak_x = tip, tip + WEAK / t
    elif kind == 2:
        xb = tip + LAYER / t               # the face's foot on the base
        if heel:
            xh = xb - 2 * d / t            # the face stops 2 spacings up
            sand = [(x0, b), (xh, b), (xh, b + 2 * d), (tip, top), (x0, top)]
        else:
            sand = [(x0, b), (xb, b), (tip, top), (x0, top)]
        foot, weak_x = xb, xb - WEAK / t
    else:
        mid = b + 0.5 * LAYER
        xf = tip + 0.5 * LAYER / t         # both faces' outer ends
        sand = [(x0, b), (xf, b), (tip, mid), (xf, top), (x0, top)]
        foot, weak_x = xf, xf - WEAK / t
    out.append("""\
[region.sand]
; the layer in front of, above and below the indenter
material = quartz_sand
shape = polygon
vertices = %s
marker_thickness = 0.005

""" % _pairs(sand))
    if weak:
        out.append("""\
[region.weak_base]
; 0.5 cm weak layer on the base
material = weak_base
shape = polygon
vertices = %s
marker_thickness = 0.005
priority = 1

""" % _pairs([(x0, b), (foot, b), (weak_x, b + WEAK), (x0, b + WEAK)]))
    out.append("""\
[wall.base]
shape = box
box = %s

[wall.left]
shape = box
box = %s

""" % (_quad(0, xw + 3 * d + 0.01, 0, b), _quad(0, x0, b, 0.17)))
    out.append(_mobile_section("mobile", "the back of the indenter: holds sand flowing over its top",
                               xw, xw + 3 * d, 0.0, 0.17, res, down=True))
    if filled:
        if kind == 1:
            outline = [(tip, b), (xw, b), (xw, top), (xe, top)]
        elif kind == 2:
            outline = [(xb, b), (xw, b), (xw, top), (tip, top)]
        else:
            outline = [(xf, b), (xw, b), (xw, top), (xf, top), (tip, mid)]
        out.append(_polygon_section(
            "indenter", ["the indenter: its face(s), top and back, filled with particles"],
            outline, res))
        out.append("[output]\nsnapshot_shortening = 0.005\nseries_interval = 500\n")
        return "".join(out)
    if kind == 1:
        out.append(_segment_section(
            "face", ["indenter face: toe on the base, rising at %d deg towards the wall" % angle],
            (tip, b, xe, top), "right", res))
        top_from = xe
    elif kind == 2:
        yu = top - 3 * d * math.cos(math.radians(angle))
        xu = xb - (yu - b) / t
        start = (xh, b + 2 * d) if heel else (xb, b)
        out.append(_segment_section(
            "face", ["indenter face, overhanging: from the base up towards the tip at the layer "
                     "top, %d deg (it stops 3 cos(theta) spacings below the top: the top wall's "
                     "layers make the tip)" % angle], start + (xu, yu), "right", res))
        if heel:
            out.append(_segment_section(
                "heel", ["vertical heel from 2 spacings above the end of the face (closing the gap to",
                         "the face's layers) down to the base; layers inside the indenter"],
                (xh, b + 4 * d, xh, b), "left", res))
        top_from = tip
    else:
        out.append(_segment_section(
            "face_upper", ["upper face: from the tip at mid-depth up at %d deg" % angle],
            (tip, mid, xf, top), "right", res))
        out.append(_segment_section(
            "face_lower", ["lower face: from the base up to the tip at %d deg" % angle],
            (xf, b, tip, mid), "right", res))
        top_from = xf
    out.append(_segment_section("top", ["indenter top (flat, at the layer top)"],
                                (top_from, top, xw, top), "right", res))
    out.append("[output]\nsnapshot_shortening = 0.005\nseries_interval = 500\n")
    return "".join(out)


def _sand_box_head(name, shortening, xmax, ymax, d, res):
    """[run], [domain], [particles] and the quartz sand of a scene in a box
    from (0, 0) (the S-point and extension scenes)."""
    return """
[run]
name = %s
shortening = %s
progress_interval = 10

[domain]
xmin = 0.0
xmax = %s
ymin = 0.0
ymax = %s

[particles]
spacing = %s

[material.quartz_sand]
%syoung = %s

""" % (name, shortening, xmax, ymax, num(d), SAND_COMMENT, young(res.young))


# ---------------------------------------------------------------- S-point

def spoint(long, weak, res):
    """Paper sections 4.3 (35 cm, 10 cm of shortening) and 5.1 (70 cm,
    30 cm; weak: a phi = 10 layer on the base and the film): a 12 cm basal
    film two particles high attached to the mobile wall."""
    d = res.spacing
    b = 3 * d
    x0 = b
    length = 0.70 if long else 0.35
    xw = x0 + length                   # the mobile wall's face
    film = xw - 0.12                   # the S-point
    ft = b + 2 * d                     # the film's top
    top = b + LAYER
    wall_top = 0.17 if long else 0.12
    name = "spoint%s%s_%s" % ("_long" if long else "", "_weak" if weak else "", res.name)
    if long:
        head = """\
; Double-length S-point (paper section 5.1, Fig. 14%s): 70 x 3.5 cm quartz
; sand, the 12 cm basal film (2 particles high, on the fixed base) attached to
; the mobile wall (x max, towards -x), 30 cm shortening.
""" % ("b" if weak else "a")
        if weak:
            head += "; With a 0.5 cm weak layer (phi = 10) on the base and the film: phi_b = 10.\n"
    else:
        head = """\
; S-point experiment (paper section 4.3, Buiter et al. 2016): a 35 x 3.5 cm
; quartz sand layer pushed by the mobile wall (x max, towards -x) and a 12 cm
; basal film attached to it (2 particles high, lying on the fixed base; the
; sand over the film is 2 spacings thinner so that the surface is flat);
; the film tip is the S-point velocity discontinuity. 10 cm shortening.
"""
    out = [head, note(res), _sand_box_head(name, "0.3" if long else "0.1", num(xw + 3 * d + 0.01),
                                           "0.18" if long else "0.13", d, res)]
    if weak:
        out.append(WEAK_MATERIAL.format(young=young(res.young)))
    out.append("""\
[region.sand]
; the layer; over the film it starts on the film's top
material = quartz_sand
shape = polygon
vertices = %s
marker_thickness = 0.005

""" % _pairs([(x0, b), (film, b), (film, ft), (xw, ft), (xw, top), (x0, top)]))
    if weak:
        out.append("""\
[region.weak_base]
; 0.5 cm weak layer on the base and on the film
material = weak_base
shape = polygon
vertices = %s
marker_thickness = 0.005
priority = 1

""" % _pairs([(x0, b), (film, b), (film, ft), (xw, ft), (xw, ft + WEAK), (film, ft + WEAK),
              (film, b + WEAK), (x0, b + WEAK)]))
    out.append("""\
[wall.base]
shape = box
box = %s

[wall.left]
shape = box
box = %s

""" % (_quad(0, xw + 3 * d + 0.01, 0, b), _quad(0, x0, b, wall_top)))
    out.append(_mobile_section(
        "film", "12 cm basal film, 2 particles high, on the base, moving with the mobile wall: "
                "its tip is the S-point", film, xw, b, ft, res))
    out.append(_mobile_section("mobile", None, xw, xw + 3 * d, b, wall_top, res))
    out.append("[output]\nsnapshot_shortening = %s\nseries_interval = 500\n"
               % ("0.005" if long or res is QUICK else "0.0025"))
    return "".join(out)


# ------------------------------------------ shortening benchmark, taper series

def layer_box(kind, long, res):
    """Paper section 4.2: the shortening benchmark (kind 'shortening':
    microbeads 0.5 cm above the base) and the critical taper series
    ('taper_sand': all sand; 'taper_weak': a phi = 10 layer on the base;
    long: the 70 cm box). A 3.5 cm layer with a 10 cm long 10 degree wedge
    against the mobile wall, 14 cm of shortening."""
    d = res.spacing
    b = 3 * d
    x0 = b
    xw = x0 + (0.70 if long else 0.35)
    top = b + LAYER
    shortening = kind == "shortening"
    quick = res is QUICK
    # the shortening benchmark's quick file has a taller box and a
    # snapshot every 1 cm (docs/scenes.md)
    wall_top = 0.13 if shortening and quick else 0.12
    name = "%s%s_%s" % (kind, "_long" if long else "", res.name)
    if shortening:
        head = """\
; Accretionary wedge shortening benchmark (paper section 4.2, Buiter et al.
; 2006): 35 x 3.5 cm quartz sand with a 0.5 cm microbead layer 0.5 cm above
; the base, a 10 cm long 10 degree wedge against the mobile wall (x max,
; pushing towards -x), 14 cm of shortening. Walls: 3-layer boxes.
; Appendix studies (dilation, cohesion): --set overrides, docs/scenes.md.
"""
    elif long:
        head = """\
; Critical taper series on the weak base in a 70 cm box (paper section
; 4.2, Fig. 9): taper_weak_%s.ini with the layer 35 cm longer. On the
; phi = 10 base the wedge outgrows the 35 cm box before 14 cm of
; shortening (docs/results.md); here the far wall is 35 cm further away.
""" % res.name
    elif kind == "taper_weak":
        head = """\
; Critical taper series (paper section 4.2, Fig. 9): the shortening
; benchmark without the microbeads (all quartz sand) and with a 0.5 cm
; weak layer (phi = 10) directly on the base, giving phi_b = 10.
"""
    else:
        head = """\
; Critical taper series (paper section 4.2, Fig. 9): the shortening
; benchmark without the microbeads (all quartz sand, phi_b = 25.3).
"""
    if not shortening:
        head += """\
; Basal dip beta by tilting gravity: run with --set gravity.tilt=BETA for
; BETA = -5, 0, 5, 10, 15, 20 (the file has beta = 0). tilt > 0 rotates g
; towards +x: the base dips towards the mobile backstop at x max.
"""
    out = [head, note(res), """
[run]
name = %s
shortening = 0.14
progress_interval = 10

[domain]
xmin = 0.0
xmax = %s
ymin = 0.0
ymax = %s

[particles]
spacing = %s

""" % (name, "0.725" if long else "0.375", "0.14" if shortening and quick else "0.13", num(d))]
    if not shortening:
        out.append("""\
[gravity]
; basal dip beta = tilt (deg): > 0 rotates g towards +x, i.e. the base
; dips towards the mobile backstop at x max (docs/scenes.md)
tilt = 0

""")
    out.append("[material.quartz_sand]\n" + SAND_COMMENT + "young = %s\n\n" % young(res.young))
    if shortening:
        out.append("[material.microbeads]\n; Table 1: as the sand but phi = 21\nyoung = %s\n\n"
                   % young(res.young))
    if kind == "taper_weak":
        out.append(WEAK_MATERIAL.format(young=young(res.young)))
    out.append("""\
[region.sand]
material = quartz_sand
shape = box
box = %s
marker_thickness = 0.005

""" % _quad(x0, xw, b, top))
    if shortening:
        out.append("""\
[region.microbeads]
; 0.5 cm of microbeads 0.5 cm above the base
material = microbeads
shape = box
box = %s
marker_thickness = 0.005
marker_offset = 1
priority = 1

""" % _quad(x0, xw, b + 0.005, b + 0.01))
    if kind == "taper_weak":
        out.append("""\
[region.weak_base]
; 0.5 cm weak layer directly on the base
material = weak_base
shape = box
box = %s
marker_thickness = 0.005
priority = 1

""" % _quad(x0, xw, b, b + WEAK))
    out.append("""\
[region.wedge]
; 10 cm long, 10 degree wedge against the mobile wall
material = quartz_sand
shape = polygon
vertices = %s
marker_thickness = 0.005
marker_offset = 7

""" % _pairs([(xw - 0.1, top), (xw, top), (xw, top + 0.1 * math.tan(math.radians(10)))]))
    out.append("""\
[wall.base]
shape = box
box = %s

[wall.left]
shape = box
box = %s

""" % (_quad(0, 0.725 if long else 0.375, 0, b), _quad(0, x0, b, wall_top)))
    out.append(_mobile_section("mobile", None, xw, xw + 3 * d, 0.0, wall_top, res, down=True))
    snap = "0.01" if shortening and quick else ("0.005" if quick else "0.0025")
    out.append("[output]\nsnapshot_shortening = %s\nseries_interval = 500\n" % snap)
    return "".join(out)


# ---------------------------------------------------------------- stable wedge

def stable_wedge(res):
    """Paper section 4.1: a 20 degree sand wedge 4 cm high against the
    mobile wall on a bare base, pushed 4 cm (quick: E = 0.5 MPa, V = 1
    cm/s)."""
    d = res.spacing
    b = 3 * d
    quick = res is QUICK
    xw = 0.2025
    toe = xw - 0.04 / math.tan(math.radians(20))
    if quick:
        head = """\
; Stable wedge (paper section 4.1, Buiter et al. 2016), quick resolution.
; A 20 degree sand wedge (4 cm high against the mobile wall) on a flat base,
; pushed 4 cm. Critical taper theory (phi = 32, phi_b = 25.3) says it is
; stable (9.77 < 20 < 30.05 degrees): it should slide without deforming.
; QUICK settings (not the paper's): spacing 2.5 mm instead of 1.25 mm,
; E = 0.5 MPa instead of 5 MPa, V = 1 cm/s instead of 0.01 cm/s.
; The _paper.ini twin has Table 1 settings.
"""
    else:
        head = """\
; Stable wedge (paper section 4.1, Buiter et al. 2016) at the paper's
; settings. A 20 degree sand wedge (4 cm high against the mobile wall) on a
; flat base, pushed 4 cm. Critical taper theory (phi = 32, phi_b = 25.3) says
; it is stable (9.77 < 20 < 30.05 degrees): it should slide without deforming.
; PAPER settings (Table 1): spacing 1.25 mm, E = 5 MPa, V = 0.01 cm/s.
; Expensive: see docs/scenes.md for the cost; the stable_wedge_quick.ini is the
; cheap variant.
"""
    v = Resolution("quick", d, 5e5, 0.01) if quick else res
    out = [head, """
[run]
name = stable_wedge_%s
shortening = 0.04
progress_interval = %d

[domain]
xmin = 0.0
xmax = 0.24
ymin = 0.0
ymax = 0.06

[particles]
spacing = %s

[material.quartz_sand]
%syoung = %s

[region.wedge]
; toe at x = 0.2025 - 0.04/tan(20), top against the wall
material = quartz_sand
shape = polygon
vertices = %s
marker_thickness = 0.005

[wall.base]
shape = box
box = %s

""" % (res.name, 5 if quick else 10, num(d), SAND_COMMENT, young(v.young),
       _pairs([(toe, b), (xw, b), (xw, b + 0.04)]), _quad(0, 0.24, 0, b))]
    out.append(_mobile_section("mobile", None, xw, xw + 3 * d, 0.0, 0.055, v, down=True))
    out.append("[output]\nsnapshot_shortening = %s\nseries_interval = %d\n"
               % ("0.01" if quick else "0.0025", 200 if quick else 2000))
    return "".join(out)


# ---------------------------------------------------------------- infinite slopes

def slope(ramp, res):
    """Paper section 3: the basal friction calibration on an infinite
    slope (a periodic 3.5 cm layer, gravity tilted by alpha) and its
    tilting-table variant (gravity turned at 40 deg/s)."""
    d = res.spacing
    b = 3 * d
    quick = res is QUICK
    top = b + LAYER
    if ramp:
        head = """\
; Basal friction calibration by tilting table (the static alternative to
; paper section 3's fixed slopes alpha = 30 and 60, eqs. 10-13): the flat,
; periodic 3.5 cm sand layer of slope_quick.ini is brought to rest under
; vertical gravity, then gravity is turned at 40 deg/s. While the layer
; holds, the base carries T/N = tan(alpha) exactly; it starts to slide when
; tan(alpha) reaches the static basal friction, after which T/N at the base
; stays at that limit. tools/analyze_run.py reports both the tilt at the
; onset of sliding and the limit T/N measured after it (docs/analysis.md).
; Study: --set material.quartz_sand.friction=PHI (20, 25, ..., 50).
%s; (a slow ramp needs a stiff layer to stay quasi-static: the layer's
; elastic period, 4 h / c_p ~ 2 ms, is short against the ramp).
""" % ("; QUICK settings: spacing 2.5 mm instead of 1.25 mm; E is the paper's 5 MPa\n" if quick
       else "; Table 1 settings (spacing 1.25 mm, E = 5 MPa)\n")
    else:
        head = """\
; Basal friction calibration (paper section 3, eqs. 10-13, Fig. 1): an
; infinite slope - a flat 3.5 cm sand layer on the base, periodic in x, with
; gravity tilted by the slope angle alpha instead of tilting the geometry.
; Study: --set gravity.tilt=ALPHA (30, 60) and
; --set material.quartz_sand.friction=PHI (20, 25, ..., 50); the effective
; basal friction phi_b = atan(|T|/N) is measured from the mean stress of the
; two particle rows on the base by tools/analyze_run.py (docs/analysis.md).
; No mobile wall: the push stage is free motion for end_time, snapshots by
; time; the damped geostatic stage is capped (a slope steeper than phi_b
; keeps creeping and never converges).
""" + ("; QUICK settings (not the paper's): spacing 2.5 mm instead of 1.25 mm, E = 0.5 MPa\n"
       "; instead of 5 MPa. The _paper.ini twin has Table 1 settings.\n" if quick
       else "; PAPER settings (Table 1): spacing 1.25 mm, E = 5 MPa.\n")
    name = "slope%s_%s" % ("_ramp" if ramp else "", res.name)
    out = [head, """
[run]
name = %s
end_time = %s
progress_interval = 10

[domain]
xmin = 0.0
xmax = 0.1
ymin = 0.0
ymax = %s
periodic_x = true

[particles]
spacing = %s

""" % (name, "1.2" if ramp else "0.2", num(top + 0.02), num(d))]
    if ramp:
        out.append("""\
[gravity]
; alpha(t) = tilt + tilt_rate t during the push stage, up to tilt_max
tilt = 0
tilt_rate = 40
tilt_max = 56

[material.quartz_sand]
friction = 32

""")
    else:
        out.append("""\
[gravity]
; slope angle alpha (deg): the layer slides towards +x
tilt = 30

[material.quartz_sand]
young = %s
friction = 32

""" % young(5e5 if quick else 5e6))
    out.append("""\
[region.layer]
material = quartz_sand
shape = box
box = %s
marker_thickness = 0.005

[wall.base]
shape = box
box = %s

""" % (_quad(0, 0.1, b, top), _quad(0, 0.1, 0, b)))
    if not ramp:
        out.append("[geostatic]\nmin_steps = 200\nmax_steps = %d\n\n" % (4000 if quick else 20000))
    out.append("""\
[output]
snapshot_shortening = 0
snapshot_time = %s
series_interval = %d
""" % ("0.005" if ramp else "0.01", 1000 if ramp or not quick else 200))
    return "".join(out)


# ---------------------------------------------------------------- extension

EXT_LAYER = 0.03     # the sand pack of the extension scenes, m
EXTENSION = 0.02     # m of extension


def _receding_section(name, comment, box, res, down=False):
    """A wall that moves away from the sand (towards +x)."""
    c = "".join("; %s\n" % line for line in comment)
    b = ("box = %s %s 0.0 %s     ; down into the base: no gap at the corner"
         % (num(box[0]), num(box[1]), num(box[3]))) if down else "box = %s" % _quad(*box)
    return ("[wall.%s]\n%sshape = box\n%s\nvelocity = %s 0\nramp_time = 0.05\n\n"
            % (name, c, b, num(res.velocity)))


def extension(sheet, res):
    """Extension (issue 27): a 3 cm sand pack collapses behind a receding
    wall (sheet False: the mobile wall at x max moves away, +x), or is
    pulled apart over a basal velocity discontinuity (sheet True: the sand
    over a basal sheet that moves with the receding wall, the rest on a
    fixed plate over the sheet; the discontinuity is the plate's edge).
    2 cm of extension."""
    d = res.spacing
    b = 3 * d
    quick = res is QUICK
    x0 = b
    length = 0.16 if sheet else 0.12
    xw = x0 + length
    xd = x0 + 0.08                  # the plate's edge: the discontinuity
    base = 2 * b if sheet else b    # the sand base over the fixed part
    top = base + EXT_LAYER
    wall_top = top + 0.02
    xmax = xw + b + EXTENSION + 0.0125
    name = "extension%s_%s" % ("_sheet" if sheet else "", res.name)
    if sheet:
        head = """\
; Extension over a basal velocity discontinuity (issue 27; the classic
; sheet experiment, e.g. Allemand & Brun 1991): a 3 cm sand pack, its
; left 8 cm on a fixed plate, the rest on a basal sheet that slides out from
; under the plate with the end wall (x max, moving away from the sand,
; towards +x). The sand over the sheet moves with it, the sand on the plate
; stays: a graben of conjugate normal faults rises from the plate's edge
; (x = 8.75 cm, a 3-spacing step: walls are at least 3 particles thick).
; 2 cm of extension.
"""
    else:
        head = """\
; Extension behind a receding wall (issue 27): a 12 x 3 cm sand pack on a
; fixed no-slip base between a fixed wall (x min) and a mobile wall (x max)
; that moves away from the sand (towards +x), 2 cm of extension. The sand
; collapses after the wall in normal faults that dip towards it, and
; antithetic ones (a graben), at the active Rankine state's angles.
"""
    # quick: 1 cm/s, not 2: at 2 cm/s the collapse behind the wall leaves
    # the quasi-static regime during the ramp (inertial number 0.011)
    v = Resolution("quick", d, res.young, 0.01) if quick else res
    note_text = note(res).replace("V = 2 cm/s", "V = 1 cm/s") if quick else note(res)
    out = [head, note_text, _sand_box_head(name, num(EXTENSION), num(xmax), num(wall_top + 0.01),
                                           d, res)]
    if sheet:
        out.append("""\
[region.plate_sand]
; the sand on the fixed plate
material = quartz_sand
shape = box
box = %s
marker_thickness = 0.005

[region.sheet_sand]
; the sand on the sheet above the plate's level: the same layers
material = quartz_sand
shape = box
box = %s
marker_thickness = 0.005

[region.sheet_step]
; the 3 spacings of sand on the sheet below the plate's level: one layer
material = quartz_sand
shape = box
box = %s
marker_offset = -1
priority = 1

[wall.plate]
; fixed: the sand on it stays; its edge is the velocity discontinuity
shape = box
box = %s

[wall.left]
shape = box
box = %s

""" % (_quad(x0, xd, base, top), _quad(xd, xw, base, top), _quad(xd, xw, b, base),
       _quad(0, xd, b, base),
       _quad(0, x0, base, wall_top)))
        out.append(_receding_section("sheet", [
            "the basal sheet: moves with the end wall, slides out from under the plate"],
            (xd - EXTENSION - 0.01, xw, 0.0, b), v))
    else:
        out.append("""\
[region.sand]
material = quartz_sand
shape = box
box = %s
marker_thickness = 0.005

[wall.base]
shape = box
box = %s

[wall.left]
shape = box
box = %s

""" % (_quad(x0, xw, b, top), _quad(0, xmax, 0, b), _quad(0, x0, b, wall_top)))
    out.append(_receding_section("mobile", ["moves away from the sand"],
                                 (xw, xw + b, 0.0, wall_top), v, down=not sheet))
    out.append("[output]\nsnapshot_shortening = %s\nseries_interval = %d\n"
               % ("0.0025" if quick else "0.00125", 200 if quick else 2000))
    return "".join(out)


# ---------------------------------------------------------------- rotating backstop

def rotating_backstop(res):
    """A hinged backstop (issue 27): a 15 x 3 cm layer pushed by a wall that
    turns clockwise about its inner foot. Quick: 0.2 rad/s for 0.6 s; paper:
    the rate scaled with the push velocity (V_paper / V_quick = 1/200)."""
    d = res.spacing
    b = 3 * d
    quick = res is QUICK
    omega = -0.2 * res.velocity / QUICK.velocity
    t_end = 0.6 * QUICK.velocity / res.velocity
    name = "rotating_backstop_%s" % res.name
    settings = ("; QUICK settings: spacing 2.5 mm, E = 0.2 MPa.\n" if quick else
                "; PAPER settings (Table 1): spacing 1.25 mm, E = 5 MPa, the rotation 200 x\n"
                "; slower (as V 0.01 cm/s is to 2 cm/s).\n")
    return """\
; A hinged backstop: a 15 x 3 cm sand layer pushed by a wall that rotates
; about its foot (a backstop tilting into the sand, as a hinged-paddle
; sandbox does), the other end a fixed wall. The backstop turns clockwise
; at %g rad/s (ramped over %g s) about its inner bottom corner: after
; %g s it has turned 6.6 degrees and its top, 7.25 cm above the pivot,
; has moved 8 mm into the sand. The walls' forces and torques are in
; series.csv (F_x.backstop, M.backstop: the torque about the pivot).
%s
[run]
name = %s
end_time = %s
progress_interval = 10

[domain]
xmin = 0.0
xmax = 0.175
ymin = 0.0
ymax = 0.1

[particles]
spacing = %s

[material.quartz_sand]
young = %s

[region.sand]
material = quartz_sand
shape = box
box = %s 0.1575 %s 0.0375
marker_thickness = 0.005

[wall.base]
shape = box
box = 0 0.175 0 %s

[wall.backstop]
shape = box
box = 0 %s %s 0.08
angular_velocity = %s      ; rad/s, clockwise: the top turns towards +x
pivot = %s %s        ; its inner foot, on the base
ramp_time = %s

[wall.right]
shape = box
box = 0.1575 %s %s 0.08

[output]
snapshot_time = %s
series_interval = %d
""" % (-omega, 0.05 * QUICK.velocity / res.velocity, t_end, settings, name, num(t_end), num(d), young(res.young), num(b), num(b), num(b), num(b), num(b),
       "%g" % omega, num(b), num(b), num(0.05 * QUICK.velocity / res.velocity),
       num(0.1575 + b), num(b), num(t_end / 3), 200 if quick else 4000)


# ---------------------------------------------------------------- worked examples

EXAMPLE_HEAD = """\
; Worked example of docs/building_scenes.md (%s): small and cheap, quick
; settings (spacing 2.5 mm, E = 0.2 MPa); not a paper scene, no twin.
; Test config-scene-examples checks it and runs it for 20 steps.
"""


def example(kind):
    """The small scenes of docs/building_scenes.md, one per kind of set-up
    (`regions`, `walls`, `gate`); all at the quick spacing and modulus."""
    d = QUICK.spacing
    b = 3 * d
    yg = young(QUICK.young)
    if kind == "regions":
        return EXAMPLE_HEAD % "regions, materials, priorities, markers, the K0 stage" + """\
; A 12 cm pack of two materials: a sand layer with a weak basal layer
; (priority 1 over the sand) and a microbead wedge on top (a polygon,
; its markers continuing the sand's by marker_offset), pushed 1 cm by the
; wall at x max. The initial stress comes from the K0 method (no damped
; relaxation), so the push starts after a few settle steps.

[run]
name = example_regions
shortening = 0.01

[domain]
xmin = 0.0
xmax = 0.15
ymin = 0.0
ymax = 0.08

[particles]
spacing = %s

[material.sand]
young = %s

[material.weak_base]
; a weak decollement: phi = 10
young = %s
friction = 10

[material.microbeads]
young = %s
friction = 21

[region.layer]
material = sand
shape = box
box = %s 0.1275 %s 0.03
marker_thickness = 0.005

[region.weak]
; inside the layer's box: the higher priority takes the overlap
material = weak_base
shape = box
box = %s 0.1275 %s 0.0125
priority = 1

[region.wedge]
; on top of the layer, its markers numbered on from the layer's 5
material = microbeads
shape = polygon
vertices = 0.0775 0.03  0.1275 0.03  0.1275 0.045
marker_thickness = 0.005
marker_offset = 5

[wall.base]
shape = box
box = 0 0.15 0 %s

[wall.left]
shape = box
box = 0 %s %s 0.07

[wall.pusher]
shape = box
box = 0.1275 0.135 0.0 0.07     ; down into the base: no gap at the corner
velocity = -0.02 0
ramp_time = 0.05

[geostatic]
method = k0
k0 = jaky
settle_steps = 100

[analysis]
pusher = wall.pusher

[output]
snapshot_shortening = 0.005
""" % (num(d), yg, yg, yg, num(b), num(b), num(b), num(b), num(b), num(b), num(b))
    if kind == "walls":
        return EXAMPLE_HEAD % "every wall shape and wall condition" + """\
; A 3 cm sand layer pushed 1 cm by a polygon backstop (a filled rigid
; body, named as the analysis' pusher) over a Coulomb base (phi_b = 20),
; against a free-slip left wall, with a fixed circle (a rigid disc) in
; the sand and a segment ramp under its left end.

[run]
name = example_walls
shortening = 0.01

[domain]
xmin = 0.0
xmax = 0.2
ymin = 0.0
ymax = 0.08

[particles]
spacing = %s

[material.sand]
young = %s

[region.layer]
material = sand
shape = box
box = %s 0.16 %s 0.0375
marker_thickness = 0.005

[wall.base]
shape = box
box = 0 0.2 0 %s
slip = coulomb
friction_angle = 20

[wall.left]
shape = box
box = 0 %s %s 0.07
slip = freeslip

[wall.ramp]
; three layers below the line from (0.0075, 0.0225) down to (0.05, 0.015)
shape = segment
segment = %s 0.0225  0.05 0.015
side = right

[wall.disc]
shape = circle
centre = 0.1 0.0225
radius = 0.006

[wall.backstop]
; a block with a 60 degree face towards the sand
shape = polygon
vertices = 0.16 %s  0.2 %s  0.2 0.07  0.18 0.07
velocity = -0.02 0
ramp_time = 0.05

[analysis]
pusher = wall.backstop

[output]
snapshot_shortening = 0.005
""" % (num(d), yg, num(b), num(b), num(b), num(b), num(b), num(b), num(b), num(b))
    if kind == "gate":
        return EXAMPLE_HEAD % "a wall motion that stops: a gate lifted out" + """\
; A release experiment: a 5 x 5 cm sand column held by a thin gate at
; its right, which is lifted along its own face at 5 m/s (a lab gate,
; not a quasi-static push) and rests after 6 cm of travel, above the sand;
; the column then collapses onto the base for the rest of the 0.2 s.

[run]
name = example_gate
end_time = 0.2

[domain]
xmin = 0.0
xmax = 0.2
ymin = 0.0
ymax = 0.14

[particles]
spacing = %s

[material.sand]
young = %s

[region.column]
material = sand
shape = box
box = %s 0.0575 %s 0.0575
marker_thickness = 0.005

[wall.base]
shape = box
box = 0 0.2 0 %s

[wall.left]
shape = box
box = 0 %s %s 0.07

[wall.gate]
shape = box
box = 0.0575 0.065 %s 0.07
velocity = 0 5
stop_travel = 0.06

[output]
snapshot_time = 0.05
""" % (num(d), yg, num(b), num(b), num(b), num(b), num(b), num(b))
    raise KeyError(kind)


# ------------------------------------------- syn-tectonic processes

PROCESSES = {
    "sedimentation": """
[process.sediment]
; syn-tectonic sedimentation: every 1 cm of shortening, from 1 cm on,
; the lows (foreland, piggy-back basins) are filled up to 2.5 cm below
; the wedge's highest point (the base level rises as the wedge grows)
; with new quartz sand of marker 20, at rest in its geostatic state
; (src/process/process_sedimentation.c)
kind = sedimentation
material = quartz_sand
marker = 20
every = shortening
start = 0.01
interval = 0.01
surface = fill_lows
margin = 0.025
""",
    "erosion": """
[process.erode]
; syn-tectonic erosion: every 1 cm of shortening, from 1 cm on, the sand
; above 6.5 cm (about the height the wedge's crest passes by 3 cm of
; shortening) is removed (src/process/process_erosion.c)
kind = erosion
every = shortening
start = 0.01
interval = 0.01
surface = flat
level = 0.065
""",
}


def shortening_process(kind, res):
    """The shortening benchmark (layer_box 'shortening') with a timed
    process of the push stage: syn-tectonic sedimentation or erosion
    (docs/scenes.md, processes)."""
    base = layer_box("shortening", False, res)
    name = "shortening_%s_%s" % (kind, res.name)
    base = base.replace("name = shortening_%s\n" % res.name, "name = %s\n" % name, 1)
    head = ("; The shortening benchmark with syn-tectonic %s (issue 27): the\n"
            "; same sand box, walls and push as shortening_%s.ini, and the process\n"
            "; section at the end. series.csv carries the particle ledger.\n" % (kind, res.name))
    return head + base + PROCESSES[kind]


# ---------------------------------------------------------------- the table

def _families():
    s = OrderedDict()
    for res in (QUICK, PAPER):
        for kind in (1, 2, 3):
            for angle in (15, 30, 75):
                for weak in (False, True):
                    s["backstop_type%d_%d%s_%s" % (kind, angle, "_weak" if weak else "", res.name)] = \
                        (backstop, (kind, angle, weak, res))
        s["spoint_%s" % res.name] = (spoint, (False, False, res))
        s["spoint_long_%s" % res.name] = (spoint, (True, False, res))
        s["spoint_long_weak_%s" % res.name] = (spoint, (True, True, res))
        s["shortening_%s" % res.name] = (layer_box, ("shortening", False, res))
        s["taper_sand_%s" % res.name] = (layer_box, ("taper_sand", False, res))
        s["taper_weak_%s" % res.name] = (layer_box, ("taper_weak", False, res))
        s["taper_weak_long_%s" % res.name] = (layer_box, ("taper_weak", True, res))
        s["stable_wedge_%s" % res.name] = (stable_wedge, (res,))
        s["slope_%s" % res.name] = (slope, (False, res))
        s["slope_ramp_%s" % res.name] = (slope, (True, res))
        s["extension_%s" % res.name] = (extension, (False, res))
        s["extension_sheet_%s" % res.name] = (extension, (True, res))
        s["rotating_backstop_%s" % res.name] = (rotating_backstop, (res,))
    for kind in ("sedimentation", "erosion"):
        for res in (QUICK, PAPER):
            s["shortening_%s_%s" % (kind, res.name)] = (shortening_process, (kind, res))
    for kind in ("regions", "walls", "gate"):
        s["example_%s" % kind] = (example, (kind,))
    s["backstop_type2_15_heel_quick"] = (lambda: backstop(2, 15, False, QUICK, heel=True), ())
    s["backstop_type2_30_filled_quick"] = (lambda: backstop(2, 30, False, QUICK, filled=True), ())
    return OrderedDict(sorted(s.items()))


SCENES = _families()


def names():
    """Every scene name (the file name without .ini), sorted."""
    return list(SCENES)


def render(name):
    """The text of config/NAME.ini (KeyError: not a generated scene)."""
    if name.endswith(".ini"):
        name = name[:-4]
    fn, args = SCENES[name]
    return fn(*args)


def twin(name):
    """The other resolution's scene of NAME, or None."""
    for a, b in (("_quick", "_paper"), ("_paper", "_quick")):
        if name.endswith(a):
            other = name[: -len(a)] + b
            return other if other in SCENES else None
    return None


def write_all(directory, only=None):
    """Writes the scenes (all, or the names in `only`) into `directory`;
    returns [(path, changed)] where changed says the file was missing or
    different."""
    out = []
    for name in (only or names()):
        text = render(name)
        path = os.path.join(directory, name + ".ini")
        old = None
        if os.path.exists(path):
            with open(path) as fh:
                old = fh.read()
        if old != text:
            with open(path, "w") as fh:
                fh.write(text)
        out.append((path, old != text))
    return out


def compare(directory):
    """[(name, problem)] for every generated scene that is missing from or
    differs in `directory`, and every .ini there that no family writes."""
    bad = []
    for name in names():
        path = os.path.join(directory, name + ".ini")
        if not os.path.exists(path):
            bad.append((name, "missing"))
            continue
        with open(path) as fh:
            old = fh.read()
        new = render(name)
        if old != new:
            a, b = old.splitlines(), new.splitlines()
            k = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
            bad.append((name, "differs from line %d: %r (file) / %r (generated)"
                        % (k + 1, a[k] if k < len(a) else None, b[k] if k < len(b) else None)))
    known = set(names())
    for f in sorted(os.listdir(directory)):
        if f.endswith(".ini") and f[:-4] not in known:
            bad.append((f[:-4], "not written by sandsph.scenes"))
    return bad
