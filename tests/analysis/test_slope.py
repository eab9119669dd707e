"""Surface slope measurement (sandsph.analysis.wedges) on synthetic
wedges of particles on a lattice: the robust slope of a single wedge of
10, 20 and 30 degrees within 0.3 deg (2.5 mm lattice with a 20 cm wedge,
1.25 mm with a 15 cm one, two lattice phases), a protruding thrust
sheet (a bump 2-3 spacings high, 1.5-2 cm long, at three places on the
flank) changes it by less than 1 deg, the tilt correction, the toe, and a
doubly vergent wedge (prowedge and retrowedge) within 0.3 deg; the
tilting-table basal friction on a synthetic ramp within 0.05 deg.
The mean slopes (the toe-crest chords, alpha_mean, alpha_p_mean,
alpha_r_mean) on the same plane flanks within one spacing of height over
the chord's run (the column tops lie within d/2 of the surface at either
end), and on a convex retro flank against a backstop, where the 20-80 %
fit and the chord differ by design, each against its own known answer.
The toe tangents (alpha_tangent, ...: the steepest line from the toe bin
to a bin at least a quarter of the run away): on the plane flanks never
below the chord and within 4 d / run of the true slope (a column top
within d/2 at each end of a quarter-run lever); on the convex retro flank
the 35 deg face next to the backstop, within d over that face's run. A
partial column of a few low particles squeezed against the backstop does
not become the retro flank's end (surface.envelope drops such an end bin)."""
import time

import numpy as np

import synth
from sandsph.analysis import basal_friction, line_fits, surface, wedges

rep = synth.Report("slope")
t0 = time.time()
WALL = 0.3575
for d, length in ((0.0025, 0.20), (0.00125, 0.15)):
    for alpha in (10.0, 20.0, 30.0):
        errs, changes, chord, tangent = [], [], [], []
        for phase in (0.0, 0.53):
            L = length + phase * d
            x, y, y0 = synth.single_wedge_particles(alpha, d, wall=WALL, length=L)
            r = wedges.single_wedge(x, y, d, y0, WALL)
            errs.append(r["taper"] - alpha)
            run = r["crest_x"] - r["toe_x"]
            chord.append((r["taper_mean"] - alpha, np.degrees(d / run)))
            tangent.append((r["taper_tangent"] - alpha, r["taper_tangent"] - r["taper_mean"],
                            np.degrees(4 * d / run)))
            xt = WALL - L
            for frac in (0.3, 0.5, 0.7):
                for h, bl in ((0.005, 0.015), (0.0075, 0.02)):
                    xb, yb, _ = synth.single_wedge_particles(
                        alpha, d, wall=WALL, length=L,
                        bump=(xt + frac * L - bl / 2, xt + frac * L + bl / 2, h))
                    rb = wedges.single_wedge(xb, yb, d, y0, WALL)
                    changes.append(rb["taper"] - r["taper"])
        e, c = np.abs(errs).max(), np.abs(changes).max()
        rep.check(e <= 0.3, "spacing %g mm, %g deg wedge %g cm long: max error %.3f deg over 2 lattice phases"
                  % (1e3 * d, alpha, 100 * length, e))
        rep.check(c < 1.0, "spacing %g mm, %g deg: a protruding thrust sheet changes the slope by at most %.3f deg (%d cases)"
                  % (1e3 * d, alpha, c, len(changes)))
        rep.check(all(abs(e) <= t for e, t in chord),
                  "spacing %g mm, %g deg: toe-crest chord errors %s deg (bounds d / run: %s)"
                  % (1e3 * d, alpha, ", ".join("%.3f" % e for e, _ in chord),
                     ", ".join("%.2f" % t for _, t in chord)))
        rep.check(all(abs(e) <= t and above >= -1e-9 for e, above, t in tangent),
                  "spacing %g mm, %g deg: toe tangent errors %s deg (bounds 4 d / run: %s), "
                  "never below the chord" % (1e3 * d, alpha, ", ".join("%.3f" % e for e, _, _ in tangent),
                                             ", ".join("%.2f" % t for _, _, t in tangent)))

# the toe where the wedge meets the layer top, the tilt correction
d = 0.00125
x, y, y0 = synth.single_wedge_particles(15.0, d, wall=WALL, length=0.15)
r = wedges.single_wedge(x, y, d, y0, WALL, tilt=5.0)
rep.check(abs(r["toe_fit_x"] - (WALL - 0.15)) < 2 * d,
          "geometric toe at %.4f m (true %.4f), threshold toe %.4f m" % (r["toe_fit_x"], WALL - 0.15, r["toe_x"]))
rep.check(abs(r["alpha"] - (r["taper"] - 5.0)) < 1e-12 and abs(r["taper"] - 15) < 0.3,
          "tilt 5: taper %.3f, alpha = taper - tilt = %.3f" % (r["taper"], r["alpha"]))
