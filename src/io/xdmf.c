/* snapshots.xdmf: the ParaView index of the snapshots. A Temporal
 * collection of Uniform grids (Polyvertex topology), one per snapshot, whose
 * geometry and attributes point at the datasets of snap_NNNNN.h5. Rewritten
 * whole after every snapshot through a temporary file and rename, so a
 * reader never sees a half-written index. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "sandsph/io/output.h"

static void data_item(FILE *f, const char *indent, const struct sph_output_field *fl,
                      long long n, const char *file) {
  const char *nt = fl->type == sph_output_f64 ? "Float" : "Int";
  int prec = fl->type == sph_output_i32 ? 4 : 8;
  if (fl->ncomp == 1)
    fprintf(f, "%s<DataItem Dimensions=\"%lld\"", indent, n);
  else
    fprintf(f, "%s<DataItem Dimensions=\"%lld %d\"", indent, n, fl->ncomp);
  fprintf(f, " NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">%s:/%s</DataItem>\n",
          nt, prec, file, fl->name);
}

static void write_grid(FILE *f, const struct sph_output_entry *e,
                       const struct sph_output_field *fields, int nfields) {
  char name[32];
  snprintf(name, sizeof name, "%s", e->file);
  char *dot = strchr(name, '.');
  if (dot) *dot = '\0';
  fprintf(f, "      <Grid Name=\"%s\" GridType=\"Uniform\">\n", name);
  fprintf(f, "        <Time Value=\"%.17g\"/>\n", e->time);
  /* one vertex cell per particle: ParaView's Xdmf3 readers make cells only
   * from an explicit connectivity; gid is a permutation of 0..n-1 (every
   * particle is in the snapshot), so it serves without another dataset,
   * but where processes added or removed particles (ids with gaps) the
   * file has its own "vertex" = 0..n-1 */
  fprintf(f,
          "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%lld\""
          " NodesPerElement=\"1\">\n",
          e->n);
  fprintf(f, "          <DataItem Dimensions=\"%lld\" NumberType=\"Int\" Precision=\"8\""
             " Format=\"HDF\">%s:/%s</DataItem>\n", e->n, e->file, e->vertex ? "vertex" : "gid");
  fprintf(f, "        </Topology>\n");
  const struct sph_output_field *pos = NULL;
  for (int k = 0; k < nfields; k++)
    if (strcmp(fields[k].name, "position") == 0) pos = &fields[k];
  if (!pos) sph_error("no position dataset in the snapshot field table");
  fprintf(f, "        <Geometry GeometryType=\"XYZ\">\n");
  data_item(f, "          ", pos, e->n, e->file);
  fprintf(f, "        </Geometry>\n");
  for (int k = 0; k < nfields; k++) {
    const struct sph_output_field *fl = &fields[k];
    fprintf(f, "        <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Node\">\n",
            fl->name, fl->xdmf);
    data_item(f, "          ", fl, e->n, e->file);
    fprintf(f, "        </Attribute>\n");
  }
  fprintf(f, "      </Grid>\n");
}

int output_xdmf_write(const char *dir, const struct sph_output_entry *e, int count,
                      const struct sph_output_field *fields, int nfields) {
  size_t len = strlen(dir) + 32;
  char *path = sph_malloc(len), *tmp = sph_malloc(len);
  snprintf(path, len, "%s/snapshots.xdmf", dir);
  snprintf(tmp, len, "%s/snapshots.xdmf.tmp", dir);
  int rc = -1, saved = 0;
  FILE *f = fopen(tmp, "w");
  if (!f) {
    saved = errno;
    goto done;
  }
  fprintf(f, "<?xml version=\"1.0\" ?>\n");
  fprintf(f, "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n");
  fprintf(f, "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n");
  fprintf(f, "  <Domain>\n");
  fprintf(f, "    <Grid Name=\"particles\" GridType=\"Collection\" "
             "CollectionType=\"Temporal\">\n");
  for (int i = 0; i < count; i++) write_grid(f, &e[i], fields, nfields);
  fprintf(f, "    </Grid>\n  </Domain>\n</Xdmf>\n");
  if (ferror(f)) {
    saved = errno ? errno : EIO;
    fclose(f);
    remove(tmp);
    goto done;
  }
  if (fclose(f) != 0) {
    saved = errno;
    remove(tmp);
    goto done;
  }
  if (rename(tmp, path) != 0) {
    saved = errno;
    remove(tmp);
    goto done;
  }
  rc = 0;
done:
  free(path);
  free(tmp);
  if (rc) errno = saved;
  return rc;
}
