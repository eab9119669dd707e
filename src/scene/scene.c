/* Particles of a scene: soil on a lattice inside the regions, walls as
 * lattice boxes, layered segments, filled polygons or discs. Every rank builds
 * the same global list in the same order (so global ids do not depend on
 * the rank count) and keeps the particles of its own columns. */
#include "sandsph/scene/scene.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/core/polygon.h"
#include "sandsph/parallel/decomposition.h"
#include "sandsph/scene/jitter.h"
#include "sandsph/walls/shapes.h"

static int region_contains(const struct sph_region_config *r, double x, double y) {
  if (r->shape == sph_shape_box)
    return x >= r->box[0] && x <= r->box[1] && y >= r->box[2] && y <= r->box[3];
  return polygon_contains(r->vertices, r->nvertices, x, y);
}

static double region_bottom(const struct sph_region_config *r) {
  if (r->shape == sph_shape_box) return r->box[2];
  double y = r->vertices[1];
  for (int i = 1; i < r->nvertices; i++)
    if (r->vertices[2 * i + 1] < y) y = r->vertices[2 * i + 1];
  return y;
}

/* "prefix.name" for messages (static buffer: one message at a time) */
static const char *sec_name(const char *prefix, const char *name) {
  static char buf[2 * SPH_NAME_MAX + 2];
  snprintf(buf, sizeof buf, "%s.%s", prefix, name);
  return buf;
}

struct candidate {
  double x, y;
  int kind, index; /* material (soil) or wall index */
  int marker;
};

