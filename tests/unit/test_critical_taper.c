/* Unit test of the Dahlen (1984) exact critical taper (src/analytic/critical_taper.c):
 * published values, the Dahlen equation itself (with an independent
 * bracketing solve on alpha), monotonicity in beta, rejection of phi_b > phi. */
#include <math.h>
#include <stdio.h>

#include "sandsph/analytic/critical_taper.h"

static int failures = 0;
static const double deg = M_PI / 180.0;

static void check(int ok, const char *what, double value, double tol) {
  printf("  [%s] %-56s %.3e (tol %.1e)\n", ok ? "ok" : "FAIL", what, value,
         tol);
  if (!ok) failures++;
}
#define CHECK_LE(what, value, tol)             \
  do {                                         \
    const double v_ = (value), t_ = (tol);     \
    check(v_ <= t_ && v_ == v_, what, v_, t_); \
  } while (0)

/* Dahlen: alpha + beta - Psi_b + Psi_0(alpha) (radians); root 0 = principal
 * arcsin, 1 = supplementary, for Psi_b (rb) and Psi_0 (r0). */
static double dahlen(double phi, double phib, double beta, double alpha,
                     int rb, int r0) {
  const double f = phi * deg, fb = phib * deg, a = alpha * deg;
  const double ab = asin(sin(fb) / sin(f));
  double x = sin(a) / sin(f);
  if (x > 1.0) x = 1.0;
  if (x < -1.0) x = -1.0;
  const double a0 = asin(x);
  const double psib = rb ? 0.5 * M_PI - 0.5 * ab - 0.5 * fb : 0.5 * ab - 0.5 * fb;
  const double psi0 = r0 ? 0.5 * M_PI - 0.5 * a0 - 0.5 * a : 0.5 * a0 - 0.5 * a;
  return a + beta * deg - psib + psi0;
}

/* Independent solve: scan alpha in (-phi, phi) for sign changes of the
 * Dahlen residual with the given roots, bisect each; returns the count. */
static int bracket_roots(double phi, double phib, double beta, int rb, int r0,
                         double *roots, int maxr) {
  const int n = 20000;
  int nr = 0;
  double a0 = -phi, f0 = dahlen(phi, phib, beta, a0, rb, r0);
  for (int i = 1; i <= n && nr < maxr; i++) {
    const double a1 = -phi + 2.0 * phi * i / n;
    const double f1 = dahlen(phi, phib, beta, a1, rb, r0);
    if (f0 == 0.0) {
      roots[nr++] = a0;
    } else if (f0 * f1 < 0.0) {
      double lo = a0, hi = a1, flo = f0;
      for (int it = 0; it < 200; it++) {
        const double m = 0.5 * (lo + hi), fm = dahlen(phi, phib, beta, m, rb, r0);
        if (flo * fm <= 0.0) {
          hi = m;
        } else {
          lo = m;
          flo = fm;
        }
      }
      roots[nr++] = 0.5 * (lo + hi);
    }
    a0 = a1;
    f0 = f1;
  }
  return nr;
}

/* min branch: principal roots; max branch: supplementary Psi_b, the Psi_0
 * root that fits (reported). Returns |residual| in radians. */
static double residual(double phi, double phib, double beta, double alpha,
                       int maxbranch, int *root0) {
  if (!maxbranch) {
    *root0 = 0;
    return fabs(dahlen(phi, phib, beta, alpha, 0, 0));
  }
  const double r0 = fabs(dahlen(phi, phib, beta, alpha, 1, 0));
  const double r1 = fabs(dahlen(phi, phib, beta, alpha, 1, 1));
  *root0 = r1 < r0;
  return fmin(r0, r1);
}

/* Cross-check against the bracketing solve: the closest root found. */
static double bracket_diff(double phi, double phib, double beta, double alpha,
                           int maxbranch) {
  double roots[8], best = INFINITY;
  for (int r0 = 0; r0 < 2; r0++) {
    if (!maxbranch && r0) break;
    const int nr = bracket_roots(phi, phib, beta, maxbranch, r0, roots, 8);
    for (int i = 0; i < nr; i++) best = fmin(best, fabs(roots[i] - alpha));
  }
  return best;
}

