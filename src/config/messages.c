/* Input-error messages ("file:line: [section] key: message", or
 * "--set section.key=value: message") and the "did you mean" suggestions. */
#include "sandsph/config/config.h"
#include "sandsph/core/error.h"
#include "internal.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Optimal string alignment distance (Levenshtein plus transpositions). */
int cfg_str_distance(const char *a, const char *b) {
  size_t na = strlen(a), nb = strlen(b);
  if (na > 63 || nb > 63) return 99;
  int d[64][64];
  for (size_t i = 0; i <= na; i++) d[i][0] = (int)i;
  for (size_t j = 0; j <= nb; j++) d[0][j] = (int)j;
  for (size_t i = 1; i <= na; i++)
    for (size_t j = 1; j <= nb; j++) {
      int cost = a[i - 1] != b[j - 1];
      int v = d[i - 1][j] + 1;
      if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
      if (d[i - 1][j - 1] + cost < v) v = d[i - 1][j - 1] + cost;
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
          d[i - 2][j - 2] + 1 < v)
        v = d[i - 2][j - 2] + 1;
      d[i][j] = v;
    }
  return d[na][nb];
}

/* Keeps the closest candidate within distance 2. */
void cfg_suggest_consider(const char *word, const char *cand,
                             const char **best, int *bestd) {
  int d = cfg_str_distance(word, cand);
  if (d <= 2 && d < *bestd) {
    *best = cand;
    *bestd = d;
  }
}

/* ---- messages --------------------------------------------------------- */

static void where_vprint(FILE *out, const struct sph_config *cfg, int where,
                         const char *section, const char *key, const char *fmt,
                         va_list ap) {
  if (where > 0)
    fprintf(out, "%s:%d: ", cfg->source, where);
  else if (where < 0 && -where <= cfg->noverrides)
    fprintf(out, "--set %s: ", cfg->override_text[-where - 1]);
  else
    fprintf(out, "%s: ", cfg->source);
  if (section) fprintf(out, "[%s] ", section);
  if (key) fprintf(out, "%s: ", key);
  vfprintf(out, fmt, ap);
  fputc('\n', out);
}

/* Prints a located line without counting it. */
static void cfg_load_error_print(struct load_state *st, int where, const char *section,
                                 const char *key, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
static void cfg_load_error_print(struct load_state *st, int where, const char *section,
                                 const char *key, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  where_vprint(st->err, st->cfg, where, section, key, fmt, ap);
  va_end(ap);
}

__attribute__((format(printf, 5, 6))) void
cfg_load_error(struct load_state *st, int where, const char *section,
           const char *key, const char *fmt, ...) {
  st->nerrors++;
  if (sph_rank() != 0) return;
  va_list ap;
  va_start(ap, fmt);
  where_vprint(st->err, st->cfg, where, section, key, fmt, ap);
  va_end(ap);
}

/* Error about key `key` of a section: at the line that set it, else at the
 * section header. */
__attribute__((format(printf, 5, 6))) void
cfg_load_key_error(struct load_state *st, int sec, int inst, const char *key,
               const char *fmt, ...) {
  char label[2 * SPH_NAME_MAX];
  cfg_section_label(st->cfg, sec, inst, label, sizeof label);
  int where = cfg_header_line(st->cfg, sec, inst);
  int k = key ? cfg_key_index(sec, key) : -1;
  if (k >= 0 && *cfg_key_where(st->cfg, sec, inst, k) != 0)
    where = *cfg_key_where(st->cfg, sec, inst, k);
  st->nerrors++;
  if (sph_rank() != 0) return;
  va_list ap;
  va_start(ap, fmt);
  where_vprint(st->err, st->cfg, where, label, key, fmt, ap);
  va_end(ap);
}

/* A warning about key `key`, located as cfg_load_key_error; not counted. */
__attribute__((format(printf, 5, 6))) void
cfg_load_key_warning(struct load_state *st, int sec, int inst, const char *key,
                     const char *fmt, ...) {
  char label[2 * SPH_NAME_MAX], msg[1024];
  cfg_section_label(st->cfg, sec, inst, label, sizeof label);
  int where = cfg_header_line(st->cfg, sec, inst);
  int k = key ? cfg_key_index(sec, key) : -1;
  if (k >= 0 && *cfg_key_where(st->cfg, sec, inst, k) != 0)
    where = *cfg_key_where(st->cfg, sec, inst, k);
  if (sph_rank() != 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  cfg_load_error_print(st, where, label, key, "warning: %s", msg);
}

void config_report(const struct sph_config *cfg, int line, const char *section,
                   const char *key, const char *fmt, ...) {
  if (sph_rank() != 0) return;
  int where = line;
  int sec, inst;
  /* A value from --set has no line: name the option instead. */
  if (where == 0 && section && key && cfg_label_resolve(cfg, section, &sec, &inst) == 0) {
    int k = cfg_key_index(sec, key);
    if (k >= 0) {
      int w = *cfg_key_where((struct sph_config *)cfg, sec, inst < 0 ? 0 : inst, k);
      if (w < 0) where = w;
    }
  }
  va_list ap;
  va_start(ap, fmt);
  where_vprint(stderr, cfg, where, section, key, fmt, ap);
  va_end(ap);
  fflush(stderr);
}

int config_key_line(const struct sph_config *cfg, const char *section,
                    const char *key) {
  int sec, inst;
  if (!section || cfg_label_resolve(cfg, section, &sec, &inst) != 0) return 0;
  if (inst < 0) inst = 0;
  int k = key ? cfg_key_index(sec, key) : -1;
  if (k >= 0) {
    int w = *cfg_key_where((struct sph_config *)cfg, sec, inst, k);
    if (w > 0) return w;
    if (w < 0) return 0;
  }
  return cfg_header_line(cfg, sec, inst);
}

int config_find_material(const struct sph_config *cfg, const char *name) {
  for (int i = 0; i < cfg->nmaterials; i++)
    if (strcmp(cfg->materials[i].name, name) == 0) return i;
  return -1;
}

