/* The run configuration: one typed struct filled from an INI file through a
 * schema (src/config/schema.c). Every key has a type, a unit, a default (or
 * is required) and a range; see docs/config.md (generated from the schema). */
#ifndef SANDSPH_CONFIG_CONFIG_H
#define SANDSPH_CONFIG_CONFIG_H

#include <stdio.h>

#include "sandsph/constitutive/drucker_prager.h"
#include "sandsph/constitutive/model.h"
#include "sandsph/core/keys.h"
#include "sandsph/core/named.h"
#include "sandsph/kernel/kernel.h"

#define SPH_NAME_MAX 64
#define SPH_PATH_MAX 1024
#define SPH_MAX_MATERIALS 16
#define SPH_MAX_REGIONS 32
#define SPH_MAX_WALLS 32
#define SPH_MAX_PROCESSES 8
#define SPH_MAX_VERTICES 32
#define SPH_WALL_GEOM_MAX (2 * SPH_MAX_VERTICES) /* doubles of a wall shape's parameters */

/* Sizes of the bookkeeping tables at the end of struct sph_config. */
#define SPH_CONFIG_MAX_SECTIONS 20     /* sections in the schema */
#define SPH_CONFIG_MAX_SECTION_KEYS 24 /* keys in one section */
#define SPH_CONFIG_MAX_PLUGINS 16      /* registered plug-ins of one section */
#define SPH_CONFIG_MAX_OVERRIDES 64    /* --set options */
#define SPH_CONFIG_OVERRIDE_MAX 256    /* kept text of one --set, for messages */

/* enum sph_kernel_type: kernel/kernel.h; enum sph_dp_match and the models:
 * constitutive/. The stage methods are named here (config is below them). */
enum sph_geo_method { sph_geo_damped = 0, sph_geo_k0 = 1, sph_geo_implicit = 2 };
enum sph_geo_k0 { sph_geo_k0_elastic = 0, sph_geo_k0_jaky = 1 };
enum sph_geo_solver { sph_geo_gmres = 0, sph_geo_bicgstab = 1 };
enum sph_geo_unconverged { sph_geo_unconverged_warn = 0, sph_geo_unconverged_stop = 1 };
enum sph_shape {
  sph_shape_box = 0, sph_shape_polygon = 1 /* region shapes; wall shapes are plug-ins */
};
enum sph_slip { sph_slip_noslip = 0, sph_slip_freeslip = 1, sph_slip_coulomb = 2 };
enum sph_wall_stress { sph_wall_stress_diagonal = 0, sph_wall_stress_isotropic = 1 };
enum sph_engine { sph_engine_tasks = 0, sph_engine_owned = 1 };
/* [sph] momentum_correction (sph/rates_lanes.h, docs/theory.md) */
enum sph_momentum_correction {
  sph_mc_none = 0,         /* Bui's form, the kernel gradient uncorrected */
  sph_mc_bonet_lok = 1,    /* (S_a L_a + S_b L_b) gradW: conserves momentum */
  sph_mc_consistent = 2    /* (sig_b - sig_a) L_a gradW / rho_a: exact for linear stress */
};
enum sph_wall_side { sph_wall_side_left = 0, sph_wall_side_right = 1 };
enum sph_qs_check { sph_qs_off = 0, sph_qs_warn = 1, sph_qs_stop = 2 };
enum sph_qs_mode { sph_qs_given = 0, sph_qs_auto = 1 };
enum sph_process_every { sph_every_shortening = 0, sph_every_time = 1 };
enum sph_process_surface {
  sph_surface_flat = 0, sph_surface_slope = 1, sph_surface_fill_lows = 2
};

/* What [run] quasi_static = auto chose (src/config/quasi_static.c). */
struct sph_qs_choice {
  int applied;
  double thickness, density, stress; /* H (m), rho (kg/m^3), rho g H (Pa) */
  double young_in, young, young_factor; /* softest used material's E, Pa */
  double speed_in, speed, speed_factor; /* fastest wall's speed, m/s */
  const char *speed_bound;           /* "kinetic" or "inertial" */
  double strain, kinetic, inertial;  /* the three numbers as chosen */
  double steps;                      /* push steps for the shortening, about */
};

