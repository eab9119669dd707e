/* Symplectic Euler: v <- v + dt a, x <- x + dt v (new v); density and
 * stress by forward Euler from the rates of the same step. Stress: trial
 * increment through the material's constitutive model (trial and return),
 * then the Jaumann rotation. */
#include <math.h>

#include "sandsph/core/error.h"
#include "sandsph/core/simd.h"
#include "sandsph/time/integrator.h"

/* Box walls (>= 3 layers) are impenetrable: a soil particle that crossed
 * the soil-facing side of one is put back on that face and loses its
 * velocity into the wall (relative to the wall). The Adami wall stress
 * keeps soil away from walls in normal states; this catches the squeeze at
 * the corner between a mobile wall and the base. Returns 1 if moved. */
static int wall_contact(const struct sph_sim *s, double *x, double *y, double *vx, double *vy) {
  int moved = 0;
  for (int w = 0; w < s->nwalls; w++) {
    const struct sph_wall *rw = &s->walls[w];
    if (!rw->is_box) continue;
    const double x0 = rw->box[0] + rw->disp[0], x1 = rw->box[1] + rw->disp[0];
    const double y0 = rw->box[2] + rw->disp[1], y1 = rw->box[3] + rw->disp[1];
    if (!(*x > x0 && *x < x1 && *y > y0 && *y < y1)) continue;
    const double nx = rw->normal[0], ny = rw->normal[1];
    if (nx > 0) *x = x1; else if (nx < 0) *x = x0;
    if (ny > 0) *y = y1; else if (ny < 0) *y = y0;
    const double vn = (*vx - rw->vnow[0]) * nx + (*vy - rw->vnow[1]) * ny;
    if (vn < 0) {
      *vx -= vn * nx;
      *vy -= vn * ny;
    }
    moved = 1;
  }
  return moved;
}

/* The update of soil particle i; returns 1 if wall_contact moved it. */
static inline long advance_one(struct sph_sim *s, size_t i) {
  struct sph_particles *p = &s->p;
  const double dt = s->dt;
  const double rmin = s->cfg.density_min, rmax = s->cfg.density_max;
  const struct sph_material *m = &s->mat[p->material[i]];
  p->v[0][i] += dt * p->a[0][i];
  p->v[1][i] += dt * p->a[1][i];
  p->x[0][i] += dt * p->v[0][i];
  p->x[1][i] += dt * p->v[1][i];
  const long contact = wall_contact(s, &p->x[0][i], &p->x[1][i], &p->v[0][i], &p->v[1][i]);
  double rho = p->rho[i] + dt * p->drho[i];
  if (rho < rmin * m->rho0) rho = rmin * m->rho0;
  if (rho > rmax * m->rho0) rho = rmax * m->rho0;
  p->rho[i] = rho;
  const double l00 = p->l[0][i], l01 = p->l[1][i], l10 = p->l[2][i], l11 = p->l[3][i];
  const double deps[6] = {dt * l00, dt * l11, 0.0, dt * 0.5 * (l01 + l10), 0.0, 0.0};
  double sig[6];
  for (int q = 0; q < 6; q++) sig[q] = p->sig[q][i];
  double dep = 0.0;
  m->model->update(&m->par, sig, deps, p->eps_p[i], &dep);
  /* Jaumann: sigma += dt (w sigma - sigma w), w_xy = (l_xy - l_yx)/2 */
  const double w = 0.5 * (l01 - l10) * dt;
  const double sxx = sig[S_XX], syy = sig[S_YY], sxy = sig[S_XY];
  sig[S_XX] = sxx + 2.0 * w * sxy;
  sig[S_YY] = syy - 2.0 * w * sxy;
  sig[S_XY] = sxy + w * (syy - sxx);
  for (int q = 0; q < 6; q++) p->sig[q][i] = sig[q];
  p->eps_p[i] += dep;
  p->dplastic[i] = dep / dt;
  return contact;
}

#if SPH_HAVE_AVX512
/* The update of the 8 particles i0 .. i0 + 7 (the soil lanes of `lanes`,
 * one material m with update8), one per vector lane with the operations
 * of the scalar loop below; a lane inside a box wall takes the scalar
 * wall_contact, as the scalar loop does. Returns the contacts. */
