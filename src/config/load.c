/* INI parsing through inih and --set overrides into the schema's struct
 * (schema.c; keys: access.c, values: values.c, messages: messages.c), then
 * the checks (validate.c), all before any work.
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
  int rc = cfg_value_parse(&config_sections[sec].keys[k], value,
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
      int d = cfg_str_distance(prefix, s->name);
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
  name = cfg_str_trim(name);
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
  int prev = cfg_instance_find(cfg, sec, iname);
  if (prev >= 0) {
    cfg_load_error(st, where, name, NULL, "duplicate section (first at line %d)",
               *cfg_instance_line(cfg, sec, prev));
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
  *cfg_instance_line(cfg, sec, inst) = where;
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
    s = cfg_str_trim(s);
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
      char *value = cfg_str_trim(sep + 1);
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
  char *path = cfg_str_trim(text), *value = cfg_str_trim(eq + 1);
  char *dot = strrchr(path, '.');
  if (!dot || dot == path || !dot[1]) {
    cfg_load_error(st, where, NULL, NULL, "expected section.key=value");
    free(text);
    return;
  }
  *dot = '\0';
  const char *key = dot + 1;
  int sec, inst;
  if (cfg_label_resolve(cfg, path, &sec, &inst) == 0) {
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
