/* Elastic-perfectly plastic Drucker-Prager with non-associative flow.
 * Tension positive; p = tr(sigma)/3; F = ||s|| + alpha_phi p - k <= 0,
 * potential Q = ||s|| + alpha_psi p. Closed-form implicit return to the
 * cone, or to the apex p = k / alpha_phi when the cone return overshoots. */
#ifndef SANDSPH_CONSTITUTIVE_DRUCKER_PRAGER_H
#define SANDSPH_CONSTITUTIVE_DRUCKER_PRAGER_H

enum sph_dp_match { sph_dp_plane_strain = 0, sph_dp_compression_cone = 1, sph_dp_plane_strain_flow = 2 };

struct dp_params {
  double K, G;          /* bulk and shear modulus, Pa */
  double alpha_phi;     /* friction slope in the p-form above */
  double alpha_psi;     /* dilatancy slope */
  double k;             /* cohesion term, Pa */
};

/* = enum constitutive_state */
enum dp_result { dp_elastic = 0, dp_cone = 1, dp_apex = 2 };

/* From Mohr-Coulomb parameters (angles in degrees) with the chosen match
 * (enum sph_dp_match): plane strain (default in 2D, the paper's; exact for
 * associated flow), plane-strain flow (exact for the chosen psi: the
 * in-plane Mohr circle of plastic flow with d_zz^p = 0 touches the MC line
 * of phi and c; the same as plane strain at psi = phi), or triaxial
 * compression (outer) cone. docs/theory.md derives them. */
void dp_params_from_mohr_coulomb(struct dp_params *p, double young,
                                 double poisson, double friction_deg,
                                 double dilation_deg, double cohesion,
                                 int match);

/* Yield function value for a stress (Voigt xx yy zz xy yz xz). */
double dp_yield(const struct dp_params *p, const double sig[6]);

/* One strain increment: sig (in/out) <- return(sig + C:deps).
 * deps is the strain increment (Voigt, tensor shear components, i.e.
 * deps[3] = d_xy dt, not engineering). On exit *deps_p_norm is the norm of
 * the plastic strain increment ||deps^p|| (tensor norm). */
int dp_update(const struct dp_params *p, double sig[6], const double deps[6],
              double *deps_p_norm);

#endif