rep.check(abs(r["height"] - 0.15 * np.tan(np.radians(15))) < 1.5 * d,
          "wedge height %.4f m (true %.4f)" % (r["height"], 0.15 * np.tan(np.radians(15))))

# doubly vergent
for d in (0.0025, 0.00125):
    for ap, arr in ((20.0, 30.0), (8.0, 28.0)):
        x, y, y0 = synth.doubly_vergent_particles(ap, arr, d)
        r = wedges.doubly_vergent(x, y, d, y0)
        tp = np.degrees(d / abs(r["crest_x"] - r["toe_p_x"]))
        tr = np.degrees(d / abs(r["toe_r_x"] - r["crest_x"]))
        rep.check(abs(r["alpha_p_mean"] - ap) <= tp and abs(r["alpha_r_mean"] - arr) <= tr,
                  "doubly vergent, spacing %g mm: chords alpha_p_mean %.3f (%g, within %.2f), "
                  "alpha_r_mean %.3f (%g, within %.2f)"
                  % (1e3 * d, r["alpha_p_mean"], ap, tp, r["alpha_r_mean"], arr, tr))
        rep.check(abs(r["alpha_p"] - ap) <= 0.3 and abs(r["alpha_r"] - arr) <= 0.3,
                  "doubly vergent, spacing %g mm: alpha_p %.3f (%g), alpha_r %.3f (%g), crest x %.3f, height %.4f"
                  % (1e3 * d, r["alpha_p"], ap, r["alpha_r"], arr, r["crest_x"], r["height"]))
# a broad flat crest (a pop-up top 11 cm wide) and a retro flank cut off by
# the backstop 2 cm above the layer top, the double S-point at 30 cm
for d in (0.0025, 0.00125):
    X, Y = synth.lattice(0.0075, 0.4075, 0.0075, 0.2, d)
    y0, H, ap, arr, c0, c1 = 0.0425, 0.05, 20.0, 31.0, 0.25, 0.36
    top = np.minimum.reduce([y0 + H - (c0 - X) * np.tan(np.radians(ap)), np.full_like(X, y0 + H),
                             y0 + H - (X - c1) * np.tan(np.radians(arr))])
    keep = Y < np.maximum(top, y0)
    r = wedges.doubly_vergent(X[keep], Y[keep], d, y0, x_max=0.4075)
    rep.check(abs(r["alpha_p"] - ap) <= 0.5 and abs(r["alpha_r"] - arr) <= 0.5 and r["retro_reached_end"],
              "flat crest 11 cm wide, retro flank cut by the backstop at %.1f cm, spacing %g mm: "
              "alpha_p %.3f (%g), alpha_r %.3f (%g) within 0.5 deg"
              % (100 * (y0 + H - (0.4075 - c1) * np.tan(np.radians(arr)) - y0), 1e3 * d,
                 r["alpha_p"], ap, r["alpha_r"], arr))
    # the chords run from each toe end to the crest's edge on its side
    # (not the highest bin somewhere on the 11 cm top)
    tp = np.degrees(d / abs(c0 - r["toe_p_x"]))
    tr = np.degrees(d / abs(r["toe_r_x"] - c1))
    rep.check(abs(r["alpha_p_mean"] - ap) <= tp + 0.2 and abs(r["alpha_r_mean"] - arr) <= tr + 0.2,
              "flat crest, spacing %g mm: chords alpha_p_mean %.3f (%g, within %.2f), alpha_r_mean "
              "%.3f (%g, within %.2f)" % (1e3 * d, r["alpha_p_mean"], ap, tp + 0.2,
                                          r["alpha_r_mean"], arr, tr + 0.2))
    # a few particles squeezed into a partial column against the backstop,
    # low down (the 0.83 mm double S-point at 30 cm): not the flank's end
    # (the flank without its last column, then 3 particles low in that column)
    xl = X[keep].max()
    k2 = keep & (X < xl - 0.5 * d)
    r = wedges.doubly_vergent(X[k2], Y[k2], d, y0, x_max=0.4075)
    Xs = np.r_[X[k2], np.full(3, xl)]
    Ys = np.r_[Y[k2], y0 + d * np.arange(3.0)]
    rs = wedges.doubly_vergent(Xs, Ys, d, y0, x_max=0.4075)
    rep.check(all(abs(rs[k] - r[k]) < 1e-9 for k in ("alpha_r", "alpha_r_mean", "alpha_r_tangent",
                                                      "toe_r_x")) and xl < 0.4075,
              "flat crest, spacing %g mm: a partial column of 3 low particles at the backstop "
              "changes no retro reading (chord %.3f / %.3f, tangent %.3f / %.3f)"
              % (1e3 * d, rs["alpha_r_mean"], r["alpha_r_mean"], rs["alpha_r_tangent"],
                 r["alpha_r_tangent"]))