/* [material.NAME] */
struct sph_material_config {
  char name[SPH_NAME_MAX];
  int line;           /* line of the section header, for messages */
  double density;     /* kg/m^3 */
  double young;       /* Pa */
  double poisson;     /* - */
  double friction;    /* deg (phi) */
  double dilation;    /* deg (psi) */
  double cohesion;    /* Pa */
  int model;          /* enum constitutive_model_id */
  int dp_match;       /* enum sph_dp_match */
  double model_par[CONSTITUTIVE_KEYS_MAX]; /* the model's own keys (constitutive/model.h) */
};

/* [region.NAME]: soil particles on the lattice inside the shape */
struct sph_region_config {
  char name[SPH_NAME_MAX];
  int line;
  char material[SPH_NAME_MAX]; /* name of a [material.*] section */
  int material_id;             /* resolved index into materials[] */
  int shape;                   /* box or polygon */
  double box[4];               /* xmin xmax ymin ymax, m */
  int nvertices;
  double vertices[2 * SPH_MAX_VERTICES]; /* x0 y0 x1 y1 ..., m */
  double marker_thickness;     /* m; 0 = one marker for the region */
  int marker_offset;           /* added to the layer index */
  int priority;                /* later/higher priority wins overlaps */
};

/* [wall.NAME]: layers of Adami boundary particles */
struct sph_wall_config {
  char name[SPH_NAME_MAX];
  int line;
  int shape;                   /* box, segment, polygon or circle */
  int side;                    /* segment: particles on the left/right of p0->p1 */
  int layers;                  /* segment, polygon: particle layers along the edges (>= 3) */
  /* The shape's own parameters, in its own layout (its keys' offsets point
   * here: walls/shape_<name>.c), and how many values a variable list put
   * there (a polygon's vertices / 2). */
  double geom[SPH_WALL_GEOM_MAX];
  int ngeom;
  double velocity[2];          /* m/s, prescribed after the geostatic stage */
  double ramp_time;            /* s, velocity ramps linearly from 0 */
  int slip;                    /* enum sph_slip (walls/conditions.h) */
  double friction_angle;       /* deg, slip = coulomb: the wall's friction */
  double friction_cohesion;    /* Pa, slip = coulomb: its cohesion */
  int mobile;                  /* derived: velocity != 0 */
  double angular_velocity;     /* rad/s about pivot after the geostatic stage (ramped) */
  double pivot[2];             /* m, the centre of the rotation (required with it) */
  double stop_time;            /* s of push time after which the wall rests; 0 = never */
  double stop_travel;          /* m of translation after which it rests; 0 = no limit */
};

/* [process.NAME]: a timed process of the push stage that adds or removes
 * particles between steps (src/process/: one plug-in per kind). */
struct sph_process_config {
  char name[SPH_NAME_MAX];
  int line;
  int kind;                    /* a process plug-in (process/processes.c) */
  int every;                   /* enum sph_process_every */
  double interval;             /* m of shortening or s of time between actions; 0 = once */
  double start;                /* the first action at this shortening (m) or time (s) */
  int surface;                 /* enum sph_process_surface */
  double level;                /* m: flat surface height, or the point's height (slope) */
  double slope;                /* deg: surface dip, rising towards +x */
  double point_x;              /* m: the slope passes through (point_x, level) */
  double margin;               /* m: fill_lows fills up to the highest point - margin */
  /* the kinds' own keys (their plug-ins) */
  char material[SPH_NAME_MAX]; /* sedimentation: a [material.NAME] */
  int marker;                  /* sedimentation: marker (colour) of the new particles */
  char wall[SPH_NAME_MAX];     /* remove_wall: a [wall.NAME] */
};

struct sph_config {
  char source[SPH_PATH_MAX];   /* the INI file */

  /* [run] */
  char name[SPH_NAME_MAX];
  int dimension;               /* 2 (3 is rejected for now) */
  double shortening;           /* m: stop when the mobile wall moved this far */
  double end_time;             /* s: stop at this push time if > 0 */
  long max_steps;              /* 0 = unlimited (push steps) */
  double progress_interval;    /* s of wall-clock between progress lines */

  /* [domain] */
  double domain[4];            /* xmin xmax ymin ymax, m: all particles stay inside */
  int periodic_x;

  /* [particles] */
  double spacing;              /* m, Delta */
  double jitter;               /* soil offset from the lattice, fraction of Delta (scene/jitter.c) */
  long jitter_seed;            /* replica seed of the jitter */

  /* [kernel] */
  int kernel;                  /* enum sph_kernel_type */
  double h_over_spacing;       /* h / Delta */

