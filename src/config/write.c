/* Writers of the configuration: the resolved INI (every key with its value,
 * defaults filled in), the Markdown reference of the schema
 * (docs/config.md), and the key-by-key difference of two configurations
 * (a restart refuses one that changes the physics). */
#include "sandsph/config/config.h"
#include "sandsph/core/error.h"
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- writing ---------------------------------------------------------- */

/* Keys that depend on another one are written only where they apply. */
static int key_applies(int sec, const void *base, const struct config_key *k) {
  if (!k->when_key) return 1;
  const struct config_key *cond = &config_sections[sec].keys[cfg_key_index(sec, k->when_key)];
  int want = -1;
  cfg_enum_value_of(cond, k->when_value, &want);
  return *(const int *)((const char *)base + cond->offset) == want;
}

static void section_write(const struct sph_config *cfg, int sec, int inst,
                          FILE *out) {
  const struct config_section *s = &config_sections[sec];
  const void *base = cfg_section_cbase(cfg, sec, inst);
  char label[2 * SPH_NAME_MAX];
  cfg_section_label(cfg, sec, inst, label, sizeof label);
  fprintf(out, "\n[%s]\n", label);
  size_t cap = SPH_PATH_MAX + 64 * 26;
  char *buf = sph_malloc(cap);
  for (int k = 0; k < s->nkeys; k++) {
    if (!key_applies(sec, base, &s->keys[k])) continue;
    cfg_value_format(&s->keys[k], base, buf, cap);
    fprintf(out, "%s = %s\n", s->keys[k].name, buf);
  }
  free(buf);
}

int config_write_resolved(const struct sph_config *cfg, FILE *out) {
  fprintf(out, "; sandsph configuration, resolved (defaults filled in)\n");
  fprintf(out, "; from %s\n", cfg->source);
  char line[512]; /* what quasi_static = auto chose, for the snapshots' config attribute */
  for (int l = 0, len; (len = config_quasi_static_describe(cfg, l, line, sizeof line)) >= 0; l++)
    if (len > 0) fprintf(out, "; %s\n", line);
  for (int s = 0; s < config_nsections; s++) {
    if (!config_sections[s].instance) {
      section_write(cfg, s, 0, out);
      continue;
    }
    for (int i = 0; i < cfg_instance_count(cfg, s); i++) section_write(cfg, s, i, out);
  }
  return ferror(out) ? -1 : 0;
}

static const char *type_describe(const struct config_key *k, char *buf, size_t n) {
  switch (k->type) {
  case config_type_double: return "number";
  case config_type_int:
  case config_type_long: return "integer";
  case config_type_bool: return "bool";
  case config_type_string: return "string";
  case config_type_enum: {
    size_t len = (size_t)snprintf(buf, n, "one of");
    for (const struct config_enum_name *e = k->enums; e->name && len < n; e++)
      len += (size_t)snprintf(buf + len, n - len, "%s `%s`",
                              e == k->enums ? "" : ",", e->name);
    return buf;
  }
  case config_type_list:
    if (k->count)
      snprintf(buf, n, "list of %d numbers", k->count);
    else
      snprintf(buf, n, "list of %d to %d numbers (%s)", k->min_count,
               k->max_count, k->group == 2 ? "x y pairs" : "variable");
    return buf;
  }
  return "";
}

/* A Markdown table cell: '|' would end the cell and '<' start an HTML tag
 * (except inside `code`). */
static void md_cell(FILE *out, const char *text) {
  int code = 0;
  fputc(' ', out);
  for (const char *p = text; *p; p++) {
    if (*p == '`') code = !code;
    if (*p == '|')
      fputs("\\|", out);
    else if (*p == '<' && !code)
      fputs("&lt;", out);
    else
      fputc(*p, out);
  }
  fputs(" |", out);
}

