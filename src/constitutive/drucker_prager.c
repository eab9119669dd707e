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
#include "drucker_prager_internal.h"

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
  const struct constitutive_moduli el = constitutive_isotropic(young, poisson);
  p->K = el.K;
  p->G = el.G;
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

/* The return, written once over lanes (drucker_prager_lanes.h): its
 * instance at W = 1 is dp_update, the reference; at W = 8 the model's
 * update8, the portable variant here, the avx2 and avx512 ones in
 * drucker_prager_<isa>.c (the integrator's variant picks its own). */
#define DPL_W 1
#define DPL_SFX one
#include "drucker_prager_lanes.h"
#undef DPL_W
#undef DPL_SFX

int dp_update(const struct dp_params *p, double sig[6], const double deps[6],
              double *deps_p_norm) {
  return dp_return_one(p, sig, deps, deps_p_norm, 1);
}

#define DPL_W SPH_LANES
#define DPL_SFX portable
#include "drucker_prager_lanes.h"
DP_UPDATE8(portable)

/* ---- the constitutive_model entry -------------------------------------- */

/* The layout of constitutive_params.v: the cone first (update8 and
 * dp_update read it there), then the elastic constants as given. */
struct dp_model_params {
  struct dp_params dp;
  double young, poisson;
};

_Static_assert(sizeof(struct dp_model_params) <= sizeof(struct constitutive_params),
               "dp_model_params must fit struct constitutive_params");

static void dp_init(struct constitutive_params *par, const struct constitutive_input *in) {
  struct dp_model_params *q = (struct dp_model_params *)par->v;
  dp_params_from_mohr_coulomb(&q->dp, in->young, in->poisson, in->friction, in->dilation,
                              in->cohesion, in->dp_match);
  q->young = in->young;
  q->poisson = in->poisson;
}

static void dp_moduli(const struct constitutive_params *par, struct constitutive_moduli *el) {
  const struct dp_model_params *q = (const struct dp_model_params *)par->v;
  *el = (struct constitutive_moduli){.K = q->dp.K, .G = q->dp.G, .young = q->young,
                                     .poisson = q->poisson};
}

static int dp_update_op(const struct constitutive_params *par, double sig[6], const double deps[6],
                        double *state, double *deps_p_norm) {
  (void)state; /* no state: perfect plasticity */
  return dp_update((const struct dp_params *)par->v, sig, deps, deps_p_norm);
}

const struct constitutive_model constitutive_model_drucker_prager = {
    .name = "drucker_prager", .init = dp_init, .moduli = dp_moduli, .update = dp_update_op,
    .update8 = {[SPH_LANES_PORTABLE] = dp_update8_portable,
#if SPH_HAVE_X86_LANES
                [SPH_LANES_AVX2] = dp_update8_avx2, [SPH_LANES_AVX512] = dp_update8_avx512,
#endif
    },
};
