/* Unit test of the vector integrator (time/symplectic_euler.c, the lane
 * source advance_lanes.h, with Drucker-Prager's update8 of the same
 * variant, the lane source constitutive/drucker_prager_lanes.h): the same
 * particles advanced by each vector variant this build has and this CPU
 * runs (portable always) and by the scalar loop (the reference) must agree
 * bit for bit, with lanes that are walls, lanes pushed inside a box wall
 * (wall_contact), elastic, cone and apex returns and density clamping
 * among them. And each variant's update8 alone against dp_update (its
 * W = 1 instance) lane by lane, for every one of the 256 lane masks, the
 * lanes outside the mask untouched. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sandsph/constitutive/model.h"
#include "sandsph/core/simd.h"
#include "sandsph/time/integrator.h"

enum { N = 203 }; /* not a multiple of 8: the scalar tail too */

static unsigned long long lcg = 12345ULL;
static double uni(void) { /* [-1, 1) */
  lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(lcg >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

static void setup(struct sph_sim *s) {
  memset(s, 0, sizeof *s);
  particles_init(&s->p);
  particles_reserve(&s->p, N);
  const struct constitutive_input in = {.young = 2e5, .poisson = 0.3, .friction = 32,
                                        .dilation = 0, .cohesion = 10, .dp_match = 0};
  s->nmat = 1;
  s->mat[0].model = constitutive_model(constitutive_drucker_prager);
  s->mat[0].model->init(&s->mat[0].par, &in);
  s->mat[0].rho0 = 1560;
  s->cfg.density_min = 0.9;
  s->cfg.density_max = 1.1;
  s->dt = 2e-5;
  s->nwalls = 1; /* the base: a box below y = 0.01 */
  s->walls[0].is_box = 1;
  s->walls[0].box[0] = 0.0; s->walls[0].box[1] = 1.0;
  s->walls[0].box[2] = -0.01; s->walls[0].box[3] = 0.01;
  s->walls[0].normal[1] = 1.0;
  s->walls[0].vnow[0] = -0.02;
  lcg = 12345ULL;
  for (int k = 0; k < N; k++) {
    const size_t i = particles_append(&s->p);
    struct sph_particles *p = &s->p;
    p->kind[i] = (k % 11 == 3) ? sph_kind_wall : sph_kind_soil;
    p->material[i] = 0;
    p->x[0][i] = 0.5 + 0.4 * uni();
    p->x[1][i] = (k % 5 == 0) ? 0.0101 + 0.00005 * uni() : 0.05 + 0.03 * uni();
    p->v[0][i] = 0.1 * uni();
    p->v[1][i] = (k % 5 == 0) ? -20.0 : 0.1 * uni(); /* some land inside the base */
    p->a[0][i] = 100 * uni();
    p->a[1][i] = 100 * uni();
    p->rho[i] = 1560 * (1.0 + 0.12 * uni()); /* some clamped */
    p->drho[i] = 1e4 * uni();
    for (int q = 0; q < 4; q++) p->l[q][i] = 50 * uni();
    const double pr = (k % 7 == 0) ? 200.0 : -500.0 * (1.0 + uni()); /* tension: apex */
    p->sig[S_XX][i] = pr + 300 * uni();
    p->sig[S_YY][i] = pr + 300 * uni();
    p->sig[S_ZZ][i] = pr + 300 * uni();
    p->sig[S_XY][i] = 200 * uni();
    p->eps_p[i] = 0.01 * (1 + uni());
  }
}

/* Advances the particles with variant v and with the scalar loop; 1 if
 * every field agrees bit for bit and the scene has every case. */
static int compare(enum sph_lanes_isa v) {
  static struct sph_sim a, b;
  setup(&a);
  setup(&b);
  sph_lanes_force(v);
  const struct sph_advance_in ia = integrator_input(&a), ib = integrator_input(&b);
  sph_integrator_symplectic_euler.advance(&ia, 0, N);
  sph_lanes_force(SPH_LANES_SCALAR);
  sph_integrator_symplectic_euler.advance(&ib, 0, N);
  sph_lanes_force(SPH_LANES_NISA);
  int bad = 0, apex = 0, clamped = 0;
  double **fa[SPH_MAX_FIELDS], **fb[SPH_MAX_FIELDS];
  const int nf = particles_double_arrays(&a.p, fa);
  particles_double_arrays(&b.p, fb);
  for (int f = 0; f < nf; f++)
    if (memcmp(*fa[f], *fb[f], N * sizeof(double))) {
      printf("  field %s differs\n", particles_double_field_names()[f]);
      bad++;
    }
  for (int i = 0; i < N; i++) {
    if (a.p.kind[i] != sph_kind_soil) continue;
    apex += a.p.sig[S_XY][i] == 0.0 && a.p.dplastic[i] > 0.0;
    clamped += a.p.rho[i] == 0.9 * 1560 || a.p.rho[i] == 1.1 * 1560;
  }
  printf("  %s: %ld wall contacts (scalar %ld), %d apex returns, %d densities clamped\n",
         sph_lanes_isa_names[v], a.wall_contacts, b.wall_contacts, apex, clamped);
  const int ok = !bad && a.wall_contacts == b.wall_contacts && a.wall_contacts > 0 && apex > 0 &&
                 clamped > 0;
  printf("  [%s] %s lanes and the scalar integrator bit-identical on %d particles (%d fields "
         "differ)\n", ok ? "ok" : "FAIL", sph_lanes_isa_names[v], N, bad);
  particles_free(&a.p);
  particles_free(&b.p);
  return ok;
}

/* Drucker-Prager's update8 of variant v against its update lane by lane
 * on random states (elastic, cone and apex returns; phi = 32 and 0, the
 * latter without an apex), every lane mask; 1 if bit-identical. */
static int compare_update8(enum sph_lanes_isa v) {
  const struct constitutive_model *m = constitutive_model(constitutive_drucker_prager);
  if (!m->update8[v]) {
    printf("  [FAIL] %s: drucker_prager has no update8 for these lanes\n", sph_lanes_isa_names[v]);
    return 0;
  }
  int bad = 0, seen[3] = {0, 0, 0};
  for (int f = 0; f < 2; f++) {
    const struct constitutive_input in = {.young = 2e5, .poisson = 0.3, .friction = f ? 0 : 32,
                                          .dilation = 0, .cohesion = 10, .dp_match = 0};
    struct constitutive_params par;
    m->init(&par, &in);
    lcg = 999ULL + (unsigned)f;
    for (unsigned lanes = 0; lanes < 256; lanes++) {
      double sig[6][8], deps[6][8], eps_p[8], dep[8], ref[6][8], rdep[8];
      for (int l = 0; l < 8; l++) {
        const double pr = (l % 3 == 0) ? 200.0 : -500.0 * (1.0 + uni()); /* tension: apex */
        for (int q = 0; q < 6; q++) {
          sig[q][l] = (q < 3 ? pr : 0.0) + 300 * uni();
          deps[q][l] = 1e-3 * uni() * (l % 4 == 1 ? 1e-3 : 1.0); /* small: elastic */
        }
        eps_p[l] = 0.01 * (1 + uni());
        dep[l] = rdep[l] = -1.0; /* untouched outside the mask */
      }
      memcpy(ref, sig, sizeof ref);
      for (int l = 0; l < 8; l++) {
        if (!(lanes >> l & 1)) continue;
        double sl[6], dl[6];
        for (int q = 0; q < 6; q++) { sl[q] = ref[q][l]; dl[q] = deps[q][l]; }
        seen[m->update(&par, sl, dl, &eps_p[l], &rdep[l])]++;
        for (int q = 0; q < 6; q++) ref[q][l] = sl[q];
      }
      m->update8[v](&par, sig, (const double(*)[8])deps, eps_p, dep, lanes);
      bad += memcmp(sig, ref, sizeof sig) != 0 || memcmp(dep, rdep, sizeof dep) != 0;
    }
  }
  const int ok = !bad && seen[0] && seen[1] && seen[2];
  printf("  [%s] %s update8 == drucker_prager's update lane by lane, bit for bit, over the 256 "
         "lane masks (%d elastic, %d cone, %d apex lanes; %d masks differ)\n", ok ? "ok" : "FAIL",
         sph_lanes_isa_names[v], seen[0], seen[1], seen[2], bad);
  return ok;
}

int main(void) {
  int failures = 0;
  for (int v = SPH_LANES_PORTABLE; v < SPH_LANES_NISA; v++) {
    if (!sph_lanes_supported((enum sph_lanes_isa)v)) {
#if SPH_HAVE_X86_LANES
      printf("  [--] the %s lanes: not on this CPU, not run here\n", sph_lanes_isa_names[v]);
#endif
      continue;
    }
    failures += !compare((enum sph_lanes_isa)v);
    failures += !compare_update8((enum sph_lanes_isa)v);
  }
  printf("test_integrator: %s\n", failures ? "FAILED" : "all checks passed");
  return failures ? 1 : 0;
}
