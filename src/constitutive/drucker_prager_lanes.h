/* The Drucker-Prager return (drucker_prager.c), written once over lanes
 * (core/lanes.h). No include guard: an instance per inclusion, with
 *   DPL_W    1 (lane type double: dp_update, the reference) or SPH_LANES
 *            (lane8: one particle per lane, the model's update8)
 *   DPL_SFX  the suffix of the instance's name, dp_return_<sfx>.
 * dp_return_<sfx>(p, sig, deps, dep, live) returns sig and dep (||deps^p||)
 * in the lanes `live` (the others are garbage) and, at W = 1, the enum
 * dp_state. Every lane computes the elastic, the cone and the apex results
 * with the same operations and keeps the one the scalar tests pick; the
 * lane_any tests let W = 1 branch as dp_update always did. */
#define DPL_CAT_(a, b) a##_##b
#define DPL_CAT(a, b) DPL_CAT_(a, b)
#if DPL_W == 1
#define DL double
#define DM int
#else
#define DL lane8
#define DM lmask8
#endif

static inline __attribute__((always_inline)) int
DPL_CAT(dp_return, DPL_SFX)(const struct dp_params *p, DL sig[6], const DL deps[6], DL *dep,
                            const DM live) {
  const double K = p->K, G2 = 2.0 * p->G;
  /* Elastic trial: p_tr and s_tr directly (deviator of deps is separate). */
  const DL tr = deps[0] + deps[1] + deps[2];
  const DL em = tr * (1.0 / 3.0);
  const DL pn = (sig[0] + sig[1] + sig[2]) * (1.0 / 3.0);
  const DL pt = pn + K * tr;
  DL s[6];
  for (int i = 0; i < 3; i++) s[i] = sig[i] - pn + G2 * (deps[i] - em);
  for (int i = 3; i < 6; i++) s[i] = sig[i] + G2 * deps[i];
  const DL ns2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] +
                 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]);
  const DL ns = lane_sqrt(ns2);
  const DL ft = ns + p->alpha_phi * pt - p->k;
  const DL zero = lane_splat_as(ft, 0.0);

  const DM el = lane_le(ft, 0.0);
  const DM plastic = lane_andnot(live, el);
  if (!lane_any(plastic)) { /* all elastic */
    for (int i = 0; i < 3; i++) sig[i] = s[i] + pt;
    for (int i = 3; i < 6; i++) sig[i] = s[i];
    *dep = zero;
    return dp_elastic;
  }

  const DL dg = ft / (G2 + K * p->alpha_phi * p->alpha_psi);
  const DL ds = G2 * dg; /* ||s_tr|| - ||s|| on the cone */
  /* the apex where the cone return would flip s (never with alpha_phi = 0) */
  DM apex = lane_andnot(plastic, lane_le(ds, ns));
  if (!(p->alpha_phi > 0.0)) apex = apex & 0;
  const DL scale = 1.0 - ds / ns;
  const DL pc = pt - K * p->alpha_psi * dg;
  DL dp = lane_select(el, zero, dg * sqrt(1.0 + p->alpha_psi * p->alpha_psi * (1.0 / 3.0)));
  /* Apex: all of s_tr and p_tr - p_apex are plastic. */
  DL pa = zero;
  if (lane_any(apex)) {
    pa = lane_splat_as(ft, p->k / p->alpha_phi);
    const DL dv = pt - pa;
    dp = lane_select(apex, lane_sqrt(ns2 / (G2 * G2) + dv * dv / (3.0 * K * K)), dp);
  }
  for (int i = 0; i < 6; i++) {
    const DL e_i = i < 3 ? s[i] + pt : s[i];
    const DL c_i = i < 3 ? s[i] * scale + pc : s[i] * scale;
    sig[i] = lane_select(apex, i < 3 ? pa : zero, lane_select(el, e_i, c_i));
  }
  *dep = dp;
#if DPL_W == 1
  return apex ? dp_apex : dp_cone;
#else
  return dp_cone; /* per lane: not used */
#endif
}

#undef DL
#undef DM
#undef DPL_CAT
#undef DPL_CAT_
