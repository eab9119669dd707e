"""sandsph.critical_taper: Dahlen (1984) exact critical taper against the
published values (phi = 32, beta = 0: phi_b = 25.3 -> 9.77 / 30.05, 19 ->
6.52 / 31.99, 14 -> 4.55 / 30.13, within 0.05 deg), Dahlen's relations
themselves over beta = -5..20 (both branches), an independent bisection
of the minimum branch, Psi_b = 14.23 and the Roscoe/Arthur/Coulomb angles."""
import math

import synth
import sandsph.critical_taper as ct

rep = synth.Report("critical-taper")
pub = {25.3: (9.77, 30.05), 19.0: (6.52, 31.99), 14.0: (4.55, 30.13)}
for pb, (lo, hi) in pub.items():
    amin, amax = ct.critical_taper(32.0, pb, 0.0)
    rep.check(abs(amin - lo) <= 0.05 and abs(amax - hi) <= 0.05,
              "phi_b = %g: alpha_min %.3f (pub %.2f), alpha_max %.3f (pub %.2f)" % (pb, amin, lo, amax, hi))


def bisect_min(phi, phib, beta):
    """Independent solve of the minimum branch: principal roots, bisection
    of alpha + beta - Psi_b + Psi_0(alpha) on (-phi, phi)."""
    f = lambda a: a + beta - ct.psi_b(phi, phib, "min") + ct.psi_0(phi, a, 0)
    lo, hi = -phi + 1e-9, phi - 1e-9
    flo = f(lo)
    for _ in range(200):
        m = 0.5 * (lo + hi)
        fm = f(m)
        if (fm > 0) == (flo > 0):
            lo, flo = m, fm
        else:
            hi = m
    return 0.5 * (lo + hi)


worst_res, worst_bis, mono = 0.0, 0.0, True
for pb in (25.3, 19.0, 14.0, 10.0):
    prev = math.inf
    for i in range(51):
        beta = -5.0 + 0.5 * i
        amin, amax = ct.critical_taper(32.0, pb, beta)
        worst_res = max(worst_res, ct.dahlen_residual(32.0, pb, beta, amin, "min"),
                        ct.dahlen_residual(32.0, pb, beta, amax, "max"))
        worst_bis = max(worst_bis, abs(bisect_min(32.0, pb, beta) - amin))
        mono &= amin < prev
        prev = amin
rep.check(worst_res < 1e-9, "Dahlen residual over beta = -5..20, both branches: %.2e deg" % worst_res)
rep.check(worst_bis < 1e-7, "minimum branch = independent bisection: %.2e deg" % worst_bis)
rep.check(mono, "alpha_min decreases with beta")
rep.check(abs(ct.psi_b(32.0, 25.3) - 14.23) < 0.005, "Psi_b(32, 25.3) = %.3f (paper 14.23)" % ct.psi_b(32.0, 25.3))
th = ct.thrust_angles(32.0, 0.0)
rep.check(abs(th["roscoe"] - 45) < 1e-12 and abs(th["arthur"] - 37) < 1e-12 and abs(th["coulomb"] - 29) < 1e-12,
          "Roscoe/Arthur/Coulomb (phi 32, psi 0) = %(roscoe)g/%(arthur)g/%(coulomb)g" % th)
th = ct.thrust_angles(32.0, 11.0)
rep.check(abs(th["roscoe"] - 39.5) < 1e-12 and abs(th["arthur"] - 34.25) < 1e-12,
          "Roscoe/Arthur with psi = 11: %(roscoe)g/%(arthur)g" % th)
dips = ct.thrust_dips(32.0, 0.0, 14.23)
rep.check(abs(dips["forward"]["arthur"] - 22.77) < 1e-9 and abs(dips["backward"]["arthur"] - 51.23) < 1e-9,
          "Arthur dips in the wedge: forward %.2f, backward %.2f" % (dips["forward"]["arthur"], dips["backward"]["arthur"]))
# the delivered material (docs/theory.md; measured in tests/physics/check_dp_match.py)
t = math.tan(math.radians(32.0))
for args, want in (((32.0, 0.0, "plane_strain"),
                    (math.degrees(math.asin(math.sqrt(3) * t / math.sqrt(3 + 4 * t * t))), 26.87)),
                   ((32.0, 32.0, "plane_strain"), (32.0, 32.0)),
                   ((32.0, 0.0, "plane_strain_flow"), (32.0, math.degrees(math.atan(math.sin(math.radians(32)))))),
                   ((32.0, 15.0, "plane_strain_flow"), (32.0, None))):
    pe, pb = ct.delivered_friction(*args)
    ok = abs(pe - want[0]) < 1e-9 and (want[1] is None or abs(pb - want[1]) < 0.005)
    rep.check(ok, "delivered friction %s: phi_eff %.4f, band %.3f (%s)" % (args, pe, pb, want))
try:
    ct.critical_taper(32.0, 33.0)
    rep.check(False, "phi_b > phi rejected")
except ValueError:
    rep.check(True, "phi_b > phi rejected")
rep.finish()