static SPH_AVX512 long advance8(struct sph_sim *s, size_t i0, __mmask8 lanes,
                                const struct sph_material *m) {
  struct sph_particles *p = &s->p;
  const double dt = s->dt;
  const __m512d vdt = _mm512_set1_pd(dt);
  __m512d vx = _mm512_loadu_pd(p->v[0] + i0), vy = _mm512_loadu_pd(p->v[1] + i0);
  vx = vx + vdt * _mm512_loadu_pd(p->a[0] + i0);
  vy = vy + vdt * _mm512_loadu_pd(p->a[1] + i0);
  const __m512d x = _mm512_loadu_pd(p->x[0] + i0) + vdt * vx;
  const __m512d y = _mm512_loadu_pd(p->x[1] + i0) + vdt * vy;
  _mm512_mask_storeu_pd(p->v[0] + i0, lanes, vx);
  _mm512_mask_storeu_pd(p->v[1] + i0, lanes, vy);
  _mm512_mask_storeu_pd(p->x[0] + i0, lanes, x);
  _mm512_mask_storeu_pd(p->x[1] + i0, lanes, y);
  __mmask8 inside = 0;
  for (int w = 0; w < s->nwalls; w++) {
    const struct sph_wall *rw = &s->walls[w];
    if (!rw->is_box) continue;
    const double x0 = rw->box[0] + rw->disp[0], x1 = rw->box[1] + rw->disp[0];
    const double y0 = rw->box[2] + rw->disp[1], y1 = rw->box[3] + rw->disp[1];
    inside |= _mm512_cmp_pd_mask(x, _mm512_set1_pd(x0), _CMP_GT_OQ) &
              _mm512_cmp_pd_mask(x, _mm512_set1_pd(x1), _CMP_LT_OQ) &
              _mm512_cmp_pd_mask(y, _mm512_set1_pd(y0), _CMP_GT_OQ) &
              _mm512_cmp_pd_mask(y, _mm512_set1_pd(y1), _CMP_LT_OQ);
  }
  long contacts = 0;
  inside &= lanes;
  for (int l = 0; l < 8; l++)
    if (inside & (1u << l))
      contacts += wall_contact(s, &p->x[0][i0 + l], &p->x[1][i0 + l], &p->v[0][i0 + l],
                               &p->v[1][i0 + l]);
  __m512d rho = _mm512_loadu_pd(p->rho + i0) + vdt * _mm512_loadu_pd(p->drho + i0);
  const __m512d lo = _mm512_set1_pd(s->cfg.density_min * m->rho0);
  const __m512d hi = _mm512_set1_pd(s->cfg.density_max * m->rho0);
  rho = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(rho, lo, _CMP_LT_OQ), rho, lo);
  rho = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(rho, hi, _CMP_GT_OQ), rho, hi);
  _mm512_mask_storeu_pd(p->rho + i0, lanes, rho);
  const __m512d l00 = _mm512_loadu_pd(p->l[0] + i0), l01 = _mm512_loadu_pd(p->l[1] + i0);
  const __m512d l10 = _mm512_loadu_pd(p->l[2] + i0), l11 = _mm512_loadu_pd(p->l[3] + i0);
  double sig[6][8], deps[6][8], dep[8];
  const __m512d zero = _mm512_setzero_pd();
  _mm512_storeu_pd(deps[0], vdt * l00);
  _mm512_storeu_pd(deps[1], vdt * l11);
  _mm512_storeu_pd(deps[2], zero);
  _mm512_storeu_pd(deps[3], vdt * _mm512_set1_pd(0.5) * (l01 + l10));
  _mm512_storeu_pd(deps[4], zero);
  _mm512_storeu_pd(deps[5], zero);
  for (int q = 0; q < 6; q++) _mm512_storeu_pd(sig[q], _mm512_loadu_pd(p->sig[q] + i0));
  m->model->update8(&m->par, sig, (const double(*)[8])deps, p->eps_p + i0, dep, lanes);
  /* Jaumann: sigma += dt (w sigma - sigma w), w_xy = (l_xy - l_yx)/2 */
  const __m512d w = _mm512_set1_pd(0.5) * (l01 - l10) * vdt;
  const __m512d sxx = _mm512_loadu_pd(sig[S_XX]), syy = _mm512_loadu_pd(sig[S_YY]);
  const __m512d sxy = _mm512_loadu_pd(sig[S_XY]);
  _mm512_storeu_pd(sig[S_XX], sxx + _mm512_set1_pd(2.0) * w * sxy);
  _mm512_storeu_pd(sig[S_YY], syy - _mm512_set1_pd(2.0) * w * sxy);
  _mm512_storeu_pd(sig[S_XY], sxy + w * (syy - sxx));
  for (int q = 0; q < 6; q++) _mm512_mask_storeu_pd(p->sig[q] + i0, lanes, _mm512_loadu_pd(sig[q]));
  const __m512d dp = _mm512_loadu_pd(dep);
  _mm512_mask_storeu_pd(p->eps_p + i0, lanes, _mm512_loadu_pd(p->eps_p + i0) + dp);
  _mm512_mask_storeu_pd(p->dplastic + i0, lanes, dp / vdt);
  return contacts;
}
#endif

static void symplectic_euler_advance(struct sph_sim *s, size_t begin, size_t end) {
  struct sph_particles *p = &s->p;
  long contacts = 0;
#if SPH_HAVE_AVX512
  if (sph_simd_available()) {
    /* blocks of 8 particles whose soil has one material with update8 as
     * vectors, the others (mixed blocks, models without update8) below one
     * by one */
    const size_t nblk = (end - begin) / 8;
#pragma omp parallel for schedule(static) reduction(+ : contacts)
    for (size_t k = 0; k < nblk; k++) {
      const size_t i0 = begin + 8 * k;
      __mmask8 lanes = 0;
      int mat = -1, mixed = 0;
      for (int l = 0; l < 8; l++) {
        if (p->kind[i0 + l] != sph_kind_soil) continue;
        lanes |= (__mmask8)(1u << l);
        if (mat < 0) mat = p->material[i0 + l];
        else if (p->material[i0 + l] != mat) mixed = 1;
      }
      if (!lanes) continue;
      if (!mixed && s->mat[mat].model->update8) {
        contacts += advance8(s, i0, lanes, &s->mat[mat]);
        continue;
      }
      for (int l = 0; l < 8; l++)
        if (lanes & (1u << l)) contacts += advance_one(s, i0 + l);
    }
    for (size_t i = begin + 8 * nblk; i < end; i++)
      if (p->kind[i] == sph_kind_soil) contacts += advance_one(s, i);
#pragma omp atomic
    s->wall_contacts += contacts;
    return;
  }
#endif
#pragma omp parallel for schedule(static) reduction(+ : contacts)
  for (size_t i = begin; i < end; i++)
    if (p->kind[i] == sph_kind_soil) contacts += advance_one(s, i);
#pragma omp atomic
  s->wall_contacts += contacts;
}

const struct sph_integrator sph_integrator_symplectic_euler = {
    .name = "symplectic_euler", .advance = symplectic_euler_advance};
