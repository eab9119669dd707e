/* INI parsing through inih, --set overrides, validation against the schema
 * (schema.c) and the consistency checks, all before any work.
 *
 * inih is driven through ini_parse_stream with our own line reader: the
 * packaged inih does not report line numbers to the handler, strips only
 * " ;" comments, joins indented lines to the previous value and cuts lines
 * at 200 bytes. The reader counts lines, strips " ;" and " #" comments and
 * leading blanks (no continuation lines), handles section headers itself
 * (inih does not announce empty sections) and reports malformed lines, so
 * inih only ever sees "key = value" lines. Values too long for inih's
 * buffer are kept aside and handed over as a marker. */
#include "sandsph/config/config.h"
#include "sandsph/core/error.h"
#include "internal.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

/* ---- small helpers ---------------------------------------------------- */

static char *str_trim(char *s) {
  while (isspace((unsigned char)*s)) s++;
  size_t n = strlen(s);
  while (n > 0 && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
  return s;
}

/* Zero-fills the field so that equal configurations compare equal bytewise. */
void cfg_str_store(char *dst, size_t cap, const char *src) {
  memset(dst, 0, cap);
  strncpy(dst, src, cap - 1);
}

/* Optimal string alignment distance (Levenshtein plus transpositions). */
static int str_distance(const char *a, const char *b) {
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
  int d = str_distance(word, cand);
  if (d <= 2 && d < *bestd) {
    *best = cand;
    *bestd = d;
  }
}

int cfg_section_index(const char *name) {
  for (int i = 0; i < config_nsections; i++)
    if (strcmp(config_sections[i].name, name) == 0) return i;
  return -1;
}

int cfg_key_index(int sec, const char *name) {
  const struct config_section *s = &config_sections[sec];
  for (int k = 0; k < s->nkeys; k++)
    if (strcmp(s->keys[k].name, name) == 0) return k;
  return -1;
}

int cfg_instance_count(const struct sph_config *cfg, int sec) {
  return *(const int *)((const char *)cfg + config_sections[sec].count_offset);
}

void *cfg_section_base(struct sph_config *cfg, int sec, int inst) {
  const struct config_section *s = &config_sections[sec];
  if (!s->instance) return cfg;
  return (char *)cfg + s->array_offset + (size_t)inst * s->stride;
}

const void *cfg_section_cbase(const struct sph_config *cfg, int sec,
                                 int inst) {
  return cfg_section_base((struct sph_config *)cfg, sec, inst);
}

static const char *instance_name(const struct sph_config *cfg, int sec,
                                 int inst) {
  return (const char *)cfg_section_cbase(cfg, sec, inst) +
         config_sections[sec].name_offset;
}

static int *instance_line(struct sph_config *cfg, int sec, int inst) {
  return (int *)((char *)cfg_section_base(cfg, sec, inst) +
                 config_sections[sec].line_offset);
}

static int instance_find(const struct sph_config *cfg, int sec,
                         const char *name) {
  int n = cfg_instance_count(cfg, sec);
  for (int i = 0; i < n; i++)
    if (strcmp(instance_name(cfg, sec, i), name) == 0) return i;
  return -1;
}

/* Where a key was set: see the bookkeeping comment in config.h. */
int *cfg_key_where(struct sph_config *cfg, int sec, int inst, int k) {
  const struct config_section *s = &config_sections[sec];
  if (!s->instance) return &cfg->key_where[sec][k];
  if (s->array_offset == offsetof(struct sph_config, materials))
    return &cfg->material_where[inst][k];
  if (s->array_offset == offsetof(struct sph_config, regions))
    return &cfg->region_where[inst][k];
  return &cfg->wall_where[inst][k];
}

unsigned char *cfg_key_bad(struct load_state *st, int sec, int inst, int k) {
  const struct config_section *s = &config_sections[sec];
  if (!s->instance) return &st->bad_plain[sec][k];
  if (s->array_offset == offsetof(struct sph_config, materials))
    return &st->bad_material[inst][k];
  if (s->array_offset == offsetof(struct sph_config, regions))
    return &st->bad_region[inst][k];
  return &st->bad_wall[inst][k];
}

static int header_line(const struct sph_config *cfg, int sec, int inst) {
  if (!config_sections[sec].instance) return cfg->section_line[sec];
  return *instance_line((struct sph_config *)cfg, sec, inst);
}

void cfg_section_label(const struct sph_config *cfg, int sec, int inst,
                          char *buf, size_t n) {
  if (config_sections[sec].instance)
    snprintf(buf, n, "%s.%s", config_sections[sec].name,
             instance_name(cfg, sec, inst));
  else
    snprintf(buf, n, "%s", config_sections[sec].name);
}

/* Splits "material.sand" into a section and instance; -1 if unknown. */
static int label_resolve(const struct sph_config *cfg, const char *label,
                         int *sec, int *inst) {
  *inst = -1;
  *sec = cfg_section_index(label);
  if (*sec >= 0) return config_sections[*sec].instance ? -1 : 0;
  const char *dot = strchr(label, '.');
  if (!dot) return -1;
  char prefix[SPH_NAME_MAX];
  size_t n = (size_t)(dot - label);
  if (n >= sizeof prefix) return -1;
  memcpy(prefix, label, n);
  prefix[n] = '\0';
  *sec = cfg_section_index(prefix);
  if (*sec < 0 || !config_sections[*sec].instance) return -1;
  *inst = instance_find(cfg, *sec, dot + 1);
  return *inst >= 0 ? 0 : -1;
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
  int where = header_line(st->cfg, sec, inst);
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
  int where = header_line(st->cfg, sec, inst);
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
  if (where == 0 && section && key && label_resolve(cfg, section, &sec, &inst) == 0) {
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
  if (!section || label_resolve(cfg, section, &sec, &inst) != 0) return 0;
  if (inst < 0) inst = 0;
  int k = key ? cfg_key_index(sec, key) : -1;
  if (k >= 0) {
    int w = *cfg_key_where((struct sph_config *)cfg, sec, inst, k);
    if (w > 0) return w;
    if (w < 0) return 0;
  }
  return header_line(cfg, sec, inst);
}

int config_find_material(const struct sph_config *cfg, const char *name) {
  for (int i = 0; i < cfg->nmaterials; i++)
    if (strcmp(cfg->materials[i].name, name) == 0) return i;
  return -1;
}

/* ---- values ----------------------------------------------------------- */

void cfg_range_format(const struct config_key *k, char *buf, size_t n) {
  int lo = k->bounds & config_has_min, hi = k->bounds & config_has_max;
  if (lo && hi)
    snprintf(buf, n, "%c%g, %g%c", (k->bounds & config_min_open) ? '(' : '[',
             k->min, k->max, (k->bounds & config_max_open) ? ')' : ']');
  else if (lo)
    snprintf(buf, n, "%s %g", (k->bounds & config_min_open) ? ">" : ">=", k->min);
  else if (hi)
    snprintf(buf, n, "%s %g", (k->bounds & config_max_open) ? "<" : "<=", k->max);
  else
    buf[0] = '\0';
}

static int range_check(const struct config_key *k, double v, const char *text,
                       char *msg, size_t n) {
  int bad = 0;
  if (k->bounds & config_has_min)
    bad |= (k->bounds & config_min_open) ? !(v > k->min) : !(v >= k->min);
  if (k->bounds & config_has_max)
    bad |= (k->bounds & config_max_open) ? !(v < k->max) : !(v <= k->max);
  if (!bad) return 0;
  char r[96];
  cfg_range_format(k, r, sizeof r);
  if ((k->bounds & config_has_min) && (k->bounds & config_has_max))
    snprintf(msg, n, "must be in %s, got %s", r, text);
  else
    snprintf(msg, n, "must be %s, got %s", r, text);
  return -1;
}

/* 0: ok, -1: not a number, -2: not finite */
static int number_parse(const char *s, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  if (end == s) return -1;
  while (isspace((unsigned char)*end)) end++;
  if (*end) return -1;
  if (!isfinite(*v)) return -2;
  return 0;
}

const char *cfg_enum_name_of(const struct config_key *k, int value) {
  for (const struct config_enum_name *e = k->enums; e->name; e++)
    if (e->value == value) return e->name;
  return "?";
}

int cfg_enum_value_of(const struct config_key *k, const char *name,
                         int *value) {
  for (const struct config_enum_name *e = k->enums; e->name; e++)
    if (strcmp(e->name, name) == 0) {
      *value = e->value;
      return 0;
    }
  return -1;
}

static int list_parse(const struct config_key *k, const char *text, void *base,
                      char *msg, size_t n) {
  int cap = k->count ? k->count : k->max_count;
  double vals[2 * SPH_MAX_VERTICES + 8];
  if (cap > (int)(sizeof vals / sizeof vals[0]))
    sph_error("schema: list %s too long", k->name);
  int count = 0;
  const char *p = text;
  for (;;) {
    while (*p && (isspace((unsigned char)*p) || *p == ',')) p++;
    if (!*p) break;
    const char *q = p;
    while (*q && !isspace((unsigned char)*q) && *q != ',') q++;
    char tok[64];
    size_t len = (size_t)(q - p) < sizeof tok - 1 ? (size_t)(q - p) : sizeof tok - 1;
    memcpy(tok, p, len);
    tok[len] = '\0';
    double v;
    int rc = (size_t)(q - p) < sizeof tok ? number_parse(tok, &v) : -1;
    if (rc == -1) {
      snprintf(msg, n, "expected a number, got '%s'", tok);
      return -1;
    }
    if (rc == -2) {
      snprintf(msg, n, "expected a finite number, got '%s'", tok);
      return -1;
    }
    if (count < cap) vals[count] = v;
    count++;
    p = q;
  }
  if (k->count) {
    if (count != k->count) {
      snprintf(msg, n, "expected %d numbers, got %d", k->count, count);
      return -1;
    }
  } else {
    if (count < k->min_count || count > k->max_count) {
      snprintf(msg, n, "expected %d to %d numbers, got %d", k->min_count,
               k->max_count, count);
      return -1;
    }
    if (k->group > 1 && count % k->group) {
      snprintf(msg, n, "expected a multiple of %d numbers (x y pairs), got %d",
               k->group, count);
      return -1;
    }
  }
  double *dst = (double *)((char *)base + k->offset);
  memset(dst, 0, (size_t)cap * sizeof *dst);
  memcpy(dst, vals, (size_t)count * sizeof *dst);
  if (!k->count)
    *(int *)((char *)base + k->count_offset) = count / (k->group ? k->group : 1);
  return 0;
}

/* Parses `text` into the field of `base`. Returns 0, or -1 with a message.
 * Defaults may be empty strings; input may not. */
static int value_parse(const struct config_key *k, const char *text,
                       void *base, int is_default, char *msg, size_t n) {
  void *dst = (char *)base + k->offset;
  if (!*text && !(is_default && k->type == config_type_string)) {
    snprintf(msg, n, "missing value");
    return -1;
  }
  switch (k->type) {
  case config_type_double: {
    double v;
    int rc = number_parse(text, &v);
    if (rc) {
      snprintf(msg, n, "expected a %snumber, got '%s'", rc == -2 ? "finite " : "",
               text);
      return -1;
    }
    if (range_check(k, v, text, msg, n)) return -1;
    *(double *)dst = v;
    return 0;
  }
  case config_type_int:
  case config_type_long: {
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end) {
      snprintf(msg, n, "expected an integer, got '%s'", text);
      return -1;
    }
    if (errno == ERANGE ||
        (k->type == config_type_int && (v < INT_MIN || v > INT_MAX))) {
      snprintf(msg, n, "integer out of range, got %s", text);
      return -1;
    }
    if (range_check(k, (double)v, text, msg, n)) return -1;
    if (k->type == config_type_int)
      *(int *)dst = (int)v;
    else
      *(long *)dst = v;
    return 0;
  }
  case config_type_bool: {
    static const char *const yes[] = {"true", "yes", "on", "1"};
    static const char *const no[] = {"false", "no", "off", "0"};
    for (int i = 0; i < 4; i++) {
      if (strcasecmp(text, yes[i]) == 0) {
        *(int *)dst = 1;
        return 0;
      }
      if (strcasecmp(text, no[i]) == 0) {
        *(int *)dst = 0;
        return 0;
      }
    }
    snprintf(msg, n, "expected a boolean (true/false, yes/no, on/off, 1/0), got '%s'",
             text);
    return -1;
  }
  case config_type_string:
    for (const char *p = text; *p; p++)
      if ((*p == ';' || *p == '#') && p > text && isspace((unsigned char)p[-1])) {
        /* possible only through --set; it would not read back */
        snprintf(msg, n, "must not contain '%c' after a blank (starts a comment)", *p);
        return -1;
      }
    if (strlen(text) >= k->size) {
      snprintf(msg, n, "too long (at most %zu characters)", k->size - 1);
      return -1;
    }
    cfg_str_store(dst, k->size, text);
    return 0;
  case config_type_enum: {
    int v;
    if (cfg_enum_value_of(k, text, &v) == 0) {
      *(int *)dst = v;
      return 0;
    }
    const char *best = NULL;
    int bestd = 99;
    size_t len = (size_t)snprintf(msg, n, "expected one of");
    for (const struct config_enum_name *e = k->enums; e->name; e++) {
      cfg_suggest_consider(text, e->name, &best, &bestd);
      if (len < n)
        len += (size_t)snprintf(msg + len, n - len, "%s %s",
                                e == k->enums ? "" : ",", e->name);
    }
    if (len < n) len += (size_t)snprintf(msg + len, n - len, "; got '%s'", text);
    if (best && len < n) snprintf(msg + len, n - len, " (did you mean '%s'?)", best);
    return -1;
  }
  case config_type_list:
    return list_parse(k, text, base, msg, n);
  }
  return -1;
}

/* The shortest of %.15g..%.17g that reads back to the same double: exact
 * like %.17g, but 0.1 stays 0.1. */
static int double_format(char *buf, size_t n, double v) {
  int len = 0;
  for (int prec = 15; prec <= 17; prec++) {
    len = snprintf(buf, n, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) break;
  }
  return len;
}

void cfg_value_format(const struct config_key *k, const void *base,
                         char *buf, size_t n) {
  const void *src = (const char *)base + k->offset;
  switch (k->type) {
  case config_type_double:
    double_format(buf, n, *(const double *)src);
    return;
  case config_type_int:
    snprintf(buf, n, "%d", *(const int *)src);
    return;
  case config_type_long:
    snprintf(buf, n, "%ld", *(const long *)src);
    return;
  case config_type_bool:
    snprintf(buf, n, "%s", *(const int *)src ? "true" : "false");
    return;
  case config_type_string:
    snprintf(buf, n, "%s", (const char *)src);
    return;
  case config_type_enum:
    snprintf(buf, n, "%s", cfg_enum_name_of(k, *(const int *)src));
    return;
  case config_type_list: {
    int count = k->count;
    if (!count)
      count = *(const int *)((const char *)base + k->count_offset) *
              (k->group ? k->group : 1);
    size_t len = 0;
    buf[0] = '\0';
    for (int i = 0; i < count && len + 1 < n; i++) {
      if (i) buf[len++] = ' ';
      len += (size_t)double_format(buf + len, n - len, ((const double *)src)[i]);
    }
    return;
  }
  }
}

/* Applies the schema defaults (and, for instances, the named presets). */
void cfg_section_defaults_apply(struct sph_config *cfg, int sec, int inst) {
  const struct config_section *s = &config_sections[sec];
  void *base = cfg_section_base(cfg, sec, inst);
  char msg[256];
  for (int k = 0; k < s->nkeys; k++)
    if (s->keys[k].def && value_parse(&s->keys[k], s->keys[k].def, base, 1, msg,
                                      sizeof msg))
      sph_error("schema: default of [%s] %s: %s", s->name, s->keys[k].name, msg);
  if (!s->instance) return;
  const char *name = instance_name(cfg, sec, inst);
  for (int p = 0; p < config_npresets; p++) {
    const struct config_preset *pr = &config_presets[p];
    if (strcmp(pr->section, s->name) || strcmp(pr->name, name)) continue;
    for (int i = 0; pr->values[i][0]; i++) {
      int k = cfg_key_index(sec, pr->values[i][0]);
      if (k < 0 || value_parse(&s->keys[k], pr->values[i][1], base, 1, msg,
                               sizeof msg))
        sph_error("schema: preset [%s.%s] %s is invalid", s->name, name,
                  pr->values[i][0]);
    }
  }
}

/* ---- setting keys ----------------------------------------------------- */

static void load_unknown_key(struct load_state *st, int sec, const char *label,
                             const char *key, int where) {
  const struct config_section *s = &config_sections[sec];
  const char *best = NULL;
  int bestd = 99;
  for (int k = 0; k < s->nkeys; k++)
    cfg_suggest_consider(key, s->keys[k].name, &best, &bestd);
  if (best) {
    cfg_load_error(st, where, label, key, "unknown key; did you mean '%s'?", best);
    return;
  }
  /* A key put in the wrong section is a common slip: say where it goes. */
  for (int i = 0; i < config_nsections; i++)
    if (i != sec && cfg_key_index(i, key) >= 0) {
      cfg_load_error(st, where, label, key, "unknown key; it belongs in [%s%s]",
                 config_sections[i].name, config_sections[i].instance ? ".NAME" : "");
      return;
    }
  cfg_load_error(st, where, label, key, "unknown key");
}

static void load_set_key(struct load_state *st, int sec, int inst,
                         const char *key, const char *value, int where) {
  char label[2 * SPH_NAME_MAX];
  cfg_section_label(st->cfg, sec, inst, label, sizeof label);
  if (!*key) {
    cfg_load_error(st, where, label, NULL, "missing key name before '='");
    return;
  }
  int k = cfg_key_index(sec, key);
  if (k < 0) {
    load_unknown_key(st, sec, label, key, where);
    return;
  }
  int *w = cfg_key_where(st->cfg, sec, inst, k);
  if (where > 0 && *w > 0) {
    cfg_load_error(st, where, label, key, "duplicate key (first set at line %d)", *w);
    return;
  }
  *w = where; /* even if invalid: no "missing" error on top */
  char msg[512];
  int rc = value_parse(&config_sections[sec].keys[k], value,
                       cfg_section_base(st->cfg, sec, inst), 0, msg, sizeof msg);
  *cfg_key_bad(st, sec, inst, k) = rc != 0;
  if (rc) cfg_load_error(st, where, label, key, "%s", msg);
}

/* ---- sections --------------------------------------------------------- */

static int name_valid(const char *s) {
  if (!*s) return 0;
  for (; *s; s++)
    if (!isalnum((unsigned char)*s) && *s != '_' && *s != '-') return 0;
  return 1;
}

static void load_unknown_section(struct load_state *st, const char *name,
                                 int where) {
  const char *best = NULL;
  int bestd = 99;
  char cand[2 * SPH_NAME_MAX];
  const char *dot = strchr(name, '.');
  for (int i = 0; i < config_nsections; i++) {
    const struct config_section *s = &config_sections[i];
    if (!s->instance) {
      cfg_suggest_consider(name, s->name, &best, &bestd);
    } else if (dot && (size_t)(dot - name) < SPH_NAME_MAX) {
      char prefix[SPH_NAME_MAX];
      memcpy(prefix, name, (size_t)(dot - name));
      prefix[dot - name] = '\0';
      int d = str_distance(prefix, s->name);
      if (d <= 2 && d < bestd) {
        snprintf(cand, sizeof cand, "%s%s", s->name, dot);
        best = cand;
        bestd = d;
      }
    }
  }
  if (best)
    cfg_load_error(st, where, name, NULL, "unknown section; did you mean [%s]?", best);
  else
    cfg_load_error(st, where, name, NULL, "unknown section");
}

static void load_begin_section(struct load_state *st, char *name, int where) {
  struct sph_config *cfg = st->cfg;
  st->sec = -1;
  st->skip = 1;
  name = str_trim(name);
  if (!*name) {
    cfg_load_error(st, where, NULL, NULL, "empty section name '[]'");
    return;
  }
  int sec = cfg_section_index(name);
  if (sec >= 0 && !config_sections[sec].instance) {
    if (cfg->section_line[sec]) {
      cfg_load_error(st, where, name, NULL, "duplicate section (first at line %d)",
                 cfg->section_line[sec]);
      return;
    }
    cfg->section_line[sec] = where;
    st->sec = sec;
    st->inst = 0;
    st->skip = 0;
    return;
  }
  if (sec >= 0) {
    cfg_load_error(st, where, name, NULL, "needs a name: [%s.NAME]", name);
    return;
  }
  char *dot = strchr(name, '.');
  if (dot) {
    *dot = '\0';
    sec = cfg_section_index(name);
    *dot = '.';
  }
  if (sec < 0 || !config_sections[sec].instance) {
    load_unknown_section(st, name, where);
    return;
  }
  const struct config_section *s = &config_sections[sec];
  const char *iname = dot + 1;
  if (!name_valid(iname) || strlen(iname) >= SPH_NAME_MAX) {
    cfg_load_error(st, where, name, NULL,
               "invalid name '%s': use up to %d letters, digits, '_' and '-'",
               iname, SPH_NAME_MAX - 1);
    return;
  }
  int prev = instance_find(cfg, sec, iname);
  if (prev >= 0) {
    cfg_load_error(st, where, name, NULL, "duplicate section (first at line %d)",
               *instance_line(cfg, sec, prev));
    return;
  }
  int *count = (int *)((char *)cfg + s->count_offset);
  if (*count >= s->max_instances) {
    cfg_load_error(st, where, name, NULL, "too many [%s.*] sections (at most %d)",
               s->name, s->max_instances);
    return;
  }
  int inst = (*count)++;
  void *base = cfg_section_base(cfg, sec, inst);
  memset(base, 0, s->stride);
  cfg_str_store((char *)base + s->name_offset, SPH_NAME_MAX, iname);
  *instance_line(cfg, sec, inst) = where;
  cfg_section_defaults_apply(cfg, sec, inst);
  st->sec = sec;
  st->inst = inst;
  st->skip = 0;
}

/* ---- the inih callbacks ----------------------------------------------- */

/* Cuts a ';' or '#' comment that starts the line or follows a blank. */
static void comment_strip(char *s) {
  for (char *p = s; *p; p++)
    if ((*p == ';' || *p == '#') &&
        (p == s || isspace((unsigned char)p[-1]))) {
      *p = '\0';
      return;
    }
}

static char *load_read_line(char *str, int num, void *stream) {
  struct load_state *st = stream;
  for (;;) {
    ssize_t got = getline(&st->buf, &st->cap, st->file);
    if (got < 0) return NULL;
    st->lineno++;
    char *s = st->buf;
    if (st->lineno == 1 && (unsigned char)s[0] == 0xEF &&
        (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF)
      s += 3;
    if (strlen(s) != (size_t)got - (size_t)(s - st->buf)) {
      cfg_load_error(st, st->lineno, NULL, NULL, "NUL byte in line");
      continue;
    }
    comment_strip(s);
    s = str_trim(s);
    if (!*s) continue;
    char label[2 * SPH_NAME_MAX] = "";
    if (st->sec >= 0) cfg_section_label(st->cfg, st->sec, st->inst, label, sizeof label);
    if (*s == '[') {
      char *close = strchr(s, ']');
      if (!close) {
        cfg_load_error(st, st->lineno, NULL, NULL,
                   "malformed section header '%s' (no closing ']')", s);
        st->sec = -1;
        st->skip = 1;
        continue;
      }
      if (close[1]) {
        cfg_load_error(st, st->lineno, NULL, NULL,
                   "malformed section header '%s' (text after ']')", s);
        st->sec = -1;
        st->skip = 1;
        continue;
      }
      *close = '\0';
      load_begin_section(st, s + 1, st->lineno);
      continue;
    }
    char *sep = strpbrk(s, "=:");
    if (!sep) {
      cfg_load_error(st, st->lineno, *label ? label : NULL, NULL,
                 "malformed line '%s': expected 'key = value' or '[section]'", s);
      continue;
    }
    if ((size_t)num < strlen(s) + 2) {
      /* Too long for inih's buffer: keep the value, hand over a marker. */
      size_t klen = (size_t)(sep - s);
      if ((size_t)num < klen + strlen(LONG_VALUE_MARK) + 3) {
        cfg_load_error(st, st->lineno, *label ? label : NULL, NULL, "line too long");
        continue;
      }
      free(st->stash);
      char *value = str_trim(sep + 1);
      st->stash = sph_malloc(strlen(value) + 1);
      memcpy(st->stash, value, strlen(value) + 1);
      snprintf(str, (size_t)num, "%.*s=%s\n", (int)klen, s, LONG_VALUE_MARK);
    } else {
      snprintf(str, (size_t)num, "%s\n", s);
    }
    return str;
  }
}

static int load_handle(void *user, const char *section, const char *name,
                       const char *value) {
  struct load_state *st = user;
  (void)section; /* we track sections ourselves (see load_read_line) */
  if (st->stash && strcmp(value, LONG_VALUE_MARK) == 0) value = st->stash;
  if (st->skip) return 1;
  if (st->sec < 0) {
    cfg_load_error(st, st->lineno, NULL, name, "key outside of any section");
    return 1;
  }
  load_set_key(st, st->sec, st->inst, name, value, st->lineno);
  return 1;
}

/* ---- overrides -------------------------------------------------------- */

static void load_override(struct load_state *st, int i, const char *arg) {
  struct sph_config *cfg = st->cfg;
  int where = -(i + 1);
  cfg_str_store(cfg->override_text[i], SPH_CONFIG_OVERRIDE_MAX, arg);
  cfg->noverrides = i + 1;
  size_t n = strlen(arg);
  char *text = sph_malloc(n + 1);
  memcpy(text, arg, n + 1);
  char *eq = strchr(text, '=');
  if (!eq) {
    cfg_load_error(st, where, NULL, NULL, "expected section.key=value");
    free(text);
    return;
  }
  *eq = '\0';
  char *path = str_trim(text), *value = str_trim(eq + 1);
  char *dot = strrchr(path, '.');
  if (!dot || dot == path || !dot[1]) {
    cfg_load_error(st, where, NULL, NULL, "expected section.key=value");
    free(text);
    return;
  }
  *dot = '\0';
  const char *key = dot + 1;
  int sec, inst;
  if (label_resolve(cfg, path, &sec, &inst) == 0) {
    load_set_key(st, sec, inst < 0 ? 0 : inst, key, value, where);
  } else if (sec >= 0 && config_sections[sec].instance) {
    if (strchr(path, '.'))
      cfg_load_error(st, where, path, NULL,
                 "no such section in %s (--set cannot create sections)",
                 cfg->source);
    else
      cfg_load_error(st, where, path, NULL, "needs a name: %s.NAME.%s", path, key);
  } else {
    load_unknown_section(st, path, where);
  }
  free(text);
}

/* Reads an open INI stream (the file `path`, or a text) into cfg. */
static int load_stream(struct sph_config *cfg, FILE *file, int open_errno, const char *path,
                       int noverrides, char *const *overrides, FILE *err) {
  memset(cfg, 0, sizeof *cfg);
  cfg_str_store(cfg->source, sizeof cfg->source, path);
  struct load_state st = {.cfg = cfg, .err = err ? err : stderr, .sec = -1};
  for (int s = 0; s < config_nsections; s++)
    if (!config_sections[s].instance) cfg_section_defaults_apply(cfg, s, 0);

  st.file = file;
  if (!st.file) {
    cfg_load_error(&st, 0, NULL, NULL, "cannot open: %s", strerror(open_errno));
    return st.nerrors;
  }
  struct stat sb;
  if (fstat(fileno(st.file), &sb) == 0 && S_ISDIR(sb.st_mode)) {
    cfg_load_error(&st, 0, NULL, NULL, "cannot open: %s", strerror(EISDIR));
    fclose(st.file);
    return st.nerrors;
  }
  int rc = ini_parse_stream(load_read_line, &st, load_handle, &st);
  int read_failed = ferror(st.file);
  if (read_failed) cfg_load_error(&st, 0, NULL, NULL, "read error: %s", strerror(errno));
  fclose(st.file);
  free(st.buf);
  free(st.stash);
  if (read_failed) return st.nerrors; /* the rest would be noise */
  if (rc == -2) sph_error("inih: out of memory");
  if (rc > 0 && st.nerrors == 0) cfg_load_error(&st, 0, NULL, NULL, "parse error");

  for (int i = 0; i < noverrides; i++) {
    if (i >= SPH_CONFIG_MAX_OVERRIDES) {
      cfg_load_error(&st, 0, NULL, NULL, "too many --set options (at most %d)",
                 SPH_CONFIG_MAX_OVERRIDES);
      break;
    }
    load_override(&st, i, overrides[i]);
  }

  for (int s = 0; s < config_nsections; s++) {
    if (!config_sections[s].instance) {
      cfg_load_check_required(&st, s, 0);
      continue;
    }
    for (int i = 0; i < cfg_instance_count(cfg, s); i++) cfg_load_check_required(&st, s, i);
  }
  if (!cfg->output_dir[0]) {
    if (strlen(cfg->name) + 8 > sizeof cfg->output_dir)
      sph_error("output dir too long"); /* cannot happen: name is short */
    snprintf(cfg->output_dir, sizeof cfg->output_dir, "output/%s", cfg->name);
  }
  if (st.nerrors == 0) cfg_quasi_static_choose(&st);
  cfg_load_check_consistency(&st);
  if (st.err) fflush(st.err);
  return st.nerrors;
}

int config_load(struct sph_config *cfg, const char *path, int noverrides,
                char *const *overrides, FILE *err) {
  FILE *f = fopen(path, "r");
  int e = errno;
  return load_stream(cfg, f, e, path, noverrides, overrides, err);
}

int config_load_text(struct sph_config *cfg, const char *text, const char *source, FILE *err) {
  static const char empty[] = "\n";
  if (!text || !*text) text = empty;
  FILE *f = fmemopen((void *)text, strlen(text), "r");
  int e = errno;
  return load_stream(cfg, f, e, source, 0, NULL, err);
}
