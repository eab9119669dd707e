/* Internal to the config module: the load state and the helpers shared by
 * the reader (load.c), the checks (validate.c) and the writers (write.c). */
#ifndef SANDSPH_CONFIG_INTERNAL_H
#define SANDSPH_CONFIG_INTERNAL_H

#include <stdio.h>

#include "sandsph/config/config.h"

#define LONG_VALUE_MARK "\x01"

struct load_state {
  struct sph_config *cfg;
  FILE *err;
  int nerrors;
  FILE *file;
  int lineno;
  char *buf;      /* getline buffer */
  size_t cap;
  char *stash;    /* value of an over-long line */
  int sec, inst;  /* current section (-1 none) and instance */
  int skip;       /* the current header was rejected: ignore its keys */
  /* Keys given with an invalid value: the checks that read them are
   * skipped, so that one mistake gives one message. */
  unsigned char bad_plain[SPH_CONFIG_MAX_SECTIONS][SPH_CONFIG_MAX_SECTION_KEYS];
  unsigned char bad_material[SPH_MAX_MATERIALS][SPH_CONFIG_MAX_SECTION_KEYS];
  unsigned char bad_region[SPH_MAX_REGIONS][SPH_CONFIG_MAX_SECTION_KEYS];
  unsigned char bad_wall[SPH_MAX_WALLS][SPH_CONFIG_MAX_SECTION_KEYS];
  unsigned char bad_process[SPH_MAX_PROCESSES][SPH_CONFIG_MAX_SECTION_KEYS];
};


const char *cfg_enum_name_of(const struct config_key *k, int value);
int cfg_enum_value_of(const struct config_key *k, const char *name, int *value);
int cfg_instance_count(const struct sph_config *cfg, int sec);
unsigned char *cfg_key_bad(struct load_state *st, int sec, int inst, int k);
int cfg_key_index(int sec, const char *name);
int *cfg_key_where(struct sph_config *cfg, int sec, int inst, int k);
void cfg_range_format(const struct config_key *k, char *buf, size_t n);
void *cfg_section_base(struct sph_config *cfg, int sec, int inst);
const void *cfg_section_cbase(const struct sph_config *cfg, int sec, int inst);
void cfg_section_defaults_apply(struct sph_config *cfg, int sec, int inst);
int cfg_section_index(const char *name);
void cfg_section_label(const struct sph_config *cfg, int sec, int inst, char *buf, size_t n);
void cfg_str_store(char *dst, size_t cap, const char *src);
void cfg_suggest_consider(const char *word, const char *cand, const char **best, int *bestd);
void cfg_value_format(const struct config_key *k, const void *base, char *buf, size_t n);
void cfg_load_check_required(struct load_state *st, int sec, int inst);
void cfg_load_check_consistency(struct load_state *st);
void cfg_quasi_static_choose(struct load_state *st);
/* The fastest wall speed of the file, m/s (0: no mobile wall). */
double cfg_wall_speed_max(const struct sph_config *cfg);
void cfg_load_error(struct load_state *st, int where, const char *section, const char *key,
                    const char *fmt, ...) __attribute__((format(printf, 5, 6)));
void cfg_load_key_warning(struct load_state *st, int sec, int inst, const char *key,
                          const char *fmt, ...) __attribute__((format(printf, 5, 6)));
void cfg_load_key_error(struct load_state *st, int sec, int inst, const char *key,
                        const char *fmt, ...) __attribute__((format(printf, 5, 6)));

/* Shared by access.c, messages.c, values.c and load.c */
char *cfg_str_trim(char *s);
int cfg_str_distance(const char *a, const char *b);
const char *cfg_instance_name(const struct sph_config *cfg, int sec, int inst);
int *cfg_instance_line(struct sph_config *cfg, int sec, int inst);
int cfg_instance_find(const struct sph_config *cfg, int sec, const char *name);
int cfg_header_line(const struct sph_config *cfg, int sec, int inst);
int cfg_label_resolve(const struct sph_config *cfg, const char *label, int *sec, int *inst);
int cfg_value_parse(const struct config_key *k, const char *text, void *base, int is_default, char *msg, size_t n);

#endif