  /* [sph] */
  int bonet_lok;               /* gradient correction in continuity/velocity gradient */
  int momentum_correction;     /* enum sph_momentum_correction */
  double hourglass;            /* hourglass-control coefficient (0 = off), sph/rates_lanes.h */
  double soil_repulsion;       /* soil-soil penalty below 0.3 spacing (0 = off), sph/rates.c */
  double av_alpha, av_beta;    /* Monaghan artificial viscosity */
  int artificial_stress;
  double as_epsilon, as_n;
  double density_min, density_max; /* clamp, relative to rho0 */
  double neighbour_skin;       /* fraction of support added to the cell edge */

  /* [gravity] */
  double gravity;              /* m/s^2, magnitude */
  double gravity_tilt;         /* deg: décollement dip beta, rotates g */
  double gravity_tilt_rate;    /* deg/s during the push stage */
  double gravity_tilt_max;     /* deg: bound on |tilt| */

  /* [time] */
  double cfl;                  /* dt = cfl h / (c_p + |v|max) */
  double dt_fixed;             /* s; > 0 overrides the CFL step */
  char integrator[SPH_NAME_MAX]; /* a name of time/integrator.c's registry */

  /* [walls] */
  int wall_stress;             /* enum sph_wall_stress */
  double wall_repulsion;       /* penalty strength (0 = off), see sph/rates.c */

  /* [parallel] */
  double balance_trigger;      /* re-split when max/mean cost - 1 exceeds it */
  long balance_interval;       /* steps between imbalance checks (0 = never) */
  int task_blocks;             /* OpenMP task blocks per rank (0 = auto) */
  int ranks_y;                 /* ranks along y of the decomposition (0 = auto) */
  int engine;                  /* enum sph_engine: how a rank's threads run the step */
  int trace_steps;             /* push steps whose tasks are traced (0 = off) */
  int overlap_reduction;       /* the push step's reduction overlaps the next step's rates */

  /* [geostatic] */
  int geostatic_enabled;
  double geo_damping;          /* xi: c_d = xi c_p / h */
  double geo_ke_tol;           /* kinetic energy / (M g H) tolerance */
  double geo_force_tol;        /* rms residual acceleration / g tolerance */
  long geo_min_steps, geo_max_steps;
  int geo_on_not_converged;    /* enum sph_geo_unconverged */
  int geo_method;              /* enum sph_geo_method */
  int geo_k0;                  /* method k0: enum sph_geo_k0 */
  long geo_settle_steps;       /* k0, implicit: damped steps after the initial state */
  int geo_solver;              /* implicit: enum sph_geo_solver */
  double geo_tol;              /* implicit: relative residual of each linear solve */
  long geo_max_iter;           /* implicit: Krylov iterations per solve */
  double geo_amg_strong_threshold; /* implicit: BoomerAMG strength threshold */
  double geo_stabilisation;    /* implicit: beta of the Laplacian penalty */
  long geo_corrections;        /* implicit: linear solves (defect corrections) at most */
  int geo_apply_displacement;  /* implicit: x += u */

  /* [output] */
  char output_dir[SPH_PATH_MAX]; /* may be overridden by --output */
  double snapshot_shortening;  /* m between snapshots, 0 = none by shortening */
  double snapshot_time;        /* s between snapshots, 0 = none by time */
  long series_interval;        /* steps between CSV rows */
  int snapshot_geostatic;      /* write the state at the end of the geostatic stage */
  double snapshot_wall;        /* s of wall clock between snapshots, 0 = none */
  int compress;                /* gzip level for snapshot datasets, 0 = none */

  /* [analysis] (read by the Python analysis; checked here) */
  char analysis_pusher[SPH_NAME_MAX]; /* the pusher's wall name, "auto" = found */

  /* [checkpoint] */
  long ckpt_steps;             /* steps between checkpoints, 0 = none */
  double ckpt_time;            /* s of simulated time between checkpoints */
  double ckpt_wall;            /* s of wall clock between checkpoints */
  int ckpt_keep;               /* checkpoints kept (oldest removed) */
  double max_wall_time;        /* [run]: checkpoint and stop before this, 0 = none */
  int qs_check;                /* [run] quasi_static_check: enum sph_qs_check */
  double qs_max_kinetic_ratio; /* [run] max_kinetic_ratio: kinetic / elastic energy */
  double qs_max_inertial;      /* [run] max_inertial_number */
  int qs_mode;                 /* [run] quasi_static: enum sph_qs_mode */
  double qs_strain;            /* [run] quasi_static_strain: rho g H / E */
  double qs_kinetic;           /* [run] quasi_static_kinetic: rho V^2 E / (rho g H)^2 */
  double qs_inertial;          /* [run] quasi_static_inertial: (V/H) dx sqrt(rho/(rho g H)) */

