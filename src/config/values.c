/* Values: parsing and range checks of every key type, formatting back to
 * INI text, and the defaults of a section. */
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
int cfg_value_parse(const struct config_key *k, const char *text,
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
    if (s->keys[k].def && cfg_value_parse(&s->keys[k], s->keys[k].def, base, 1, msg,
                                      sizeof msg))
      sph_error("schema: default of [%s] %s: %s", s->name, s->keys[k].name, msg);
  if (!s->instance) return;
  const char *name = cfg_instance_name(cfg, sec, inst);
  for (int p = 0; p < config_npresets; p++) {
    const struct config_preset *pr = &config_presets[p];
    if (strcmp(pr->section, s->name) || strcmp(pr->name, name)) continue;
    for (int i = 0; pr->values[i][0]; i++) {
      int k = cfg_key_index(sec, pr->values[i][0]);
      if (k < 0 || cfg_value_parse(&s->keys[k], pr->values[i][1], base, 1, msg,
                               sizeof msg))
        sph_error("schema: preset [%s.%s] %s is invalid", s->name, name,
                  pr->values[i][0]);
    }
  }
}