void scene_build(struct sph_sim *s, int *nerrors) {
  const struct sph_config *c = &s->cfg;
  const double dx = c->spacing;
  const double *dom = c->domain;
  const int nx = (int)floor((dom[1] - dom[0]) / dx + 1e-9);
  const int ny = (int)floor((dom[3] - dom[2]) / dx + 1e-9);
  size_t cap = (size_t)nx * ny + 16, n = 0;
  for (int w = 0; w < c->nwalls; w++) {
    const struct wall_shape *sh = wall_shape_of(c->walls[w].shape);
    if (sh->place) cap += sh->place(&c->walls[w], dx, NULL);
  }
  struct candidate *cand = sph_malloc(cap * sizeof *cand);
  int overlap_reported[SPH_MAX_REGIONS + SPH_MAX_WALLS] = {0};

  /* the lattice: walls (boxes) and soil (regions, highest priority wins) */
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      double x = dom[0] + (i + 0.5) * dx, y = dom[2] + (j + 0.5) * dx;
      int wall = -1, wall_inside = 0;
      for (int w = 0; w < c->nwalls && wall < 0; w++) {
        const struct wall_shape *sh = wall_shape_of(c->walls[w].shape);
        const int on = sh->on_lattice ? sh->on_lattice(&c->walls[w], dx, x, y) : 0;
        if (on) {
          wall = w;
          wall_inside = on == 2;
        }
      }
      int best = -1, tie = -1;
      for (int r = 0; r < c->nregions; r++) {
        if (!region_contains(&c->regions[r], x, y)) continue;
        if (best < 0 || c->regions[r].priority > c->regions[best].priority) {
          best = r;
          tie = -1;
        } else if (c->regions[r].priority == c->regions[best].priority) {
          tie = r;
        }
      }
      if (best >= 0 && tie >= 0 && !overlap_reported[tie]) {
        overlap_reported[tie] = 1;
        config_report(c, c->regions[tie].line, sec_name("region", c->regions[tie].name), NULL,
                      "overlaps region '%s' at (%g, %g) with the same priority "
                      "%d; give one a higher 'priority'",
                      c->regions[best].name, x, y, c->regions[best].priority);
        (*nerrors)++;
      }
      if (wall >= 0 && best >= 0 && wall_inside) {
        if (!overlap_reported[SPH_MAX_REGIONS + wall]) {
          overlap_reported[SPH_MAX_REGIONS + wall] = 1;
          config_report(c, c->walls[wall].line, sec_name("wall", c->walls[wall].name), NULL,
                        "overlaps soil region '%s' at (%g, %g)",
                        c->regions[best].name, x, y);
          (*nerrors)++;
        }
        continue;
      } /* a point on the wall's face that a region also holds is the wall's */
      if (wall >= 0) {
        cand[n++] = (struct candidate){x, y, sph_kind_wall, wall, 0};
      } else if (best >= 0) {
        const struct sph_region_config *rc = &c->regions[best];
        int marker = rc->marker_offset;
        if (rc->marker_thickness > 0)
          marker += (int)floor((y - region_bottom(rc)) / rc->marker_thickness);
        cand[n++] = (struct candidate){x, y, sph_kind_soil, rc->material_id, marker};
      }
    }
  /* placed walls (segments, polygons, circles) push soil out of what they occupy */
  for (int w = 0; w < c->nwalls; w++) {
    const struct sph_wall_config *wc = &c->walls[w];
    const struct wall_shape *sh = wall_shape_of(wc->shape);
    if (!sh->place) continue;
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
      if (!(cand[i].kind == sph_kind_soil && sh->occupies(wc, dx, cand[i].x, cand[i].y)))
        cand[k++] = cand[i];
    n = k;
    size_t first = n;
    const int np = sh->place(wc, dx, NULL);
    double *xy = sph_malloc(2 * (size_t)np * sizeof(double) + 1);
    sh->place(wc, dx, xy);
    for (int q = 0; q < np; q++) {
      cand[n].x = xy[2 * q];
      cand[n++].y = xy[2 * q + 1];
    }
    free(xy);
    for (size_t i = first; i < n; i++) {
      cand[i].kind = sph_kind_wall;
      cand[i].index = w;
      cand[i].marker = 0;
      if (cand[i].x < dom[0] || cand[i].x > dom[1] || cand[i].y < dom[2] ||
          cand[i].y > dom[3]) {
        config_report(c, wc->line, sec_name("wall", wc->name), NULL,
                      "its %d particle layers reach outside the domain at (%g, %g)",
                      wc->layers, cand[i].x, cand[i].y);
        (*nerrors)++;
        break;
      }
    }
  }
  size_t nsoil = 0;
  for (size_t i = 0; i < n; i++) nsoil += cand[i].kind == sph_kind_soil;
  for (int r = 0; r < c->nregions; r++) {
    size_t cnt = 0;
    for (size_t i = 0; i < n; i++)
      if (cand[i].kind == sph_kind_soil && region_contains(&c->regions[r], cand[i].x, cand[i].y))
        cnt++;
    if (cnt == 0) {
      config_report(c, c->regions[r].line, sec_name("region", c->regions[r].name), NULL,
                    "holds no particle at spacing %g m (too small, or covered "
                    "by walls or other regions)", dx);
      (*nerrors)++;
    }
  }
  if (*nerrors) {
    free(cand);
    return;
  }
  /* replicas: soil off its lattice point by a hash of its global id (= i),
   * before the decomposition so every rank moves the same particles alike */
  if (c->jitter > 0.0)
    for (size_t i = 0; i < n; i++)
      if (cand[i].kind == sph_kind_soil) {
        double ox, oy;
        lattice_jitter((int64_t)i, (uint64_t)c->jitter_seed, c->jitter * dx, &ox, &oy);
        cand[i].x += ox;
        cand[i].y += oy;
      }

  /* decomposition from the particle count per cell */
  const int ncx = s->grid.ncx, ncy = s->grid.ncy;
  double *cost = sph_calloc((size_t)ncx * ncy + 1, sizeof(double));
  for (size_t i = 0; i < n; i++)
    cost[(size_t)grid_column_of(&s->grid, cand[i].x) * ncy + grid_row_of(&s->grid, cand[i].y)] += 1.0;
  char why[256];
  const int py = decomposition_ranks_y(c->ranks_y, s->nranks, ncx, ncy, why, sizeof why);
  if (!py) {
    config_report(c, config_key_line(c, "parallel", "ranks_y"), "parallel", "ranks_y", "%s",
                  why);
    (*nerrors)++;
    free(cost);
    free(cand);
    return;
  }
  decomposition_init(&s->par.dec, s->nranks, py);
  decomposition_split(&s->par.dec, cost, ncx, ncy);
  free(cost);
  decomposition_apply(s);

  s->n_soil_global = (int64_t)nsoil;
  s->n_wall_global = (int64_t)(n - nsoil);
  struct sph_particles *p = &s->p;
  for (size_t i = 0; i < n; i++) {
    if (decomposition_owner(&s->par.dec, grid_column_of(&s->grid, cand[i].x),
                            grid_row_of(&s->grid, cand[i].y)) != s->rank)
      continue;
    size_t k = particles_append(p);
    p->gid[k] = (int64_t)i;
    p->kind[k] = (uint8_t)cand[i].kind;
    p->x[0][k] = p->x0[0][k] = p->xr[0][k] = cand[i].x;
    p->x[1][k] = p->x0[1][k] = p->xr[1][k] = cand[i].y;
    p->marker[k] = cand[i].marker;
    if (cand[i].kind == sph_kind_soil) {
      p->material[k] = (int16_t)cand[i].index;
      p->rho[k] = s->mat[cand[i].index].rho0;
      p->mass[k] = p->rho[k] * dx * dx;
    } else {
      p->wall[k] = (int16_t)cand[i].index;
      p->rho[k] = s->wall_rho;
      p->mass[k] = s->wall_rho * dx * dx;
    }
  }
  p->n_owned = p->n;
  free(cand);
}
