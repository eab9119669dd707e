/* The material-point operations of the SPH solver, written once for a
 * dimension D (issue 28 item 1: one source, two dimensions). No include
 * guard: an instance per inclusion, with
 *   MP_D    2 (plane strain) or 3
 *   MP_SFX  the suffix of the instance's names (material_point.h: 2d, 3d)
 *   MP_L    the lane type, default double; lane8 (core/lanes.h) for a loop
 *           over lanes, as sph/rates_lanes.h is written
 *   MP_M    its mask type, default int; lmask8 with lane8.
 * The dimension is a compile-time constant: loops over D unroll and the
 * 3-D terms are #if blocks, so no pair tests the dimension.
 *
 * Used by the 2-D solver (the D = 2 instance; a change here changes both
 * dimensions): sph/rates_lanes.h (mp_grad_pair, mp_vdotx,
 * mp_pair_stress, mp_viscosity, mp_artificial_pair, mp_momentum_pair and,
 * in the corrected scheme, mp_sym_apply and mp_hourglass, at W = 1 and on
 * lane8), sph/rates_internal.h (mp_bonet_lok, mp_trace),
 * sph/artificial_stress.c (mp_artificial_stress), time/advance_lanes.h
 * (mp_strain_spin, mp_jaumann, at W = 1 and on lane8); bit-identical to
 * the 2-D code they replaced (compare_builds). Checked by
 * tests/unit/test_material_point.c (the D = 2 instance against the
 * solver, the D = 3 one against rigid rotations, linear fields and the
 * Drucker-Prager element tests). What remains for issue 28 item 1: give
 * the pair record z, v_z, S_zz, S_yz, S_xz, the particles l[9], as[6]
 * and a z coordinate in the loops, and instantiate the rates and the
 * integrator for D = 3 beside D = 2. Not here: the pair geometry (x_ab,
 * r, the kernel), the wall-repulsion and soil-contact penalties of
 * rates_lanes.h (along x_ab, the same in any D) and the continuity /
 * acceleration finish beyond mp_trace (g, damping).
 *
 * Conventions (docs/theory.md): tension positive; x_ab = x_a - x_b,
 * dv = v_b - v_a, gradW = F(r) x_ab; l_ij = dv_i/dx_j stored as l[i][j];
 * stresses in the order of sig[6]: xx yy zz xy yz xz (S_XX .. S_XZ,
 * core/particles.h), tensor shear components; the spin increment w[3] in
 * the order of the shear components, w_xy w_yz w_xz, w_ij = dt (l_ij -
 * l_ji)/2. In 2-D only xx yy xy of the pair stress are used and w_yz =
 * w_xz = 0; sig_zz is carried by the constitutive update. */
#include <math.h>

#include "sandsph/core/lanes.h"
#include "sandsph/core/particles.h"

#ifndef SANDSPH_SPH_MATERIAL_POINT_SHARED
#define SANDSPH_SPH_MATERIAL_POINT_SHARED
/* sig[6] index of the tensor entry (i, j) */
static const int mp_idx[3][3] = {{S_XX, S_XY, S_XZ}, {S_XY, S_YY, S_YZ}, {S_XZ, S_YZ, S_ZZ}};
/* the components a D-dimensional pair sum uses, in sig order */
static const int mp_comp2[3] = {S_XX, S_YY, S_XY};
static const int mp_comp3[6] = {S_XX, S_YY, S_ZZ, S_XY, S_YZ, S_XZ};
/* Monaghan's viscosity constants of a call */
struct mp_av {
  double h, eta2, alpha, beta; /* eta2 = 0.01 h^2 */
};
#define MP_CAT_(a, b) a##_##b
#define MP_CAT(a, b) MP_CAT_(a, b)
#endif

#ifndef MP_L
#define MP_L double
#define MP_M int
#define MP_SCALAR_INSTANCE 1
#endif
#define MPFN(name) MP_CAT(name, MP_SFX)
#if MP_D == 2
#define MP_NC 3
#define MP_COMP mp_comp2
#elif MP_D == 3
#define MP_NC 6
#define MP_COMP mp_comp3
#else
#error "MP_D must be 2 or 3"
#endif

/* The velocity-gradient terms of neighbour b in the lanes `on`:
 * l += V_b dv (x) gradW, m -= V_b x_ab (x) gradW (m = sum V x_ba (x) gradW). */