void config_write_reference(FILE *out) {
  fprintf(out,
          "# Configuration reference\n"
          "\n"
          "<!-- Generated from src/config/schema.c by tests/config/config_reference.c;\n"
          "     do not edit. Regenerate with tests/config/update_reference.sh BUILDDIR\n"
          "     or `ninja -C BUILDDIR update-config-reference`. -->\n"
          "\n"
          "A run is described by one INI file: `sandsph run FILE.ini [--set "
          "section.key=value ...]`.\n"
          "\n"
          "- Everything is checked before any work: unknown sections and keys, "
          "duplicates, missing required keys, types, ranges and the geometry. "
          "Every problem is reported as `FILE:LINE: [section] key: message` and "
          "the program exits with status 2.\n"
          "- `--set section.key=value` overrides the file, after it, and is "
          "checked the same way (messages start with `--set section.key=value:`). "
          "For instance sections the section part has a dot: "
          "`--set material.sand.friction=30`. An override may set a key the "
          "file does not, but not create a `[material.NAME]`, `[region.NAME]` "
          "or `[wall.NAME]` section.\n"
          "- Comments start with `;` or `#` at the beginning of a line or after "
          "a blank. Booleans are `true`/`false`, `yes`/`no`, `on`/`off`, `1`/`0`. "
          "Lists are numbers separated by blanks and/or commas.\n"
          "- Ranges: `[a, b]` includes the bounds, `(a, b)` excludes them.\n"
          "- Keys marked REQUIRED have no default; \"required if\" keys must be "
          "given exactly when the condition holds.\n"
          "- The resolved configuration (every key, defaults filled in, as "
          "written by `config_write_resolved`) is itself a valid input file.\n");
  char tbuf[256], rbuf[96];
  for (int s = 0; s < config_nsections; s++) {
    const struct config_section *sec = &config_sections[s];
    fprintf(out, "\n## [%s%s]\n\n%s\n\n", sec->name, sec->instance ? ".NAME" : "",
            sec->doc);
    if (sec->instance)
      fprintf(out, "At most %d such sections. NAME: letters, digits, `_`, `-`.\n\n",
              sec->max_instances);
    fprintf(out, "| key | type | unit | default | range | description |\n"
                 "|---|---|---|---|---|---|\n");
    for (int k = 0; k < sec->nkeys; k++) {
      const struct config_key *key = &sec->keys[k];
      char def[128];
      if (key->when_key && key->def) /* optional then, refused otherwise */
        snprintf(def, sizeof def, "`%s` (only if %s = %s)", key->def_doc ? key->def_doc : key->def,
                 key->when_key, key->when_value);
      else if (key->when_key)
        snprintf(def, sizeof def, "required if %s = %s", key->when_key,
                 key->when_value);
      else if (!key->def)
        snprintf(def, sizeof def, "REQUIRED");
      else
        snprintf(def, sizeof def, "`%s`", key->def_doc ? key->def_doc : key->def);
      cfg_range_format(key, rbuf, sizeof rbuf);
      fprintf(out, "| `%s` |", key->name);
      md_cell(out, type_describe(key, tbuf, sizeof tbuf));
      md_cell(out, key->unit);
      md_cell(out, def);
      md_cell(out, rbuf);
      md_cell(out, key->doc);
      fputc('\n', out);
    }
    int first = 1;
    for (int p = 0; p < config_npresets; p++) {
      const struct config_preset *pr = &config_presets[p];
      if (strcmp(pr->section, sec->name)) continue;
      if (first)
        fprintf(out, "\nNamed sections with their own defaults (given keys "
                     "still win):\n\n");
      first = 0;
      fprintf(out, "- `[%s.%s]`: %s", pr->section, pr->name, pr->doc);
      for (int i = 0; pr->values[i][0]; i++)
        fprintf(out, "%s `%s = %s`", i ? "," : ";", pr->values[i][0],
                pr->values[i][1]);
      fprintf(out, "\n");
    }
  }
}

/* ---- the difference of two configurations ------------------------------ */

/* Keys that may change between a checkpoint and its restart. */
static int key_may_change(const char *section, const char *key) {
  /* [time]: a run that blew up may continue with a smaller step */
  if (!strcmp(section, "output") || !strcmp(section, "checkpoint") ||
      !strcmp(section, "parallel") || !strcmp(section, "time"))
    return 1;
  if (!strcmp(section, "run")) return strcmp(key, "dimension") != 0; /* limits, name, progress */
  /* a relaxation stopped unconverged continues with more steps */
  if (!strcmp(section, "geostatic"))
    return !strcmp(key, "max_steps") || !strcmp(key, "on_not_converged");
  return 0;
}

static int instance_of(const struct sph_config *cfg, int sec, const char *name) {
  const struct config_section *s = &config_sections[sec];
  for (int i = 0; i < cfg_instance_count(cfg, sec); i++)
    if (!strcmp((const char *)cfg_section_cbase(cfg, sec, i) + s->name_offset, name)) return i;
  return -1;
}

/* One section instance of a and of b (inst -1: absent there). */
static int section_diff(const struct sph_config *a, int ia, const struct sph_config *b, int ib,
                        int sec, char *report, size_t n, size_t *used) {
  const struct config_section *s = &config_sections[sec];
  char label[2 * SPH_NAME_MAX];
  cfg_section_label(ia >= 0 ? a : b, sec, ia >= 0 ? ia : ib, label, sizeof label);
  size_t cap = SPH_PATH_MAX + 64 * 26;
  char *va = sph_malloc(cap), *vb = sph_malloc(cap);
  int diffs = 0;
  for (int k = 0; k < s->nkeys; k++) {
    const struct config_key *key = &s->keys[k];
    if (key_may_change(s->name, key->name)) continue;
    const void *ba = ia >= 0 ? cfg_section_cbase(a, sec, ia) : NULL;
    const void *bb = ib >= 0 ? cfg_section_cbase(b, sec, ib) : NULL;
    int ha = ba && key_applies(sec, ba, key), hb = bb && key_applies(sec, bb, key);
    if (ha) cfg_value_format(key, ba, va, cap);
    if (hb) cfg_value_format(key, bb, vb, cap);
    if (ha == hb && (!ha || !strcmp(va, vb))) continue;
    diffs++;
    if (*used < n)
      *used += snprintf(report + *used, n - *used, "  [%s] %s: checkpoint '%s', now '%s'\n", label,
                        key->name, ha ? va : "(absent)", hb ? vb : "(absent)");
  }
  free(va);
  free(vb);
  return diffs;
}

int config_diff(const struct sph_config *a, const struct sph_config *b, char *report, size_t n) {
  size_t used = 0;
  int diffs = 0;
  if (n) report[0] = 0;
  for (int sec = 0; sec < config_nsections; sec++) {
    if (!config_sections[sec].instance) {
      diffs += section_diff(a, 0, b, 0, sec, report, n, &used);
      continue;
    }
    const size_t no = config_sections[sec].name_offset;
    for (int i = 0; i < cfg_instance_count(a, sec); i++)
      diffs += section_diff(a, i, b,
                            instance_of(b, sec, (const char *)cfg_section_cbase(a, sec, i) + no),
                            sec, report, n, &used);
    /* a [process] added for the restart is checked against the state
     * (io/checkpoint.c: it must not have missed an action) */
    const int added_ok = !strcmp(config_sections[sec].name, "process");
    for (int i = 0; i < cfg_instance_count(b, sec) && !added_ok; i++)
      if (instance_of(a, sec, (const char *)cfg_section_cbase(b, sec, i) + no) < 0)
        diffs += section_diff(a, -1, b, i, sec, report, n, &used);
  }
  return diffs;
}
