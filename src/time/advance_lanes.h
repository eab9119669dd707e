/* The symplectic Euler update (time/symplectic_euler.c), written once over
 * lanes (core/lanes.h). No include guard: an instance per inclusion, with
 * ADV_W 1 (double: the scalar update of one particle, the reference) or
 * SPH_LANES (lane8: 8 consecutive particles, one per lane), ADV_SFX the
 * suffix of its name, at W = 8 ADV_ISA its enum sph_lanes_isa.
 * advance_<sfx>(in, i0, lanes, m) updates the soil
 * lanes `lanes` of i0 .. i0 + W - 1, all of material m, and returns the
 * wall contacts. A lane inside a box wall takes the scalar wall_contact
 * (as the scalar update does: it tests the same); the model's update8 of
 * this variant where it has one, else its update lane by lane. The strain
 * and spin increments and the Jaumann rotation: the D = 2 instance of
 * sph/material_point_dim.h (mp_*_2d at W = 1, its lane8 instance mp_*_2d8
 * at W = 8). */
#include "sandsph/sph/material_point.h"

#define ADV_CAT_(a, b) a##_##b
#define ADV_CAT(a, b) ADV_CAT_(a, b)
#if ADV_W == 1
#define AL double
#define AM int
#define lane_load lane1_load
#define ADV_MP(name) name##_2d /* sph/material_point.h */
#else
#define AL lane8
#define AM lmask8
#define lane_load lane8_load
#define ADV_MP(name) name##_2d8
#include "sandsph/sph/material_point_lane8.h"
#endif

static inline __attribute__((always_inline)) long
ADV_CAT(advance, ADV_SFX)(const struct sph_advance_in *in, size_t i0, const AM lanes,
                          const struct sph_material *m) {
  struct sph_particles *p = in->p;
  const double dt = in->dt;
  const AL vx = lane_load(p->v[0] + i0) + dt * lane_load(p->a[0] + i0);
  const AL vy = lane_load(p->v[1] + i0) + dt * lane_load(p->a[1] + i0);
  const AL x = lane_load(p->x[0] + i0) + dt * vx;
  const AL y = lane_load(p->x[1] + i0) + dt * vy;
  lane_store_if(lanes, p->v[0] + i0, vx);
  lane_store_if(lanes, p->v[1] + i0, vy);
  lane_store_if(lanes, p->x[0] + i0, x);
  lane_store_if(lanes, p->x[1] + i0, y);
  AM inside = lanes & 0; /* no lane */
  for (int w = 0; w < in->walls.n; w++) {
    const struct sph_wall *rw = &in->walls.w[w];
    if (!rw->is_box) continue;
    const double x0 = rw->box[0] + rw->disp[0], x1 = rw->box[1] + rw->disp[0];
    const double y0 = rw->box[2] + rw->disp[1], y1 = rw->box[3] + rw->disp[1];
    inside = inside | (lane_gt(x, x0) & lane_lt(x, x1) & lane_gt(y, y0) & lane_lt(y, y1));
  }
  inside = inside & lanes;
  long contacts = 0;
  if (lane_any(inside))
    for (int l = 0; l < ADV_W; l++)
      if (lane_mask_lane(inside, l))
        contacts += wall_contact(&in->walls, &p->x[0][i0 + l], &p->x[1][i0 + l], &p->v[0][i0 + l],
                                 &p->v[1][i0 + l]);
  AL rho = lane_load(p->rho + i0) + dt * lane_load(p->drho + i0);
  const double lo = in->density_min * m->rho0, hi = in->density_max * m->rho0;
  rho = lane_select(lane_lt(rho, lo), lane_splat_as(rho, lo), rho);
  rho = lane_select(lane_gt(rho, hi), lane_splat_as(rho, hi), rho);
  lane_store_if(lanes, p->rho + i0, rho);
  const AL l00 = lane_load(p->l[0] + i0), l01 = lane_load(p->l[1] + i0);
  const AL l10 = lane_load(p->l[2] + i0), l11 = lane_load(p->l[3] + i0);
  /* the model's update on arrays [component][lane]; the strain and spin
   * increments and the rotation: the D = 2 material-point operations */
  double sig[6][ADV_W], deps[6][ADV_W], dep[ADV_W];
  const AL l[2][2] = {{l00, l01}, {l10, l11}};
  AL de[6], w[3];
  ADV_MP(mp_strain_spin)(l, dt, de, w);
  for (int q = 0; q < 6; q++) {
    __builtin_memcpy(deps[q], &de[q], sizeof de[q]);
    __builtin_memcpy(sig[q], p->sig[q] + i0, sizeof de[q]);
  }
#if ADV_W > 1
  if (m->model->update8[ADV_ISA]) {
    m->model->update8[ADV_ISA](&m->par, sig, (const double(*)[ADV_W])deps, p->eps_p + i0, dep,
                               lane8_bits(lanes));
  } else
#endif
  {
    for (int l = 0; l < ADV_W; l++) {
      if (!lane_mask_lane(lanes, l)) continue;
      double sl[6], dl[6];
      for (int q = 0; q < 6; q++) { sl[q] = sig[q][l]; dl[q] = deps[q][l]; }
      dep[l] = 0.0;
      double st[SPH_MAX_STATE];
      sim_state_get(m, p, i0 + l, st);
      m->model->update(&m->par, sl, dl, st, &dep[l]);
      sim_state_put(m, p, i0 + l, st);
      for (int q = 0; q < 6; q++) sig[q][l] = sl[q];
    }
  }
  /* Jaumann: sigma += w sigma - sigma w (the spin increment w) */
  AL sg[6];
  for (int q = 0; q < 6; q++) __builtin_memcpy(&sg[q], sig[q], sizeof sg[q]);
  ADV_MP(mp_jaumann)(sg, w);
  for (int q = 0; q < 6; q++) lane_store_if(lanes, p->sig[q] + i0, sg[q]);
  AL dp;
  __builtin_memcpy(&dp, dep, sizeof dp);
  lane_store_if(lanes, p->eps_p + i0, lane_load(p->eps_p + i0) + dp);
  lane_store_if(lanes, p->dplastic + i0, dp / dt);
  return contacts;
}

#undef AL
#undef AM
#undef lane_load
#undef ADV_MP
#undef ADV_CAT
#undef ADV_CAT_