int main(void) {
  const double phi = 32.0;
  const double phibs[3] = {25.3, 19.0, 14.0};
  const double pub[3][2] = {{9.77, 30.05}, {6.52, 31.99}, {4.55, 30.13}};

  printf("published values, phi = 32, beta = 0 (docs/results.md)\n");
  for (int i = 0; i < 3; i++) {
    double amin = NAN, amax = NAN;
    const int rc = critical_taper(phi, phibs[i], 0.0, &amin, &amax);
    int r0min, r0max;
    const double resmin = residual(phi, phibs[i], 0.0, amin, 0, &r0min);
    const double resmax = residual(phi, phibs[i], 0.0, amax, 1, &r0max);
    printf(" phi_b = %.1f: rc = %d, alpha_min = %.5f (pub %.2f), alpha_max = "
           "%.5f (pub %.2f, Psi_0 root: %s)\n",
           phibs[i], rc, amin, pub[i][0], amax, pub[i][1],
           r0max ? "supplementary" : "principal");
    check(rc == 0, "return code", rc, 0);
    CHECK_LE("|alpha_min - published| (deg)", fabs(amin - pub[i][0]), 0.05);
    CHECK_LE("|alpha_max - published| (deg)", fabs(amax - pub[i][1]), 0.05);
    CHECK_LE("Dahlen residual, min branch (rad)", resmin, 1e-9);
    CHECK_LE("Dahlen residual, max branch (rad)", resmax, 1e-9);
    CHECK_LE("|alpha_min - bracketing solve| (deg)",
             bracket_diff(phi, phibs[i], 0.0, amin, 0), 1e-9);
    CHECK_LE("|alpha_max - bracketing solve| (deg)",
             bracket_diff(phi, phibs[i], 0.0, amax, 1), 1e-9);
  }

  printf("beta = -5 ... 20 deg (step 0.5) for each phi_b\n");
  for (int i = 0; i < 3; i++) {
    double prev = INFINITY, worst = 0.0, worst_br = 0.0, rise = -INFINITY;
    int bad = 0, nonmono = 0;
    for (int j = 0; j <= 50; j++) {
      const double beta = -5.0 + 0.5 * j;
      double amin, amax;
      int r;
      if (critical_taper(phi, phibs[i], beta, &amin, &amax) != 0 ||
          !(amin < amax) || fabs(amin) > phi || fabs(amax) > phi) {
        bad++;
        continue;
      }
      worst = fmax(worst, residual(phi, phibs[i], beta, amin, 0, &r));
      worst = fmax(worst, residual(phi, phibs[i], beta, amax, 1, &r));
      worst_br = fmax(worst_br, bracket_diff(phi, phibs[i], beta, amin, 0));
      worst_br = fmax(worst_br, bracket_diff(phi, phibs[i], beta, amax, 1));
      if (!(amin < prev)) nonmono++;
      rise = fmax(rise, amin - prev);
      prev = amin;
      if (j % 10 == 0) {
        const double sf = sin(phi * deg);
        const double small = (beta * deg + tan(phibs[i] * deg)) * (1.0 - sf) /
                                 (1.0 + sf) / deg - beta;
        printf(" phi_b = %.1f beta = %5.1f: alpha_min = %8.4f alpha_max = "
               "%8.4f (small-angle alpha_min %7.4f)\n",
               phibs[i], beta, amin, amax, small);
      }
    }
    check(bad == 0, "solutions exist, alpha_min < alpha_max, |alpha| <= phi "
          "(#bad)", bad, 0);
    CHECK_LE("max Dahlen residual over beta (rad)", worst, 1e-9);
    CHECK_LE("max |alpha - bracketing solve| over beta (deg)", worst_br, 1e-9);
    check(nonmono == 0, "alpha_min strictly decreasing in beta (#violations)",
          nonmono, 0);
  }

  printf("limits\n");
  double amin = 0.0, amax = 0.0;
  int rc = critical_taper(phi, 33.0, 0.0, &amin, &amax);
  check(rc != 0, "phi_b > phi rejected (rc)", rc, 1);
  rc = critical_taper(0.0, 0.0, 0.0, &amin, &amax);
  check(rc != 0, "phi = 0 rejected (rc)", rc, 1);
  rc = critical_taper(phi, phi, 0.0, &amin, &amax);
  printf(" phi_b = phi: rc = %d, alpha_min = %.6f, alpha_max = %.6f\n", rc, amin,
         amax);
  check(rc == 0 && fabs(amin - amax) < 1e-9,
        "phi_b = phi: branches meet, |alpha_max - alpha_min| (deg)",
        fabs(amax - amin), 1e-9);
  rc = critical_taper(phi, 0.0, 0.0, &amin, &amax);
  printf(" phi_b = 0, beta = 0: rc = %d, alpha_min = %.6f, alpha_max = %.6f\n",
         rc, amin, amax);
  check(rc == 0 && fabs(amin) < 1e-12, "phi_b = 0, beta = 0: alpha_min = 0",
        fabs(amin), 1e-12);

  if (failures) {
    printf("test_critical_taper: %d check(s) FAILED\n", failures);
    return 1;
  }
  printf("test_critical_taper: all checks passed\n");
  return 0;
}
