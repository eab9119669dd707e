/* config_unit GOOD.ini...: unit checks of the config module on valid input:
 * defaults and presets, round trip through config_write_resolved, --set
 * overrides, config_key_line, config_find_material and config_report. */
#include "sandsph/config/config.h"
#include "sandsph/run/run.h"
#include "sandsph/core/error.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int failures = 0;

#define CHECK(cond)                                                    \
  do {                                                                 \
    if (!(cond)) {                                                     \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, \
              #cond);                                                  \
      failures++;                                                      \
    }                                                                  \
  } while (0)

static struct sph_config *load(const char *path, int n, char **sets) {
  struct sph_config *cfg = sph_calloc(1, sizeof *cfg);
  int rc = config_load(cfg, path, n, sets, stderr);
  if (rc) {
    fprintf(stderr, "%s: rejected (%d errors)\n", path, rc);
    failures++;
  }
  return cfg;
}

/* The configuration part of the struct, without where it came from. */
static void config_neutralise(struct sph_config *c) {
  memset(c->source, 0, sizeof c->source);
  for (int i = 0; i < SPH_MAX_MATERIALS; i++) c->materials[i].line = 0;
  for (int i = 0; i < SPH_MAX_REGIONS; i++) c->regions[i].line = 0;
  for (int i = 0; i < SPH_MAX_WALLS; i++) c->walls[i].line = 0;
}

/* What was written to the temporary file f (malloc'ed); closes f. */
static char *read_back(FILE *f) {
  long n = ftell(f);
  char *buf = sph_malloc((size_t)n + 1);
  rewind(f);
  buf[fread(buf, 1, (size_t)n, f)] = '\0';
  fclose(f);
  return buf;
}

static char *text_resolved(const struct sph_config *cfg) {
  FILE *f = tmpfile();
  CHECK(config_write_resolved(cfg, f) == 0);
  return read_back(f);
}

/* load -> write -> load: same struct and the same text again. */
static void check_roundtrip(const char *path) {
  struct sph_config *a = load(path, 0, NULL);
  char *ta = text_resolved(a);
  char tmp[] = "/tmp/sandsph-config-roundtrip-XXXXXX";
  int fd = mkstemp(tmp);
  CHECK(fd >= 0);
  FILE *f = fdopen(fd, "w");
  fputs(ta, f);
  fclose(f);
  struct sph_config *b = load(tmp, 0, NULL);
  unlink(tmp);
  char *tb = text_resolved(b);
  /* The text names its source on line 2: compare from line 3 on. */
  const char *ba = strchr(strchr(ta, '\n') + 1, '\n');
  const char *bb = strchr(strchr(tb, '\n') + 1, '\n');
  CHECK(strcmp(ba, bb) == 0);
  config_neutralise(a);
  config_neutralise(b);
  CHECK(memcmp(a, b, offsetof(struct sph_config, section_line)) == 0);
  if (memcmp(a, b, offsetof(struct sph_config, section_line)) != 0)
    fprintf(stderr, "%s: round trip differs\n", path);
  free(ta);
  free(tb);
  free(a);
  free(b);
}

/* Captures what config_report writes to stderr. */
static void report_capture(const struct sph_config *cfg, int line,
                           const char *section, const char *key, char *out,
                           size_t n) {
  fflush(stderr);
  int saved = dup(2);
  FILE *tmp = tmpfile();
  dup2(fileno(tmp), 2);
  config_report(cfg, line, section, key, "message %d", 42);
  fflush(stderr);
  dup2(saved, 2);
  close(saved);
  rewind(tmp);
  size_t got = fread(out, 1, n - 1, tmp);
  out[got] = '\0';
  fclose(tmp);
}

