/* Elastic-perfectly plastic Drucker-Prager, closed-form return mapping.
 *
 * Conventions: tension positive, Voigt order xx yy zz xy yz xz with tensor
 * (not engineering) shear components, so every tensor norm counts the three
 * shear entries twice. p = tr(sigma)/3, s = sigma - p I, ||s|| = sqrt(s:s).
 *
 *   F = ||s|| + alpha_phi p - k,      Q = ||s|| + alpha_psi p.
 *
 * Return (perfect plasticity, isotropic elasticity): the flow direction
 * n + alpha_psi/3 I with n = s_tr/||s_tr|| maps through C to
 * 2G n + K alpha_psi I, so s keeps the direction of s_tr and the consistency
 * F = 0 is linear in the multiplier:
 *   dgamma = F_tr / (2G + K alpha_phi alpha_psi),
 *   s = s_tr (1 - 2G dgamma/||s_tr||),  p = p_tr - K alpha_psi dgamma.
 * If 2G dgamma > ||s_tr|| the deviator would flip sign: the state goes to
 * the apex p = k/alpha_phi, s = 0. With alpha_phi = 0 (phi = 0) there is no
 * apex and the cone return is always valid (2G dgamma = ||s_tr|| - k). */
#include "sandsph/constitutive/drucker_prager.h"

#include <math.h>

#include "sandsph/core/error.h"
#include "sandsph/core/simd.h"
#include "sandsph/constitutive/model.h"

static const double deg = M_PI / 180.0;

void dp_params_from_mohr_coulomb(struct dp_params *p, double young,
                                 double poisson, double friction_deg,
                                 double dilation_deg, double cohesion,
                                 int match) {
  if (!(young > 0.0) || !(poisson > -1.0 && poisson < 0.5))
    sph_error("elastic constants out of range: E = %g Pa, nu = %g", young,
              poisson);
  if (!(friction_deg >= 0.0 && friction_deg < 90.0) ||
      !(dilation_deg >= 0.0 && dilation_deg < 90.0) || !(cohesion >= 0.0))
    sph_error("Mohr-Coulomb parameters out of range: phi = %g deg, "
              "psi = %g deg, c = %g Pa", friction_deg, dilation_deg, cohesion);
  p->K = young / (3.0 * (1.0 - 2.0 * poisson));
  p->G = young / (2.0 * (1.0 + poisson));
  const double phi = friction_deg * deg, psi = dilation_deg * deg;
  const double s6 = sqrt(6.0);
  if (match == sph_dp_plane_strain) {
    /* DP and MC give the same limit in plane strain with d_zz^p = 0. */
    const double tf = tan(phi), tp = tan(psi);
    const double df = sqrt(3.0 + 4.0 * tf * tf);
    p->alpha_phi = s6 * tf / df;
    p->k = s6 * cohesion / df;
    p->alpha_psi = s6 * tp / sqrt(3.0 + 4.0 * tp * tp);
  } else if (match == sph_dp_plane_strain_flow) {
    /* Plastic flow in plane strain, d_zz = 0, puts s_zz = -alpha_psi ||s|| / 3,
     * so ||s|| = sqrt(2) R / S, S = sqrt(1 - alpha_psi^2 / 6), R the in-plane
     * radius; F = 0 then reads R = c cos(phi) - m sin(phi) (m the in-plane
     * mean) for these alpha_phi, k. alpha_psi gives the in-plane dilatancy
     * sin(psi) = alpha_psi / (sqrt(2) S). */
    const double sf = sin(phi), sp = sin(psi);
    p->alpha_psi = s6 * sp / sqrt(3.0 + sp * sp);
    const double S = sqrt(1.0 - p->alpha_psi * p->alpha_psi / 6.0);
    p->alpha_phi = sqrt(2.0) * sf / (S + sqrt(2.0) * p->alpha_psi * sf / 6.0);
    p->k = sqrt(2.0) * cohesion * cos(phi) * (1.0 - p->alpha_phi * p->alpha_psi / 6.0) / S;
  } else if (match == sph_dp_compression_cone) {
    /* Outer cone: touches the MC pyramid on the compression meridian. */
    const double sf = sin(phi), sp = sin(psi);
    p->alpha_phi = 2.0 * s6 * sf / (3.0 - sf);
    p->k = 2.0 * s6 * cohesion * cos(phi) / (3.0 - sf);
    p->alpha_psi = 2.0 * s6 * sp / (3.0 - sp);
  } else {
    sph_error("unknown Drucker-Prager match %d", match);
  }
}

