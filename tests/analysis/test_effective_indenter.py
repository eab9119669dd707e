"""Effective indenter (tools/sandsph_analysis.py effective_indenter, paper
Fig. 18) on synthetic displacement fields: a 3.5 cm layer pushed by a
rigid indenter (wall particles) whose face is type I (rising from the base
at A) or type II (overhanging, foot at the back). Sand in a wedge whose
front rises from the base at theta moves with the indenter (+-5 % noise);
the rest creeps (up to 40 % of the push) and a detached rigid block 10 cm
ahead moves with the indenter too. The measured front inclination must be
within 2 deg of theta, the face angle A when no sand sticks, the area
within 15 % of the wedge's, and the detached block must not count."""
import math

import numpy as np

import synth
import sandsph_analysis as sa

rep = synth.Report("effective-indenter")
rng = np.random.default_rng(3)
B, TOP, D = 0.0075, 0.0425, 0.0025
H = TOP - B
XT = 0.45            # indenter tip (type I: toe on the base; type II: at the top)
PUSH = np.array([-0.005, 0.0])


def case(kind, face, theta):
    X, Y = synth.lattice(0.0075, 0.70, B, TOP, D)
    t = 1.0 / math.tan(math.radians(face))
    if kind == "I":      # face from (XT, B) up to (XT + H t, TOP); the indenter lies behind it
        face_x = XT + (Y - B) * t
    else:                # overhang: tip at (XT, TOP), foot at (XT + H t, B)
        face_x = XT + (TOP - Y) * t
    wall = X > face_x + 0.5 * D
    soil = X < face_x - 0.5 * D
    keep = wall | soil
    X, Y, wall, soil, face_x = X[keep], Y[keep], wall[keep], soil[keep], face_x[keep]
    # the sticking wedge: front from (x_f, B) at theta, up to the point where it meets the face
    if theta is None:
        stuck = np.zeros(len(X), bool)
        area = 0.0
    else:
        x_top_front = XT if kind == "II" else XT + H * t
        x_f = x_top_front - H / math.tan(math.radians(theta))
        front = x_f + (Y - B) / math.tan(math.radians(theta))
        stuck = soil & (X > front)
        area = stuck.sum() * D * D
    block = soil & (X > 0.25) & (X < 0.28) & (Y < B + 0.02)
    disp = np.zeros((len(X), 2))
    disp[wall] = PUSH
    creep = rng.uniform(0.0, 0.4, len(X))[:, None] * PUSH
    disp[soil] = creep[soil]
    rigid = stuck | block
    disp[rigid] = PUSH * (1 + 0.05 * rng.standard_normal((rigid.sum(), 1)))
    pa = np.c_[X, Y]
    pb = pa + disp
    e = sa.effective_indenter(pa, pb, soil, wall, D, B, TOP)
    expect = face if theta is None else theta
    if kind == "II" and theta is None:
        expect = 180.0 - face
    err = abs(e["angle"] - expect)
    print("effective indenter: type %s %g deg, theta %s: angle %.2f (expected %.2f), area %.2f cm2 "
          "(expected %.2f), block particles counted %d"
          % (kind, face, theta, e["angle"], expect, 1e4 * e["area"], 1e4 * area,
             int((e["mask"] & block).sum())))
    rep.check(err <= 2.0, "type %s %g deg, theta %s: angle %.2f within 2 deg of %.2f"
              % (kind, face, theta, e["angle"], expect))
    if theta is not None:
        rep.check(abs(e["area"] - area) <= 0.15 * area, "type %s %g deg, theta %s: area %.2f cm2 "
                  "within 15 %% of %.2f" % (kind, face, theta, 1e4 * e["area"], 1e4 * area))
    rep.check(not (e["mask"] & block).any(), "type %s %g deg, theta %s: the detached rigid block "
              "is not part of the effective indenter" % (kind, face, theta))


case("I", 30.0, None)     # type I 30: no sand sticks, the face itself
case("I", 75.0, 62.0)     # paper: type I 75 -> 62
case("II", 15.0, 70.0)    # paper: type II -> 70
case("II", 30.0, None)    # the bare overhang: 180 - A
case("II", 15.0, 40.0)
rep.finish()