  int nmaterials, nregions, nwalls, nprocesses;
  struct sph_material_config materials[SPH_MAX_MATERIALS];
  struct sph_region_config regions[SPH_MAX_REGIONS];
  struct sph_wall_config walls[SPH_MAX_WALLS];
  struct sph_process_config processes[SPH_MAX_PROCESSES];

  /* Bookkeeping for messages (filled by config_load; everything from
   * section_line on is not configuration). A "where" value is > 0 for the
   * file line that set the key, -(1 + i) for the i-th --set override and
   * 0 when the key kept its default. Indices are the schema's (see below). */
  int section_line[SPH_CONFIG_MAX_SECTIONS]; /* header line of [run] etc. */
  int key_where[SPH_CONFIG_MAX_SECTIONS][SPH_CONFIG_MAX_SECTION_KEYS];
  int material_where[SPH_MAX_MATERIALS][SPH_CONFIG_MAX_SECTION_KEYS];
  int region_where[SPH_MAX_REGIONS][SPH_CONFIG_MAX_SECTION_KEYS];
  int wall_where[SPH_MAX_WALLS][SPH_CONFIG_MAX_SECTION_KEYS];
  int process_where[SPH_MAX_PROCESSES][SPH_CONFIG_MAX_SECTION_KEYS];
  int noverrides;
  char override_text[SPH_CONFIG_MAX_OVERRIDES][SPH_CONFIG_OVERRIDE_MAX];
  struct sph_qs_choice qs_choice; /* derived by config_load */
};

/* Parses `path` applying the `--set section.key=value` overrides in order.
 * On any error writes "file:line: [section] key: message" lines to `err`
 * and returns non-zero (the caller exits with sph_exit_bad_input). Nothing
 * is written to disk. Geometry consistency is checked too. */
int config_load(struct sph_config *cfg, const char *path, int noverrides,
                char *const *overrides, FILE *err);

/* The same from an INI text (e.g. the resolved config a checkpoint keeps);
 * source names it in messages. */
int config_load_text(struct sph_config *cfg, const char *text, const char *source, FILE *err);

/* Lines "  [section] key: checkpoint 'a', now 'b'" for every key whose
 * value differs and that changes the physics (everything but [run]
 * limits, [output], [checkpoint], [parallel], [time]: a run that blew up
 * may continue with a smaller time step); returns their number. */
int config_diff(const struct sph_config *a, const struct sph_config *b, char *report, size_t n);

/* Line `line` (0, 1, ...) of what quasi_static = auto chose, into buf;
 * returns 0 for an empty line, < 0 after the last, the length otherwise. */
int config_quasi_static_describe(const struct sph_config *cfg, int line, char *buf, size_t n);

/* Writes every key with its resolved value (defaults filled in) as INI. */
int config_write_resolved(const struct sph_config *cfg, FILE *out);

/* Writes the schema as a Markdown reference (docs/config.md). */
void config_write_reference(FILE *out);

/* Reports an input error found after parsing (geometry checks in scene.c)
 * in the standard form "file:line: [section] key: message" on stderr (rank 0
 * only). key may be NULL. Returns nothing; the caller counts errors.
 * Pass line = config_key_line(cfg, section, key): when that is 0 because the
 * key came from --set, the message starts "--set section.key=value:". */
