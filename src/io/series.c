/* series.csv: one row of global measures per call, written by rank 0 and
 * flushed at once so that a killed run keeps every row it printed. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/io/output.h"

const char sph_output_series_header[] =
    "step,stage,time,shortening,dt,kinetic,w_internal,w_gravity,v_rms,v_max,"
    "a_rms,mass,area,n_soil,n_wall,elastic,kinetic_ratio,inertial";

int output_series_header(FILE *f, const struct sph_config *cfg) {
  if (fprintf(f, "%s", sph_output_series_header) < 0) return -1;
  for (int w = 0; cfg && w < cfg->nwalls; w++) {
    const char *n = cfg->walls[w].name;
    if (fprintf(f, ",F_x.%s,F_y.%s,M.%s", n, n, n) < 0) return -1;
  }
  /* the particle ledger of the processes (docs/output.md) */
  if (cfg && cfg->nprocesses > 0 &&
      fprintf(f, ",n_initial,n_added,n_removed,mass_initial,mass_added,mass_removed") < 0)
    return -1;
  return fprintf(f, "\n");
}

void output_series(struct sph_output *o, const struct sph_diagnostics *d) {
  output_series_counted(o);
  FILE *f = output_series_stream(o);
  if (!f) return; /* not rank 0 */
  int r = fprintf(f,
                  "%ld,%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,"
                  "%.10g,%.10g,%.10g,%ld,%ld,%.10g,%.10g,%.10g",
                  d->step, d->stage, d->time, d->shortening, d->dt, d->kinetic,
                  d->w_internal, d->w_gravity, d->v_rms, d->v_max, d->a_rms,
                  d->mass, d->area, d->n_soil, d->n_wall, d->elastic, d->kinetic_ratio,
                  d->inertial);
  for (int w = 0; r >= 0 && w < d->nwalls; w++) /* the soil's force on each wall */
    r = fprintf(f, ",%.10g,%.10g,%.10g", d->wall_force[w][0], d->wall_force[w][1],
                d->wall_force[w][2]);
  if (r >= 0 && d->ledger)
    r = fprintf(f, ",%ld,%ld,%ld,%.10g,%.10g,%.10g", d->n_initial, d->n_added, d->n_removed,
                d->mass_initial, d->mass_added, d->mass_removed);
  if (r >= 0) r = fprintf(f, "\n");
  if (r < 0 || fflush(f) != 0)
    sph_error("cannot write %s/series.csv: %s", output_dir(o), strerror(errno));
}
