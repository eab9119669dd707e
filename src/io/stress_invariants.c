/* Stress invariants written with every snapshot: the pressure, von
 * Mises stress and the direction of the most compressive principal
 * stress (io/output.h). */
#include <math.h>

#include "sandsph/io/output.h"

void output_stress_derived(const double s[6], double *pressure,
                           double *von_mises, double sigma1[3]) {
  double p = (s[S_XX] + s[S_YY] + s[S_ZZ]) / 3.0;
  double dx = s[S_XX] - p, dy = s[S_YY] - p, dz = s[S_ZZ] - p;
  double j2 = 0.5 * (dx * dx + dy * dy + dz * dz) + s[S_XY] * s[S_XY] +
              s[S_YZ] * s[S_YZ] + s[S_XZ] * s[S_XZ];
  *pressure = p;
  *von_mises = sqrt(3.0 * j2);
  /* In-plane eigenvector of the most negative eigenvalue c - r of
   * [[sxx, sxy], [sxy, syy]] (c = (sxx+syy)/2, a = (sxx-syy)/2, b = sxy,
   * r = hypot(a, b)): orthogonal to the larger row of S - (c - r) I, which
   * is [a + r, b] when a >= 0 and [b, r - a] otherwise (no cancellation;
   * axis-aligned stresses give exact axis vectors). */
  double a = 0.5 * (s[S_XX] - s[S_YY]), b = s[S_XY], r = hypot(a, b);
  double ex, ey;
  if (a >= 0.0) {
    ex = -b;
    ey = a + r;
  } else {
    ex = r - a;
    ey = -b;
  }
  double norm = hypot(ex, ey);
  if (!(norm > 0.0)) { /* isotropic in-plane stress: any direction */
    ex = 0.0;
    ey = 1.0;
  } else {
    ex /= norm;
    ey /= norm;
  }
  if (ey < 0.0 || (ey == 0.0 && ex < 0.0)) {
    ex = -ex;
    ey = -ey;
  }
  ex += 0.0; /* no negative zero */
  ey += 0.0;
  sigma1[0] = ex;
  sigma1[1] = ey;
  sigma1[2] = 0.0;
}