double dp_yield(const struct dp_params *p, const double sig[6]) {
  const double pm = (sig[0] + sig[1] + sig[2]) * (1.0 / 3.0);
  const double s0 = sig[0] - pm, s1 = sig[1] - pm, s2 = sig[2] - pm;
  const double ns = sqrt(s0 * s0 + s1 * s1 + s2 * s2 +
                         2.0 * (sig[3] * sig[3] + sig[4] * sig[4] +
                                sig[5] * sig[5]));
  return ns + p->alpha_phi * pm - p->k;
}

int dp_update(const struct dp_params *p, double sig[6], const double deps[6],
              double *deps_p_norm) {
  const double K = p->K, G2 = 2.0 * p->G;
  /* Elastic trial: p_tr and s_tr directly (deviator of deps is separate). */
  const double tr = deps[0] + deps[1] + deps[2];
  const double em = tr * (1.0 / 3.0);
  const double pt = (sig[0] + sig[1] + sig[2]) * (1.0 / 3.0) + K * tr;
  double s[6];
  {
    const double pn = (sig[0] + sig[1] + sig[2]) * (1.0 / 3.0);
    for (int i = 0; i < 3; i++) s[i] = sig[i] - pn + G2 * (deps[i] - em);
    for (int i = 3; i < 6; i++) s[i] = sig[i] + G2 * deps[i];
  }
  const double ns2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] +
                     2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]);
  const double ns = sqrt(ns2);
  const double ft = ns + p->alpha_phi * pt - p->k;

  if (ft <= 0.0) {
    for (int i = 0; i < 3; i++) sig[i] = s[i] + pt;
    for (int i = 3; i < 6; i++) sig[i] = s[i];
    *deps_p_norm = 0.0;
    return dp_elastic;
  }

  const double dg = ft / (G2 + K * p->alpha_phi * p->alpha_psi);
  const double ds = G2 * dg; /* ||s_tr|| - ||s|| on the cone */
  if (ds <= ns || !(p->alpha_phi > 0.0)) {
    const double scale = 1.0 - ds / ns;
    const double pc = pt - K * p->alpha_psi * dg;
    for (int i = 0; i < 3; i++) sig[i] = s[i] * scale + pc;
    for (int i = 3; i < 6; i++) sig[i] = s[i] * scale;
    *deps_p_norm = dg * sqrt(1.0 + p->alpha_psi * p->alpha_psi * (1.0 / 3.0));
    return dp_cone;
  }

  /* Apex: all of s_tr and p_tr - p_apex are plastic. */
  const double pa = p->k / p->alpha_phi;
  const double dv = pt - pa;
  sig[0] = sig[1] = sig[2] = pa;
  sig[3] = sig[4] = sig[5] = 0.0;
  *deps_p_norm = sqrt(ns2 / (G2 * G2) + dv * dv / (3.0 * K * K));
  return dp_apex;
}

#if SPH_HAVE_AVX512
/* dp_update of 8 particles, one per lane: every lane takes the elastic,
 * the cone and the apex results computed with dp_update's operations and
 * keeps the one dp_update's tests pick. */
