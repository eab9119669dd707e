/* The schema's sections and keys as the reader, the checks and the
 * writers address them: section and key indices, instance names and
 * lines, where a key was set, section labels for messages. */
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

/* ---- small helpers ---------------------------------------------------- */

char *cfg_str_trim(char *s) {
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

const char *cfg_instance_name(const struct sph_config *cfg, int sec,
                                 int inst) {
  return (const char *)cfg_section_cbase(cfg, sec, inst) +
         config_sections[sec].name_offset;
}

int *cfg_instance_line(struct sph_config *cfg, int sec, int inst) {
  return (int *)((char *)cfg_section_base(cfg, sec, inst) +
                 config_sections[sec].line_offset);
}

int cfg_instance_find(const struct sph_config *cfg, int sec,
                         const char *name) {
  int n = cfg_instance_count(cfg, sec);
  for (int i = 0; i < n; i++)
    if (strcmp(cfg_instance_name(cfg, sec, i), name) == 0) return i;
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
  if (s->array_offset == offsetof(struct sph_config, processes))
    return &cfg->process_where[inst][k];
  return &cfg->wall_where[inst][k];
}

unsigned char *cfg_key_bad(struct load_state *st, int sec, int inst, int k) {
  const struct config_section *s = &config_sections[sec];
  if (!s->instance) return &st->bad_plain[sec][k];
  if (s->array_offset == offsetof(struct sph_config, materials))
    return &st->bad_material[inst][k];
  if (s->array_offset == offsetof(struct sph_config, regions))
    return &st->bad_region[inst][k];
  if (s->array_offset == offsetof(struct sph_config, processes))
    return &st->bad_process[inst][k];
  return &st->bad_wall[inst][k];
}

int cfg_header_line(const struct sph_config *cfg, int sec, int inst) {
  if (!config_sections[sec].instance) return cfg->section_line[sec];
  return *cfg_instance_line((struct sph_config *)cfg, sec, inst);
}

void cfg_section_label(const struct sph_config *cfg, int sec, int inst,
                          char *buf, size_t n) {
  if (config_sections[sec].instance)
    snprintf(buf, n, "%s.%s", config_sections[sec].name,
             cfg_instance_name(cfg, sec, inst));
  else
    snprintf(buf, n, "%s", config_sections[sec].name);
}

/* Splits "material.sand" into a section and instance; -1 if unknown. */
int cfg_label_resolve(const struct sph_config *cfg, const char *label,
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
  *inst = cfg_instance_find(cfg, *sec, dot + 1);
  return *inst >= 0 ? 0 : -1;
}


void config_constitutive_input(const struct sph_material_config *mc,
                               struct constitutive_input *in) {
  memset(in, 0, sizeof *in);
  in->young = mc->young, in->poisson = mc->poisson;
  in->friction = mc->friction, in->dilation = mc->dilation;
  in->cohesion = mc->cohesion, in->dp_match = mc->dp_match;
  for (int k = 0; k < CONSTITUTIVE_KEYS_MAX; k++) in->par[k] = mc->model_par[k];
}