static void check_minimal(const char *path) {
  char *sets[] = {"material.sand.friction=30", "kernel.type = cubic_spline",
                  "region.layer.box=0.03,0.47,0.015,0.06", "run.max_steps=7"};
  struct sph_config *c = load(path, 4, sets);
  /* defaults */
  CHECK(strcmp(c->name, "minimal") == 0);
  CHECK(c->dimension == 2);
  CHECK(c->h_over_spacing == 1.3);
  CHECK(c->bonet_lok == 1 && c->artificial_stress == 0);
  CHECK(c->gravity == 9.81 && c->gravity_tilt == 0);
  CHECK(c->cfl == 0.2 && c->dt_fixed == 0);
  CHECK(c->geostatic_enabled == 1 && c->geo_min_steps == 200 &&
        c->geo_max_steps == 200000);
  CHECK(c->series_interval == 100 && c->snapshot_shortening == 0.01);
  CHECK(strcmp(c->output_dir, "output/minimal") == 0);
  CHECK(c->nmaterials == 1 && c->nregions == 1 && c->nwalls == 2);
  const struct sph_material_config *m = &c->materials[0];
  CHECK(m->density == 1560 && m->young == 5e6 && m->poisson == 0.3);
  CHECK(m->dilation == 0 && m->cohesion == 10 && m->dp_match == sph_dp_plane_strain);
  /* overrides */
  CHECK(m->friction == 30);
  CHECK(c->kernel == sph_kernel_cubic_spline);
  CHECK(c->regions[0].box[0] == 0.03 && c->regions[0].box[3] == 0.06);
  CHECK(c->max_steps == 7);
  /* derived */
  CHECK(c->regions[0].material_id == 0);
  CHECK(c->walls[0].mobile == 0 && c->walls[1].mobile == 1);
  CHECK(config_find_material(c, "sand") == 0);
  CHECK(config_find_material(c, "clay") == -1);
  /* lines: set in the file, default (section header), override (0) */
  CHECK(config_key_line(c, "run", "shortening") == 4);
  CHECK(config_key_line(c, "run", "end_time") == 2);
  CHECK(config_key_line(c, "kernel", "type") == 0);
  CHECK(config_key_line(c, "material.sand", "friction") == 0);
  CHECK(config_key_line(c, "material.sand", "density") == 15);
  CHECK(config_key_line(c, "material.sand", NULL) == 15);
  CHECK(config_key_line(c, "region.layer", "shape") == 19);
  CHECK(config_key_line(c, "wall.pusher", "velocity") == 29);
  CHECK(config_key_line(c, "wall.nope", "velocity") == 0);
  CHECK(config_key_line(c, "nosuch", "x") == 0);
  CHECK(c->materials[0].line == 15 && c->walls[1].line == 26);
  /* messages */
  char buf[512];
  report_capture(c, config_key_line(c, "region.layer", "shape"), "region.layer",
                 "shape", buf, sizeof buf);
  CHECK(strstr(buf, "minimal.ini:19: [region.layer] shape: message 42\n") != NULL);
  report_capture(c, 0, "region.layer", "box", buf, sizeof buf);
  CHECK(strstr(buf, "--set region.layer.box=0.03,0.47,0.015,0.06: "
                    "[region.layer] box: message 42\n") == buf);
  report_capture(c, 3, "run", NULL, buf, sizeof buf);
  CHECK(strstr(buf, "minimal.ini:3: [run] message 42\n") != NULL);
  free(c);
}

static void check_full(const char *path) {
  struct sph_config *c = load(path, 0, NULL);
  CHECK(strcmp(c->name, "full_scene") == 0); /* inline comment stripped */
  CHECK(c->shortening == 0.1);
  CHECK(c->periodic_x == 0 && c->bonet_lok == 0 && c->artificial_stress == 1);
  CHECK(c->gravity == 9.80665); /* CRLF line */
  CHECK(c->wall_stress == sph_wall_stress_isotropic);
  CHECK(strcmp(c->output_dir, "/tmp/sandsph-full") == 0);
  CHECK(c->nmaterials == 3 && c->nregions == 3 && c->nwalls == 2);
  int qs = config_find_material(c, "quartz_sand");
  int mb = config_find_material(c, "microbeads");
  CHECK(qs == 0 && mb == 1);
  CHECK(c->materials[qs].friction == 32 && c->materials[qs].density == 1560);
  CHECK(c->materials[mb].friction == 21 && c->materials[mb].density == 1500);
  CHECK(c->materials[2].dp_match == sph_dp_compression_cone);
  CHECK(c->regions[0].box[1] == 0.8 && c->regions[0].box[2] == 0.01);
  CHECK(c->regions[1].shape == sph_shape_polygon && c->regions[1].nvertices == 29);
  CHECK(c->regions[1].vertices[57] == 0.03);
  CHECK(c->regions[1].material_id == mb && c->regions[2].material_id == 2);
  CHECK(c->regions[2].nvertices == 3);
  CHECK(!strcmp(config_plugin_of("wall", c->walls[0].shape)->name, "segment") &&
        c->walls[0].side == sph_wall_side_right);
  CHECK(c->walls[0].layers == 4 && c->walls[0].slip == sph_slip_freeslip);
  CHECK(c->walls[1].velocity[0] == -0.002 && c->walls[1].mobile == 1);
  CHECK(c->walls[0].line == 95); /* indented header */
  free(c);
}