# a convex retro flank against a backstop (the weak-base double S-point at
# 30 cm): 15 deg from the crest for 4 cm, then 35 deg down to the wall,
# which cuts it above the layer. The 20-80 % height window lies mostly on
# the steep lower part; the chord is the drop over the run.
for d in (0.0025, 0.00125):
    X, Y = synth.lattice(0.0075, 0.4075, 0.0075, 0.2, d)
    y0, H, c, xk, xw = 0.0425, 0.05, 0.30, 0.36, 0.395
    t15, t35 = np.tan(np.radians(15.0)), np.tan(np.radians(35.0))
    yk = y0 + H - (xk - c) * t15
    top = np.minimum.reduce([y0 + H - (c - X) * np.tan(np.radians(10.0)),
                             y0 + H - np.clip(X - c, 0, None) * t15,
                             np.where(X > xk, yk - (X - xk) * t35, np.inf)])
    keep = (Y < np.maximum(top, y0)) & (X < xw)
    r = wedges.doubly_vergent(X[keep], Y[keep], d, y0, x_max=xw)
    x_end = r["toe_r_x"]
    y_end = yk - (x_end - xk) * t35
    # the chord's upper end: the crest's edge, where the surface comes
    # within a spacing of the crest height (on the 15 deg part)
    xe = c + d / t15
    want = np.degrees(np.arctan2(y0 + H - d - y_end, x_end - xe))
    tr = np.degrees(d / (x_end - xe))
    # heights 0.2-0.8 H: the fit window's lower part (below yk) is the 35 deg
    # face, its upper part the 15 deg one; the line through both lies between
    fit_lo, fit_hi = 15.0, 35.0
    rep.check(abs(r["alpha_r_mean"] - want) <= tr and fit_lo < r["alpha_r"] < fit_hi
              and r["alpha_r"] - r["alpha_r_mean"] > 3.0 and r["retro_reached_end"],
              "convex retro flank (15 then 35 deg), cut by the backstop %.1f cm above the layer, "
              "spacing %g mm: chord %.2f (true %.2f, within %.2f), 20-80 %% fit %.2f (between %g "
              "and %g, > chord + 3)" % (100 * (y_end - y0), 1e3 * d, r["alpha_r_mean"], want, tr,
                                        r["alpha_r"], fit_lo, fit_hi))
    # the toe tangent is the 35 deg face from the wall to the kink (it spans
    # more than a quarter of the run), within d over that face's run
    tt = np.degrees(d / (x_end - xk))
    rep.check(abs(r["alpha_r_tangent"] - 35.0) <= tt,
              "convex retro flank, spacing %g mm: toe tangent %.2f (35, within %.2f)"
              % (1e3 * d, r["alpha_r_tangent"], tt))
# the raw envelope: one bin per lattice column, its top the highest particle + d/2
xs, ts = surface.column_tops(X[keep], Y[keep], d, xmin=X[keep].min() - 0.5 * d)
cols = np.unique(np.round(X[keep] / d, 6))
top = np.array([Y[keep][np.isclose(X[keep] / d, c)].max() for c in cols]) + 0.5 * d
rep.check(len(xs) == len(cols) and np.allclose(ts, top),
          "column_tops: %d bins, one per lattice column, tops = highest particle + d/2" % len(xs))
a, b, w = line_fits.robust_line(np.arange(20.0), 2 * np.arange(20.0) + np.r_[np.zeros(15), 50 * np.ones(5)])
rep.check(abs(a - 2) < 1e-9 and w[-5:].sum() == 0, "robust_line rejects 25 %% outliers (slope %.6f)" % a)
# tilting table: T/N follows tan(alpha) to the strength, stays there while
# the base is loaded, then the flow sheds its stress; wave noise of 1.2 deg
# on a few static snapshots must not be taken for the onset
rng = np.random.default_rng(3)
alpha = np.arange(0.0, 48.0, 0.2)
lim = 27.8
ang = np.minimum(alpha, lim) + np.where(rng.random(len(alpha)) < 0.05, rng.choice([-1.2, 1.2], len(alpha)), 0.0)
n_ref = 500.0 * np.cos(np.radians(alpha))
N = n_ref * np.where(alpha > lim + 5, np.exp(-(alpha - lim - 5) / 1.5), 1.0)
T = N * np.tan(np.radians(ang))
fb, onset, n = basal_friction.tilt_ramp_friction(alpha, N, T, n_ref)
rep.check(abs(fb - lim) < 0.05 and lim + 1.0 <= onset <= lim + 1.4 and n >= 15,
          "tilting table: limit %.3f deg (true %g), onset at alpha %.2f, %d sliding snapshots" % (fb, lim, onset, n))
fb, onset, n = basal_friction.tilt_ramp_friction(alpha[alpha < 20], N[alpha < 20], T[alpha < 20], n_ref[alpha < 20])
rep.check(np.isnan(fb) and n == 0, "tilting table: a layer that never slid has no phi_b (%s)" % fb)
print("slope: %.1f s" % (time.time() - t0))
rep.finish()