void config_report(const struct sph_config *cfg, int line, const char *section,
                   const char *key, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

/* Line at which section.key was set in the file (or the section header line
 * when the key kept its default; 0 for command-line overrides/unknown). */
int config_key_line(const struct sph_config *cfg, const char *section,
                    const char *key);

/* What a constitutive model reads of a [material.NAME] section (its own
 * keys' values included): the one place a model's input is made. */
void config_constitutive_input(const struct sph_material_config *mc,
                               struct constitutive_input *in);

/* Material helpers: index into cfg->materials, -1 if there is none. */
int config_find_material(const struct sph_config *cfg, const char *name);

/* ---- The schema (src/config/schema.c), read by the loader and the checks
 * of src/config/ and by tools that describe the input. Every key of every
 * section is one config_key. ---- */

/* enum config_type, enum config_bound, struct config_key: core/keys.h */

struct config_section {
  const char *name;         /* "run", or the prefix of [material.NAME] */
  int instance;             /* 1 for [prefix.NAME] sections */
  int max_instances;
  size_t array_offset;      /* instance: the array in struct sph_config */
  size_t count_offset;      /* instance: its int count */
  size_t stride;            /* instance: sizeof one element */
  size_t name_offset, line_offset; /* instance: its name and line fields */
  const struct config_key *keys;
  int nkeys;
  const char *doc;
};

/* Named instance sections whose defaults differ, e.g. [material.microbeads]. */
struct config_preset {
  const char *section;      /* "material" */
  const char *name;         /* "microbeads" */
  const char *doc;
  const char *const (*values)[2]; /* {key, value} pairs, ended by {NULL, NULL} */
};

extern struct config_section config_sections[]; /* plug-ins add keys (below) */
extern const int config_nsections;

/* ---- Plug-ins that own their keys ---------------------------------------
 * A plug-in is one value of an enum key of an instance section (a wall
 * shape: [wall.NAME] shape = circle; a process: [process.NAME] kind =
 * erosion) with the keys only it reads, its
 * checks and the extent of its geometry. Registered before any config is
 * loaded (walls/shapes.c: walls_register_shapes), it is then part of the
 * schema: its name is a value of the enum, its keys are required (no
 * default) when it is chosen and refused otherwise, its checks run with
 * the others, and docs/config.md lists it. Its keys' offsets point into the
 * instance struct (for walls: into struct sph_wall_config's geom block,
 * which the shapes share, so a wall plug-in key has no default; a process
 * kind's keys have their own fields and may have one). */
struct config_check; /* a plug-in's view of the instance being checked */
struct config_plugin {
  const char *section;      /* "wall" or "process" */
  const char *selector;     /* the enum key choosing it: "shape" or "kind" */
  const char *name;         /* its value: "circle" */
  const struct config_key *keys;
  int nkeys;
  /* The plug-in's checks of one instance, after every key is read. */
  void (*check)(struct config_check *ck, const void *instance);
  /* Its geometry's extent at rest (the drive-out-of-the-domain check). */
  void (*bounds)(const void *instance, double lo[2], double hi[2]);
  /* The fastest speed at which one of its faces moves along its own normal
   * when it translates at v (the speed check); NULL: |v| (no face that
   * motion could slide along). */
  double (*normal_speed)(const void *instance, const double v[2]);
};
/* Adds p to the schema (once; again is a no-op); returns the enum value
 * that selects it. Aborts on a schema that cannot hold it (an internal
 * error: too many keys, a name taken, a key with a default). */
int config_register_plugin(const struct config_plugin *p);
/* Adds every constitutive model's own keys to [material] (once; the models
 * are below config, so the schema takes them from their registry). */
void config_register_models(void);
/* The push time at which wall w's motion ends ([wall] stop_time, or when
 * its ramped translation has covered stop_travel), INFINITY if never. */
double config_wall_stop_time(const struct sph_wall_config *w);
/* The plug-in of section `section` whose enum value is `id`, or NULL. */
const struct config_plugin *config_plugin_of(const char *section, int id);

/* What a plug-in's check may ask and say about its instance. */
const struct sph_config *config_check_config(const struct config_check *ck);
int config_check_key_given(struct config_check *ck, const char *key); /* with a valid value */
int config_check_key_fine(struct config_check *ck, const char *key);  /* not invalid */
/* A key of a plain section ([particles] spacing) is not invalid. */
int config_check_global_key_fine(struct config_check *ck, const char *section, const char *key);
void config_check_error(struct config_check *ck, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* 1 if the domain is valid and (x, y) inside it (to round-off). */
int config_check_inside(const struct config_check *ck, double x, double y);
int config_check_domain_ok(const struct config_check *ck);
/* The checks regions share: a box ordered and inside the domain; a
 * polygon inside, with a non-zero area, not crossing itself. */
void config_check_box(struct config_check *ck, const char *key, const double box[4]);
void config_check_polygon(struct config_check *ck, const char *key, const double *v, int n);
extern const struct config_preset config_presets[];
extern const int config_npresets;

#endif