/* docs/config.md as config_write_reference writes it (malloc'ed). */
static char *reference_text(void) {
  FILE *f = tmpfile();
  config_write_reference(f);
  return read_back(f);
}

/* A wall shape the config module has never heard of, registered as a
 * plug-in here (issue 25: a shape is one file and one registration): its
 * name becomes a value of [wall] shape, its key is required when chosen,
 * refused otherwise, stored in the wall's geom block, documented, and its
 * check and bounds run. */
static int probe_checked;
static void probe_check(struct config_check *ck, const void *instance) {
  const struct sph_wall_config *w = instance;
  probe_checked++;
  if (config_check_key_given(ck, "probe_size") && w->geom[0] > 0.1)
    config_check_error(ck, "probe_size", "the probe is too big (%g)", w->geom[0]);
}
static void probe_bounds(const void *instance, double lo[2], double hi[2]) {
  (void)instance;
  lo[0] = lo[1] = 0.1, hi[0] = hi[1] = 0.2;
}
static const struct config_key probe_keys[] = {
    {.name = "probe_size", .type = config_type_double, .unit = "m",
     .offset = offsetof(struct sph_wall_config, geom), .doc = "shape = probe: its size"}};
static const struct config_plugin probe = {.section = "wall", .selector = "shape",
                                           .name = "probe", .keys = probe_keys, .nkeys = 1,
                                           .check = probe_check, .bounds = probe_bounds};

static const char probe_scene[] =
    "[run]\nname = probe\nmax_steps = 1\n[domain]\nxmin = 0\nxmax = 0.5\nymin = 0\nymax = 0.2\n"
    "[particles]\nspacing = 0.005\n[material.sand]\n[region.layer]\nmaterial = sand\n"
    "shape = box\nbox = 0.02 0.48 0.015 0.05\n[wall.base]\nshape = box\nbox = 0 0.5 0 0.015\n"
    "[wall.p]\n";

static void check_plugin(void) {
  const int id = config_register_plugin(&probe);
  CHECK(config_register_plugin(&probe) == id); /* again: a no-op */
  CHECK(config_plugin_of("wall", id) == &probe);
  char text[2048];
  struct sph_config *c = sph_calloc(1, sizeof *c);
  FILE *quiet = fopen("/dev/null", "w");
  snprintf(text, sizeof text, "%sshape = probe\nprobe_size = 0.05\n", probe_scene);
  probe_checked = 0;
  CHECK(config_load_text(c, text, "probe", stderr) == 0);
  CHECK(c->walls[1].shape == id && c->walls[1].geom[0] == 0.05 && probe_checked == 1);
  snprintf(text, sizeof text, "%sshape = probe\nprobe_size = 0.5\n", probe_scene);
  CHECK(config_load_text(c, text, "probe", quiet) != 0); /* its own check refuses */
  snprintf(text, sizeof text, "%sshape = probe\n", probe_scene);
  CHECK(config_load_text(c, text, "probe", quiet) != 0); /* its key is required */
  snprintf(text, sizeof text, "%sshape = box\nbox = 0 0.01 0.1 0.2\nprobe_size = 0.05\n",
           probe_scene);
  CHECK(config_load_text(c, text, "probe", quiet) != 0); /* and refused for a box */
  char *ref = reference_text();
  CHECK(strstr(ref, "`probe_size`") && strstr(ref, "`probe`")); /* documented */
  free(ref);
  fclose(quiet);
  free(c);
}

int main(int argc, char **argv) {
  sandsph_register_plugins(); /* the wall shapes' keys */
  if (argc < 3) {
    fprintf(stderr, "usage: %s minimal.ini full.ini\n", argv[0]);
    return 2;
  }
  check_minimal(argv[1]);
  check_full(argv[2]);
  for (int i = 1; i < argc; i++) check_roundtrip(argv[i]);
  check_plugin(); /* last: it adds a shape to the schema */
  /* The reference documents every section. */
  char *ref = reference_text();
  for (int s = 0; s < config_nsections; s++) {
    char h[96];
    snprintf(h, sizeof h, "## [%s", config_sections[s].name);
    CHECK(strstr(ref, h) != NULL);
  }
  free(ref);
  if (failures) fprintf(stderr, "%d checks failed\n", failures);
  else printf("all checks passed\n");
  return failures ? 1 : 0;
}