static SPH_AVX512 void dp_update8(const struct constitutive_params *par, double sig[6][8],
                                  const double deps[6][8], const double eps_p[8], double dep[8],
                                  unsigned lanes) {
  (void)eps_p; /* no state: perfect plasticity */
  const struct dp_params *p = (const struct dp_params *)par->v;
  const __mmask8 lm = (__mmask8)lanes;
  const double K = p->K, G2 = 2.0 * p->G;
  __m512d sg[6], de[6];
  for (int q = 0; q < 6; q++) {
    sg[q] = _mm512_loadu_pd(sig[q]);
    de[q] = _mm512_loadu_pd(deps[q]);
  }
  const __m512d third = _mm512_set1_pd(1.0 / 3.0), vK = _mm512_set1_pd(K);
  const __m512d vG2 = _mm512_set1_pd(G2);
  const __m512d tr = de[0] + de[1] + de[2];
  const __m512d em = tr * third;
  const __m512d pn = (sg[0] + sg[1] + sg[2]) * third;
  const __m512d pt = pn + vK * tr;
  __m512d sd[6];
  for (int i = 0; i < 3; i++) sd[i] = sg[i] - pn + vG2 * (de[i] - em);
  for (int i = 3; i < 6; i++) sd[i] = sg[i] + vG2 * de[i];
  const __m512d ns2 = sd[0] * sd[0] + sd[1] * sd[1] + sd[2] * sd[2] +
                      _mm512_set1_pd(2.0) * (sd[3] * sd[3] + sd[4] * sd[4] + sd[5] * sd[5]);
  const __m512d ns = _mm512_sqrt_pd(ns2);
  const __m512d ft = ns + _mm512_set1_pd(p->alpha_phi) * pt - _mm512_set1_pd(p->k);
  const __m512d zero = _mm512_setzero_pd();
  const __mmask8 el = _mm512_cmp_pd_mask(ft, zero, _CMP_LE_OQ);
  /* cone */
  const __m512d dg = ft / _mm512_set1_pd(G2 + K * p->alpha_phi * p->alpha_psi);
  const __m512d ds = vG2 * dg;
  const __mmask8 cone =
      (__mmask8)(~el & (!(p->alpha_phi > 0.0) ? 0xff : _mm512_cmp_pd_mask(ds, ns, _CMP_LE_OQ)));
  const __mmask8 apex = (__mmask8)(~el & ~cone);
  const __m512d scale = _mm512_set1_pd(1.0) - ds / ns;
  const __m512d pc = pt - _mm512_set1_pd(K * p->alpha_psi) * dg;
  const __m512d dep_cone = dg * _mm512_set1_pd(sqrt(1.0 + p->alpha_psi * p->alpha_psi * (1.0 / 3.0)));
  /* apex */
  __m512d pa = zero, dep_apex = zero;
  if (apex & lm) {
    const double pas = p->k / p->alpha_phi;
    pa = _mm512_set1_pd(pas);
    const __m512d dv = pt - pa;
    dep_apex = _mm512_sqrt_pd(ns2 / _mm512_set1_pd(G2 * G2) + dv * dv / _mm512_set1_pd(3.0 * K * K));
  }
  for (int i = 0; i < 6; i++) {
    __m512d e_i = sd[i], c_i = sd[i] * scale, a_i = zero;
    if (i < 3) {
      e_i = sd[i] + pt;
      c_i = sd[i] * scale + pc;
      a_i = pa;
    }
    __m512d r = _mm512_mask_blend_pd(el, c_i, e_i);
    r = _mm512_mask_blend_pd(apex, r, a_i);
    _mm512_mask_storeu_pd(sig[i], lm, r);
  }
  __m512d dp = _mm512_mask_blend_pd(el, dep_cone, zero);
  dp = _mm512_mask_blend_pd(apex, dp, dep_apex);
  _mm512_mask_storeu_pd(dep, lm, dp);
}
#endif

/* ---- the constitutive_model entry -------------------------------------- */

_Static_assert(sizeof(struct dp_params) <= sizeof(struct constitutive_params),
               "dp_params must fit struct constitutive_params");

static void dp_init(struct constitutive_params *par, const struct constitutive_input *in) {
  dp_params_from_mohr_coulomb((struct dp_params *)par->v, in->young, in->poisson, in->friction,
                              in->dilation, in->cohesion, in->dp_match);
}

static void dp_moduli(const struct constitutive_params *par, double *K, double *G) {
  const struct dp_params *p = (const struct dp_params *)par->v;
  *K = p->K;
  *G = p->G;
}

static int dp_update_op(const struct constitutive_params *par, double sig[6], const double deps[6],
                        double eps_p, double *deps_p_norm) {
  (void)eps_p; /* no state: perfect plasticity */
  return dp_update((const struct dp_params *)par->v, sig, deps, deps_p_norm);
}

const struct constitutive_model constitutive_model_drucker_prager = {
    .name = "drucker_prager", .init = dp_init, .moduli = dp_moduli, .update = dp_update_op,
#if SPH_HAVE_AVX512
    .update8 = dp_update8,
#endif
};