static inline __attribute__((always_inline)) void
MPFN(mp_grad_pair)(MP_L l[MP_D][MP_D], MP_L m[MP_D][MP_D], const MP_M on, const MP_L Vj,
                   const MP_L dv[MP_D], const MP_L dx[MP_D], const MP_L gw[MP_D]) {
  for (int i = 0; i < MP_D; i++) /* l, then m: the 2-D loop's order (register use) */
    for (int j = 0; j < MP_D; j++) l[i][j] = lane_add_if(on, l[i][j], Vj * dv[i] * gw[j]);
  for (int i = 0; i < MP_D; i++)
    for (int j = 0; j < MP_D; j++) m[i][j] = lane_sub_if(on, m[i][j], Vj * dx[i] * gw[j]);
}

/* Bonet-Lok: l <- l M^-1 where |det M| > 0.25 (the 2-D code's guard, an
 * absolute threshold on the dimensionless M, = 1 for a full support);
 * elsewhere l stays uncorrected. Returns the lanes corrected. */
static inline __attribute__((always_inline)) MP_M
MPFN(mp_bonet_lok)(MP_L l[MP_D][MP_D], const MP_L m[MP_D][MP_D]) {
  MP_L inv[MP_D][MP_D];
#if MP_D == 2
  const MP_L det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
#else
  const MP_L c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
  const MP_L c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
  const MP_L c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  const MP_L det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
#endif
  const MP_M on = lane_gt(det, 0.25) | lane_lt(det, -0.25);
  if (!lane_any(on)) return on;
#if MP_D == 2
  inv[0][0] = m[1][1] / det; inv[0][1] = -m[0][1] / det;
  inv[1][0] = -m[1][0] / det; inv[1][1] = m[0][0] / det;
#else
  inv[0][0] = c00 / det; inv[1][0] = c01 / det; inv[2][0] = c02 / det;
  inv[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
  inv[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
  inv[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
  inv[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
  inv[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
  inv[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
#endif
  MP_L n[MP_D][MP_D];
  for (int i = 0; i < MP_D; i++)
    for (int j = 0; j < MP_D; j++) {
      MP_L t = l[i][0] * inv[0][j];
      for (int k = 1; k < MP_D; k++) t = t + l[i][k] * inv[k][j];
      n[i][j] = t;
    }
  for (int i = 0; i < MP_D; i++)
    for (int j = 0; j < MP_D; j++) l[i][j] = lane_select(on, n[i][j], l[i][j]);
  return on;
}

/* tr l = div v (continuity: drho/dt = -rho tr l) */
static inline __attribute__((always_inline)) MP_L MPFN(mp_trace)(const MP_L l[MP_D][MP_D]) {
  MP_L t = l[0][0] + l[1][1];
#if MP_D == 3
  t = t + l[2][2];
#endif
  return t;
}

/* The strain increment deps = dt sym(l) (sig order, tensor shear) and the
 * spin increment w = dt skw(l) (w_xy w_yz w_xz) of a step. */
static inline __attribute__((always_inline)) void
MPFN(mp_strain_spin)(const MP_L l[MP_D][MP_D], const double dt, MP_L deps[6], MP_L w[3]) {
  deps[S_XX] = dt * l[0][0];
  deps[S_YY] = dt * l[1][1];
  deps[S_XY] = dt * 0.5 * (l[0][1] + l[1][0]);
  w[0] = 0.5 * (l[0][1] - l[1][0]) * dt;
#if MP_D == 3
  deps[S_ZZ] = dt * l[2][2];
  deps[S_YZ] = dt * 0.5 * (l[1][2] + l[2][1]);
  deps[S_XZ] = dt * 0.5 * (l[0][2] + l[2][0]);
  w[1] = 0.5 * (l[1][2] - l[2][1]) * dt;
  w[2] = 0.5 * (l[0][2] - l[2][0]) * dt;
#else
  const MP_L zero = lane_splat_as(l[0][0], 0.0);
  deps[S_ZZ] = deps[S_YZ] = deps[S_XZ] = zero;
  w[1] = w[2] = zero;
#endif
}

/* The Jaumann rotation of today's 2-D step, explicit and first order:
 * sig += w sig - sig w (w the spin increment), right-hand sides before
 * the rotation. Keeps tr sig to round-off, ||s||^2 grows by (1 + 4 w^2)
 * per step in the plane of w (docs/theory.md). */
static inline __attribute__((always_inline)) void MPFN(mp_jaumann)(MP_L sig[6], const MP_L w[3]) {
  const MP_L wxy = w[0];
  const MP_L sxx = sig[S_XX], syy = sig[S_YY], sxy = sig[S_XY];
#if MP_D == 2
  sig[S_XX] = sxx + 2.0 * wxy * sxy;
  sig[S_YY] = syy - 2.0 * wxy * sxy;
  sig[S_XY] = sxy + wxy * (syy - sxx);
#else
  const MP_L wyz = w[1], wxz = w[2];
  const MP_L szz = sig[S_ZZ], syz = sig[S_YZ], sxz = sig[S_XZ];
  sig[S_XX] = sxx + (2.0 * wxy * sxy + 2.0 * wxz * sxz);
  sig[S_YY] = syy - (2.0 * wxy * sxy - 2.0 * wyz * syz);
  sig[S_ZZ] = szz - (2.0 * wxz * sxz + 2.0 * wyz * syz);
  sig[S_XY] = sxy + (wxy * (syy - sxx) + wxz * syz + wyz * sxz);
  sig[S_YZ] = syz + (wyz * (szz - syy) - wxy * sxz - wxz * sxy);
  sig[S_XZ] = sxz + (wxz * (szz - sxx) + wxy * syz - wyz * sxy);
#endif
}

/* The same rotation, incrementally objective (Hughes-Winget): sig <- Q sig
 * Q^T with the Cayley rotation Q = (I - A)^-1 (I + A), A = w/2, in closed
 * form Q = I + E, E = 2 (A + A^2) / (1 + |a|^2) (A^3 = -|a|^2 A for a skew
 * A of D <= 3). Q is orthogonal, so p and J2 are kept whatever the step;
 * applied as sig + (T + T^T + T E^T), T = E sig, so that no 1 + O(w^2)
 * is rounded (that would drift p and J2 by ~1 ulp per step). It agrees
 * with mp_jaumann to first order in w. Not used by the 2-D solver (its
 * bits are mp_jaumann's). */
static inline __attribute__((always_inline)) void
MPFN(mp_jaumann_rotate)(MP_L sig[6], const MP_L w[3]) {
  const MP_L zero = lane_splat_as(w[0], 0.0);
  MP_L A[MP_D][MP_D], E[MP_D][MP_D], S[MP_D][MP_D], T[MP_D][MP_D];
  for (int i = 0; i < MP_D; i++)
    for (int j = 0; j < MP_D; j++) {
      A[i][j] = zero;
      S[i][j] = sig[mp_idx[i][j]];
    }
  A[0][1] = 0.5 * w[0];
#if MP_D == 3
  A[1][2] = 0.5 * w[1];
  A[0][2] = 0.5 * w[2];
#endif
  MP_L a2 = zero;
  for (int i = 0; i < MP_D; i++)
    for (int j = i + 1; j < MP_D; j++) {
      A[j][i] = -A[i][j];
      a2 = a2 + A[i][j] * A[i][j];
    }
  const MP_L c = 2.0 / (1.0 + a2);
  for (int i = 0; i < MP_D; i++)
    for (int j = 0; j < MP_D; j++) {
      MP_L aa = A[i][j];
      for (int k = 0; k < MP_D; k++) aa = aa + A[i][k] * A[k][j];
      E[i][j] = c * aa;
    }
  for (int i = 0; i < MP_D; i++)
    for (int j = 0; j < MP_D; j++) {
      MP_L t = zero;
      for (int k = 0; k < MP_D; k++) t = t + E[i][k] * S[k][j];
      T[i][j] = t;
    }
  for (int i = 0; i < MP_D; i++)
    for (int j = i; j < MP_D; j++) {
      MP_L t = T[i][j] + T[j][i];
      for (int k = 0; k < MP_D; k++) t = t + T[i][k] * E[j][k];
      sig[mp_idx[i][j]] = S[i][j] + t;
    }
}

/* v_ab . x_ab (dv = v_b - v_a): < 0 for an approaching pair */
static inline __attribute__((always_inline)) MP_L
MPFN(mp_vdotx)(const MP_L dv[MP_D], const MP_L dx[MP_D]) {
  MP_L d = dv[0] * dx[0];
  for (int k = 1; k < MP_D; k++) d = d + dv[k] * dx[k];
  return -d;
}

/* The pair stress T = S_a + S_b (S = sig / rho^2) of the momentum sum, the
 * components a D-dimensional sum uses. */
static inline __attribute__((always_inline)) void
MPFN(mp_pair_stress)(MP_L T[6], const MP_L Si[6], const MP_L Sj[6]) {
  for (int q = 0; q < MP_NC; q++) T[MP_COMP[q]] = Si[MP_COMP[q]] + Sj[MP_COMP[q]];
}

/* Monaghan's viscosity: T -= Pi_ab I in the lanes m of approaching pairs,
 * Pi_ab = (-alpha c_ab mu + beta mu^2) / rho_ab, mu = h v_ab.x_ab / (r^2 +
 * eta^2), c_ab, rho_ab the pair's means; vdotx = mp_vdotx. */
static inline __attribute__((always_inline)) void
MPFN(mp_viscosity)(MP_L T[6], const struct mp_av *c, const MP_M m, const MP_L vdotx,
                   const MP_L r2, const MP_L ci, const MP_L cj, const MP_L rhoi,
                   const MP_L rhoj) {
  const MP_M mav = m & lane_lt(vdotx, 0.0);
  if (!lane_any(mav)) return;
  const MP_L mu = c->h * vdotx / (r2 + c->eta2);
  const double k_av = -c->alpha * 0.5;
  const MP_L Pi = (k_av * (ci + cj) * mu + c->beta * mu * mu) / (0.5 * (rhoi + rhoj));
  for (int k = 0; k < MP_D; k++) T[mp_idx[k][k]] = lane_sub_if(mav, T[mp_idx[k][k]], Pi);
}

/* Gray-Monaghan artificial stress: T += (R_a + R_b) f^n, fa = f^n with f =
 * W(r) / W(spacing). */
static inline __attribute__((always_inline)) void
MPFN(mp_artificial_pair)(MP_L T[6], const MP_L Ri[6], const MP_L Rj[6], const MP_L fa) {
  for (int q = 0; q < MP_NC; q++) {
    const int c = MP_COMP[q];
    T[c] = T[c] + (Ri[c] + Rj[c]) * fa;
  }
}

/* g = A gradW for a symmetric A (sig order, the components a
 * D-dimensional sum uses): the corrected kernel gradient of the momentum
 * equation, A a Bonet-Lok matrix L = M^-1 (docs/theory.md). */
static inline __attribute__((always_inline)) void
MPFN(mp_sym_apply)(MP_L g[MP_D], const MP_L A[6], const MP_L gw[MP_D]) {
  for (int i = 0; i < MP_D; i++) {
    MP_L t = A[mp_idx[i][0]] * gw[0];
    for (int j = 1; j < MP_D; j++) t = t + A[mp_idx[i][j]] * gw[j];
    g[i] = t;
  }
}

/* Hourglass control: T -= Pi_hg I in the lanes m, Pi_hg = -hg c_ab mu /
 * rho_ab, mu = h (v_ab . x_ab - x_ab . D x_ab) / (r^2 + eta^2): Monaghan's
 * linear term on the part of the pair's relative velocity that the mean
 * strain rate D (sig order, symmetric) of the two particles does not
 * predict, on both signs (docs/theory.md; after Ganzenmueller 2015). Zero
 * for a linear velocity field whose gradient D holds; symmetric in a, b. */
static inline __attribute__((always_inline)) void
MPFN(mp_hourglass)(MP_L T[6], const struct mp_av *c, const double hg, const MP_M m,
                   const MP_L vdotx, const MP_L dx[MP_D], const MP_L D[6], const MP_L r2,
                   const MP_L ci, const MP_L cj, const MP_L rhoi, const MP_L rhoj) {
  MP_L Dx[MP_D];
  MPFN(mp_sym_apply)(Dx, D, dx);
  MP_L q = dx[0] * Dx[0];
  for (int k = 1; k < MP_D; k++) q = q + dx[k] * Dx[k];
  const MP_L mu = c->h * (vdotx - q) / (r2 + c->eta2);
  const MP_L Pi = (-hg * 0.5) * (ci + cj) * mu / (0.5 * (rhoi + rhoj));
  for (int k = 0; k < MP_D; k++) T[mp_idx[k][k]] = lane_sub_if(m, T[mp_idx[k][k]], Pi);
}

/* The momentum term of neighbour b in the lanes m: a += m_b T . gradW. */
static inline __attribute__((always_inline)) void
MPFN(mp_momentum_pair)(MP_L a[MP_D], const MP_M m, const MP_L mj, const MP_L T[6],
                       const MP_L gw[MP_D]) {
  for (int i = 0; i < MP_D; i++) {
    MP_L t = T[mp_idx[i][0]] * gw[0];
    for (int j = 1; j < MP_D; j++) t = t + T[mp_idx[i][j]] * gw[j];
    a[i] = lane_add_if(m, a[i], mj * t);
  }
}

#ifdef MP_SCALAR_INSTANCE
/* Gray-Monaghan R of one particle from its principal stresses: R_k =
 * -eps sigma_k / rho^2 where sigma_k > 0 (tension), else 0, R = sum R_k
 * e_k e_k^T. 2-D: the closed form of sph/artificial_stress.c on xx yy xy
 * (R_zz, R_yz, R_xz = 0). 3-D: the eigenvectors by cyclic Jacobi rotations
 * (a fixed order, so the same bits on every rank). */
static inline void MPFN(mp_artificial_stress)(const double sig[6], const double rho,
                                              const double eps, double R[6]) {
  const double ir2 = 1.0 / (rho * rho);
#if MP_D == 2
  const double sxx = sig[S_XX], syy = sig[S_YY], sxy = sig[S_XY];
  const double c = 0.5 * (sxx + syy), d = 0.5 * (sxx - syy);
  const double r = sqrt(d * d + sxy * sxy);
  const double s1 = c + r, s2 = c - r;
  const double th = 0.5 * atan2(2.0 * sxy, sxx - syy);
  const double ct = cos(th), st = sin(th);
  const double R1 = s1 > 0 ? -eps * s1 * ir2 : 0.0, R2 = s2 > 0 ? -eps * s2 * ir2 : 0.0;
  R[S_XX] = ct * ct * R1 + st * st * R2;
  R[S_YY] = st * st * R1 + ct * ct * R2;
  R[S_XY] = ct * st * (R1 - R2);
  R[S_ZZ] = R[S_YZ] = R[S_XZ] = 0.0;
#else
  double a[3][3], v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double scale = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      a[i][j] = sig[mp_idx[i][j]];
      scale += a[i][j] * a[i][j];
    }
  for (int sweep = 0; sweep < 12; sweep++) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (!(off > 1e-34 * scale)) break; /* converged (quadratically): ~1e-17 relative */
    for (int p = 0; p < 2; p++)
      for (int q = p + 1; q < 3; q++) {
        if (a[p][q] == 0.0) continue;
        const double th = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0));
        const double cs = 1.0 / sqrt(t * t + 1.0), sn = t * cs;
        for (int k = 0; k < 3; k++) { /* a <- a J (columns p, q) */
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = cs * akp - sn * akq;
          a[k][q] = sn * akp + cs * akq;
        }
        for (int k = 0; k < 3; k++) { /* a <- J^T a (rows p, q) */
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = cs * apk - sn * aqk;
          a[q][k] = sn * apk + cs * aqk;
        }
        for (int k = 0; k < 3; k++) { /* v <- v J: columns are the eigenvectors */
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = cs * vkp - sn * vkq;
          v[k][q] = sn * vkp + cs * vkq;
        }
      }
  }
  double Rk[3];
  for (int k = 0; k < 3; k++) Rk[k] = a[k][k] > 0 ? -eps * a[k][k] * ir2 : 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = i; j < 3; j++)
      R[mp_idx[i][j]] = v[i][0] * v[j][0] * Rk[0] + v[i][1] * v[j][1] * Rk[1] +
                        v[i][2] * v[j][2] * Rk[2];
#endif
}
#endif

#ifdef MP_SCALAR_INSTANCE
#undef MP_L
#undef MP_M
#undef MP_SCALAR_INSTANCE
#endif
#undef MPFN
#undef MP_NC
#undef MP_COMP
