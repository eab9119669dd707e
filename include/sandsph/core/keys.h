/* One key of the input schema: its type, unit, default, range and
 * documentation, and where its value is stored. Defined here, below every
 * module, so that a plug-in in a low module (a constitutive model) can
 * declare its own keys; the schema that collects them is config/. */
#ifndef SANDSPH_CORE_KEYS_H
#define SANDSPH_CORE_KEYS_H

#include <stddef.h>

#include "sandsph/core/named.h"

enum config_type {
  config_type_double = 0,
  config_type_int = 1,    /* stored as int */
  config_type_long = 2,   /* stored as long */
  config_type_bool = 3,   /* stored as int 0/1 */
  config_type_string = 4, /* char[size] */
  config_type_enum = 5,   /* stored as int, values from `enums` */
  config_type_list = 6    /* double[], fixed `count` or variable */
};

/* Bits of config_key.bounds */
enum config_bound {
  config_has_min = 1,
  config_has_max = 2,
  config_min_open = 4, /* min excluded */
  config_max_open = 8  /* max excluded */
};

/* Allowed values of an enum key: a registry's table (core/named.h). */
#define config_enum_name sph_named

struct config_key {
  const char *name;
  enum config_type type;
  const char *unit;         /* "" for dimensionless */
  const char *def;          /* default as written in a file; NULL: required */
  const char *def_doc;      /* default as documented, when not `def` */
  const char *when_key;     /* required iff key `when_key` ... */
  const char *when_value;   /* ... has enum value `when_value`; else not allowed */
  unsigned bounds;          /* enum config_bound bits */
  double min, max;
  size_t offset;            /* into struct sph_config or the instance struct */
  size_t size;              /* string: capacity including the NUL */
  const struct config_enum_name *enums; /* enum: terminated by a NULL name */
  int count;                /* list: fixed number of values; 0 = variable */
  int min_count, max_count; /* variable list: number of values */
  int group;                /* variable list: values per item (x y = 2) */
  size_t count_offset;      /* variable list: int receiving nvalues / group */
  const char *doc;
};

#endif
