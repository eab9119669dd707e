/* The input schema: every section and key with its type, unit, default,
 * range and one-line description. The loader (src/config/) parses and
 * checks against it and docs/config.md is generated from it, so this
 * table is the single place where a key is defined. Defaults are written
 * as text and go through the same parser as the file, so the documented
 * default is the applied one. */
#include "sandsph/config/config.h"

#include <stddef.h>
#include <string.h>

#include "sandsph/core/error.h"
#include "internal.h"

#define CFG(f) offsetof(struct sph_config, f)
#define MAT(f) offsetof(struct sph_material_config, f)
#define REG(f) offsetof(struct sph_region_config, f)
#define WAL(f) offsetof(struct sph_wall_config, f)
#define PRC(f) offsetof(struct sph_process_config, f)

/* Range shorthands: GE/GT one-sided, IN closed, IN_OC (a, b], IN_CO [a, b),
 * IN_OO (a, b). */
#define GE(a) .bounds = config_has_min, .min = (a)
#define GT(a) .bounds = config_has_min | config_min_open, .min = (a)
#define IN(a, b) .bounds = config_has_min | config_has_max, .min = (a), .max = (b)
#define IN_OC(a, b)                                                     \
  .bounds = config_has_min | config_has_max | config_min_open, .min = (a), \
  .max = (b)
#define IN_CO(a, b)                                                     \
  .bounds = config_has_min | config_has_max | config_max_open, .min = (a), \
  .max = (b)
#define IN_OO(a, b)                                                      \
  .bounds = config_has_min | config_has_max | config_min_open |          \
            config_max_open,                                             \
  .min = (a), .max = (b)

#define DOUBLE .type = config_type_double
#define INT .type = config_type_int
#define LONG .type = config_type_long
#define BOOL .type = config_type_bool
#define STRING(cap) .type = config_type_string, .size = (cap)
#define ENUM(names) .type = config_type_enum, .enums = (names)
#define LIST(n) .type = config_type_list, .count = (n)

static const struct config_enum_name qs_check_names[] = {
    {"off", sph_qs_off}, {"warn", sph_qs_warn}, {"stop", sph_qs_stop}, {NULL, 0}};
static const struct config_enum_name qs_mode_names[] = {
    {"off", sph_qs_given}, {"auto", sph_qs_auto}, {NULL, 0}};
static const struct config_enum_name wall_stress_names[] = {
    {"diagonal", sph_wall_stress_diagonal},
    {"isotropic", sph_wall_stress_isotropic},
    {NULL, 0}};
static const struct config_enum_name engine_names[] = {
    {"tasks", sph_engine_tasks},
    {"owned", sph_engine_owned},
    {NULL, 0}};
static const struct config_enum_name dp_match_names[] = {
    {"plane_strain", sph_dp_plane_strain},
    {"compression_cone", sph_dp_compression_cone},
    {"plane_strain_flow", sph_dp_plane_strain_flow},
    {NULL, 0}};
static const struct config_enum_name momentum_correction_names[] = {
    {"none", sph_mc_none}, {"bonet_lok", sph_mc_bonet_lok},
    {"consistent", sph_mc_consistent}, {NULL, 0}};
static const struct config_enum_name region_shape_names[] = {
    {"box", sph_shape_box}, {"polygon", sph_shape_polygon}, {NULL, 0}};
/* The wall shapes: filled in by config_register_plugin (walls/shapes.c). */
static struct config_enum_name wall_shape_names[SPH_CONFIG_MAX_PLUGINS + 1];
/* The process kinds: likewise (process/processes.c). */
static struct config_enum_name process_kind_names[SPH_CONFIG_MAX_PLUGINS + 1];
static const struct config_enum_name process_every_names[] = {
    {"shortening", sph_every_shortening}, {"time", sph_every_time}, {NULL, 0}};
static const struct config_enum_name process_surface_names[] = {
    {"flat", sph_surface_flat}, {"slope", sph_surface_slope},
    {"fill_lows", sph_surface_fill_lows}, {NULL, 0}};
static const struct config_enum_name side_names[] = {
    {"left", sph_wall_side_left}, {"right", sph_wall_side_right}, {NULL, 0}};
static const struct config_enum_name slip_names[] = {
    {"noslip", sph_slip_noslip}, {"freeslip", sph_slip_freeslip},
    {"coulomb", sph_slip_coulomb}, {NULL, 0}};

static const struct config_key run_keys[] = {
    {.name = "name", STRING(SPH_NAME_MAX), .unit = "", .def = "run",
     .offset = CFG(name),
     .doc = "name of the run; the output goes to `output/<name>` unless output.dir is set"},
    {.name = "dimension", INT, .unit = "", .def = "2", IN(2, 3),
     .offset = CFG(dimension),
     .doc = "spatial dimension; only 2 is implemented"},
    {.name = "shortening", DOUBLE, .unit = "m", .def = "0", GE(0),
     .offset = CFG(shortening),
     .doc = "stop when the mobile wall has moved this far; 0 = no limit (needs a mobile wall)"},
    {.name = "end_time", DOUBLE, .unit = "s", .def = "0", GE(0),
     .offset = CFG(end_time),
     .doc = "stop at this push time (after the geostatic stage); 0 = no limit"},
    {.name = "max_steps", LONG, .unit = "steps", .def = "0", GE(0),
     .offset = CFG(max_steps),
     .doc = "stop after this many push steps; 0 = no limit"},
    {.name = "progress_interval", DOUBLE, .unit = "s (wall clock)", .def = "10",
     GE(0), .offset = CFG(progress_interval),
     .doc = "wall-clock time between progress lines"},
    {.name = "max_wall_time", DOUBLE, .unit = "s (wall clock)", .def = "0", GE(0),
     .offset = CFG(max_wall_time),
     .doc = "write a checkpoint and stop (exit 0) once the run has used this much "
            "wall-clock time; 0 = no limit"},
    {.name = "quasi_static_check", ENUM(qs_check_names), .unit = "", .def = "warn",
     .offset = CFG(qs_check),
     .doc = "in the push stage, at every series row: warn (or stop, exit 1) when the "
            "kinetic/elastic energy ratio or the inertial number passes its limit "
            "(docs/performance.md#quasi-static)"},
    {.name = "max_kinetic_ratio", DOUBLE, .unit = "-", .def = "1", GT(0),
     .offset = CFG(qs_max_kinetic_ratio),
     .doc = "limit on kinetic / elastic energy of the soil (series.csv kinetic_ratio; "
            "the quick taper 0.04-0.07, the quick S-point 0.18-0.21, the quick stable "
            "wedge 0.27 (it slides as a body), the taper at 4x its wall speed 0.6-0.8)"},
    {.name = "max_inertial_number", DOUBLE, .unit = "-", .def = "0.01", GT(0),
     .offset = CFG(qs_max_inertial),
     .doc = "limit on the inertial number gamma_rms dx sqrt(rho/p) (series.csv inertial; "
            "the quick taper 0.003-0.0045, S-point 0.003, stable wedge 0.007, the taper at "
            "4x its wall speed 0.013-0.015)"},
    {.name = "quasi_static", ENUM(qs_mode_names), .unit = "", .def = "off",
     .offset = CFG(qs_mode),
     .doc = "auto: soften every soil material's young and speed up every mobile wall, "
            "each by one factor, to the targets below, from the soil's thickness H and "
            "base stress rho g H (docs/performance.md#quasi-static-auto); off: the "
            "file's E and V"},
    {.name = "quasi_static_strain", DOUBLE, .unit = "-", .def = "0.004", IN_OC(0, 0.05),
     .offset = CFG(qs_strain),
     .doc = "auto: elastic strain rho g H / E of the softest soil under its weight "
            "(E is never raised above the file's)"},
    {.name = "quasi_static_kinetic", DOUBLE, .unit = "-", .def = "0.2", IN_OC(0, 1),
     .offset = CFG(qs_kinetic),
     .doc = "auto: kinetic over elastic energy rho V^2 E / (rho g H)^2 of soil moving at "
            "the wall speed (E of the stiffest soil)"},
    {.name = "quasi_static_inertial", DOUBLE, .unit = "-", .def = "0.003", IN_OC(0, 0.1),
     .offset = CFG(qs_inertial),
     .doc = "auto: inertial number (V/H) dx sqrt(rho/(rho g H)); the wall speed is the "
            "lower of this bound and the kinetic one"},
};

static const struct config_key domain_keys[] = {
    {.name = "xmin", DOUBLE, .unit = "m", .def = NULL, .offset = CFG(domain[0]),
     .doc = "left edge of the domain; every particle stays inside"},
    {.name = "xmax", DOUBLE, .unit = "m", .def = NULL, .offset = CFG(domain[1]),
     .doc = "right edge of the domain, > xmin"},
    {.name = "ymin", DOUBLE, .unit = "m", .def = NULL, .offset = CFG(domain[2]),
     .doc = "bottom edge of the domain"},
    {.name = "ymax", DOUBLE, .unit = "m", .def = NULL, .offset = CFG(domain[3]),
     .doc = "top edge of the domain, > ymin"},
    {.name = "periodic_x", BOOL, .unit = "", .def = "false",
     .offset = CFG(periodic_x), .doc = "periodic boundary in x"},
};

static const struct config_key particles_keys[] = {
    {.name = "spacing", DOUBLE, .unit = "m", .def = NULL, IN_OC(0, 1),
     .offset = CFG(spacing),
     .doc = "initial particle spacing Delta (lattice step); the domain must be at least 4 spacings wide"},
    {.name = "jitter", DOUBLE, .unit = "spacing", .def = "0", IN(0, 0.25),
     .offset = CFG(jitter),
     .doc = "moves each soil particle once, at the scene's build, off its lattice point by up "
            "to jitter spacings (uniform over the disc; a hash of its global id and "
            "jitter_seed, so the same on any rank count): replicas of a run. 0 = the lattice"},
    {.name = "jitter_seed", LONG, .unit = "", .def = "1", GE(0),
     .offset = CFG(jitter_seed), .doc = "seed of the lattice jitter: one replica per seed"},
};

static const struct config_key kernel_keys[] = {
    {.name = "type", ENUM(kernel_names), .unit = "", .def = "wendland_c2",
     .offset = CFG(kernel), .doc = "smoothing kernel"},
    {.name = "h_over_spacing", DOUBLE, .unit = "", .def = "1.3", IN(1.0, 4.0),
     .offset = CFG(h_over_spacing), .doc = "smoothing length h / Delta"},
};

static const struct config_key sph_keys[] = {
    {.name = "bonet_lok", BOOL, .unit = "", .def = "true",
     .offset = CFG(bonet_lok),
     .doc = "Bonet-Lok gradient correction in the continuity equation and velocity gradient"},
    {.name = "momentum_correction", ENUM(momentum_correction_names), .unit = "", .def = "none",
     .offset = CFG(momentum_correction),
     .doc = "the kernel gradient of the momentum equation: none (Bui's form, uncorrected), "
            "bonet_lok (each particle's stress with its own Bonet-Lok matrix, (S_a L_a + "
            "S_b L_b) gradW, Bonet & Lok 1999: antisymmetric pair forces, momentum "
            "conserved) or consistent ((sig_b - sig_a) L_a gradW / rho_a: exact for a linear "
            "stress, momentum not conserved; blows up on the tilting table: for tests); one "
            "rank only (docs/theory.md)"},
    {.name = "hourglass", DOUBLE, .unit = "", .def = "0", IN(0, 10),
     .offset = CFG(hourglass),
     .doc = "hourglass control: a viscosity on the part of a pair's relative velocity that "
            "the particles' velocity gradients (of the last step) do not predict, this "
            "coefficient times Monaghan's linear term; 0 = off; one rank only "
            "(docs/theory.md)"},
    {.name = "soil_repulsion", DOUBLE, .unit = "-", .def = "0", IN(0, 10),
     .offset = CFG(soil_repulsion),
     .doc = "penalty between soil particles closer than 0.3 spacing (crushed at moving wall "
            "feet, where the kernel gradient vanishes and pairs merge): an acceleration "
            "soil_repulsion c_p^2 / spacing (1 - r / (0.3 spacing))^2 apart; 0 = off. Idle at "
            "sand's spacings, so a run without such pairs keeps its bits"},
    {.name = "av_alpha", DOUBLE, .unit = "", .def = "1.0", IN(0, 10),
     .offset = CFG(av_alpha), .doc = "Monaghan artificial viscosity, linear term"},
    {.name = "av_beta", DOUBLE, .unit = "", .def = "1.0", IN(0, 10),
     .offset = CFG(av_beta), .doc = "Monaghan artificial viscosity, quadratic term"},
    {.name = "artificial_stress", BOOL, .unit = "", .def = "false",
     .offset = CFG(artificial_stress),
     .doc = "Monaghan/Gray artificial stress against tensile instability"},
    {.name = "as_epsilon", DOUBLE, .unit = "", .def = "0.3", IN(0, 1),
     .offset = CFG(as_epsilon), .doc = "artificial stress factor epsilon"},
    {.name = "as_n", DOUBLE, .unit = "", .def = "2.55", IN(1, 10),
     .offset = CFG(as_n), .doc = "artificial stress exponent n"},
    {.name = "density_min", DOUBLE, .unit = "rho0", .def = "0.5", IN_OO(0, 1),
     .offset = CFG(density_min),
     .doc = "lower density clamp, relative to the reference density"},
    {.name = "density_max", DOUBLE, .unit = "rho0", .def = "1.5", IN_OO(1, 10),
     .offset = CFG(density_max),
     .doc = "upper density clamp, relative to the reference density"},
    {.name = "neighbour_skin", DOUBLE, .unit = "", .def = "0.1", IN(0, 1),
     .offset = CFG(neighbour_skin),
     .doc = "fraction of the kernel support added to the cell edge"},
};

static const struct config_key gravity_keys[] = {
    {.name = "magnitude", DOUBLE, .unit = "m/s^2", .def = "9.81", IN(0, 100),
     .offset = CFG(gravity), .doc = "magnitude of gravity"},
    {.name = "tilt", DOUBLE, .unit = "deg", .def = "0", IN(-90, 90),
     .offset = CFG(gravity_tilt),
     .doc = "rotation of gravity: the basal (decollement) dip beta"},
    {.name = "tilt_rate", DOUBLE, .unit = "deg/s", .def = "0", IN(-100, 100),
     .offset = CFG(gravity_tilt_rate),
     .doc = "tilt grows by this rate during the push stage (tilting-table slope "
            "tests; the geostatic stage uses tilt)"},
    {.name = "tilt_max", DOUBLE, .unit = "deg", .def = "90", IN(-90, 90),
     .offset = CFG(gravity_tilt_max),
     .doc = "bound on |tilt| reached by tilt_rate"},
};

static const struct config_key time_keys[] = {
    /* Up to 2 on purpose: a test drives a run unstable with a large CFL. */
    {.name = "cfl", DOUBLE, .unit = "", .def = "0.2", IN_OC(0, 2),
     .offset = CFG(cfl), .doc = "CFL number: dt = cfl h / (c_p + |v|max)"},
    {.name = "dt", DOUBLE, .unit = "s", .def = "0", GE(0),
     .offset = CFG(dt_fixed),
     .doc = "fixed time step; 0 = CFL step, > 0 overrides it"},
    {.name = "integrator", STRING(SPH_NAME_MAX), .unit = "", .def = "symplectic_euler",
     .offset = CFG(integrator),
     .doc = "time integrator (src/time/): symplectic_euler (v then x with the new v; "
            "density and stress by forward Euler)"},
};

static const struct config_key walls_keys[] = {
    {.name = "stress_extrapolation", ENUM(wall_stress_names), .unit = "",
     .def = "diagonal", .offset = CFG(wall_stress),
     .doc = "stress given to wall particles (Adami extrapolation): full diagonal or isotropic"},
    {.name = "repulsion", DOUBLE, .unit = "-", .def = "0.1", IN(0, 10),
     .offset = CFG(wall_repulsion),
     .doc = "penalty against wall penetration: soil closer than 0.75 spacing to a wall "
            "particle is pushed back with an acceleration repulsion c_p^2 / spacing "
            "(1 - r / (0.75 spacing))^2; 0 = off"},
};

static const struct config_key parallel_keys[] = {
    {.name = "balance_trigger", DOUBLE, .unit = "-", .def = "0.1", GE(0),
     .offset = CFG(balance_trigger),
     .doc = "re-split the cell columns among ranks when the most loaded rank's cost "
            "exceeds the mean by this fraction"},
    {.name = "balance_interval", LONG, .unit = "steps", .def = "500", GE(0),
     .offset = CFG(balance_interval),
     .doc = "steps after which a load-imbalance check is due; it runs at the next "
            "neighbour rebuild (which the motion decides), so results do not change; "
            "0 = keep the initial split"},
    {.name = "ranks_y", INT, .unit = "", .def = "0", IN(0, 65536), .offset = CFG(ranks_y),
     .doc = "ranks along y (the vertical) of the decomposition: the ranks form ranks/ranks_y "
            "slabs of cell columns along x, each cut into ranks_y runs of rows, all at equal "
            "measured cost; it must divide the rank count. 0 = the fewest that leave every "
            "slab at least 2 columns wide (1 while the ranks are at most half the columns). "
            "Results are the same bits on any split"},
    {.name = "task_blocks", INT, .unit = "", .def = "0", IN(0, 4096),
     .offset = CFG(task_blocks),
     .doc = "task blocks per rank: runs of owned cells of about equal measured cost, each "
            "more than a cell column long (so that a block touches only the two beside it); "
            "0 = 4 per thread"},
    {.name = "engine", ENUM(engine_names), .unit = "", .def = "tasks", .offset = CFG(engine),
     .doc = "how a rank's threads run a step: `tasks`, a graph of OpenMP tasks any thread "
            "may run (a thread slowed by another process runs fewer blocks); `owned`, each "
            "thread always runs the same blocks, ordered by flags (1.4x faster at 2 threads "
            "on an idle machine, docs/performance.md; a slowed thread holds every step up). "
            "Results are the same bits either way"},
    {.name = "overlap_reduction", BOOL, .unit = "", .def = "true", .offset = CFG(overlap_reduction),
     .doc = "in the push stage on more than one rank, the step's one reduction (the maxima "
            "that set the next time step and the rebuild, the control flags) completes while "
            "the next step's pair data and rates are computed: they go ahead on the present "
            "neighbour lists and are redone, after the rebuild, on the rare step the "
            "reduction says the lists are stale. Signals and wall-clock limits then act one "
            "step later. Results are the same bits either way (docs/parallel.md)"},
    {.name = "trace_steps", INT, .unit = "steps", .def = "0", IN(0, 100000),
     .offset = CFG(trace_steps),
     .doc = "record every task (thread, phase, block, start, end) of this many push steps "
            "from the push's 10th step into tasks.rank<R>.csv of the run directory, for "
            "tools/plot_tasks.py; 0 = off"},
};

/* [geostatic] method: without hypre at build time `implicit` is not a
 * valid value, so config_load rejects it before any work. */
#include "sandsph_config.h"
static const struct config_enum_name geo_method_names[] = {
    {"damped", sph_geo_damped},
    {"k0", sph_geo_k0},
#if SANDSPH_HAVE_HYPRE
    {"implicit", sph_geo_implicit},
#else
    /* shows in the rejection message of `implicit`: "expected one of
     * damped, k0, (implicit: not in this build, needs hypre)" */
    {"(implicit: not in this build, needs hypre)", -1},
#endif
    {NULL, 0}};
static const struct config_enum_name geo_k0_names[] = {
    {"elastic", sph_geo_k0_elastic}, {"jaky", sph_geo_k0_jaky}, {NULL, 0}};
static const struct config_enum_name geo_unconverged_names[] = {
    {"warn", sph_geo_unconverged_warn}, {"stop", sph_geo_unconverged_stop}, {NULL, 0}};
static const struct config_enum_name geo_solver_names[] = {
    {"gmres", sph_geo_gmres}, {"bicgstab", sph_geo_bicgstab}, {NULL, 0}};

static const struct config_key geostatic_keys[] = {
    {.name = "enabled", BOOL, .unit = "", .def = "true",
     .offset = CFG(geostatic_enabled),
     .doc = "relax the scene under gravity before the walls move"},
    {.name = "damping", DOUBLE, .unit = "", .def = "0.05", IN(0, 1),
     .offset = CFG(geo_damping), .doc = "damping ratio xi: c_d = xi c_p / h"},
    {.name = "ke_tol", DOUBLE, .unit = "", .def = "1e-7", GE(0),
     .offset = CFG(geo_ke_tol),
     .doc = "converged when kinetic energy / (M g H) is below this ..."},
    {.name = "force_tol", DOUBLE, .unit = "", .def = "1e-3", GE(0),
     .offset = CFG(geo_force_tol),
     .doc = "... and the rms residual acceleration / g is below this"},
    {.name = "min_steps", LONG, .unit = "steps", .def = "200", GE(0),
     .offset = CFG(geo_min_steps), .doc = "at least this many relaxation steps"},
    {.name = "max_steps", LONG, .unit = "steps", .def = "200000", GE(1),
     .offset = CFG(geo_max_steps),
     .doc = "at most this many relaxation steps (>= min_steps)"},
    {.name = "on_not_converged", ENUM(geo_unconverged_names), .unit = "", .def = "warn",
     .offset = CFG(geo_on_not_converged),
     .doc = "when the stage ends unconverged (damped: max_steps reached; k0, implicit: "
            "force_tol not reached): `warn` says so on stderr (also under --quiet) and "
            "pushes on from the state reached; `stop` ends the run with status 1, the damped "
            "stage after a checkpoint that a restart with a larger max_steps continues"},
    {.name = "method", ENUM(geo_method_names), .unit = "", .def = "damped",
     .offset = CFG(geo_method),
     .doc = "how the initial stress is made (docs/geostatic.md): `damped` relaxation; "
            "`k0`: sigma_v = rho g depth, sigma_h = K0 sigma_v, then a return to the "
            "yield surface and settle_steps damped steps; `implicit`: the SPH elastic "
            "equilibrium solved with hypre (needs a build with hypre), then the same"},
    {.name = "k0", ENUM(geo_k0_names), .unit = "", .def = "elastic",
     .offset = CFG(geo_k0),
     .doc = "method k0: K0 = nu / (1 - nu) (`elastic`) or 1 - sin(phi) (`jaky`)"},
    {.name = "settle_steps", LONG, .unit = "steps", .def = "200", GE(0),
     .offset = CFG(geo_settle_steps),
     .doc = "methods k0 and implicit: damped steps after the initial state"},
    {.name = "solver", ENUM(geo_solver_names), .unit = "", .def = "gmres",
     .offset = CFG(geo_solver),
     .doc = "method implicit: Krylov solver, BoomerAMG preconditioned"},
    {.name = "tol", DOUBLE, .unit = "", .def = "1e-8", IN_OO(0, 1),
     .offset = CFG(geo_tol),
     .doc = "method implicit: the smallest relative residual a linear solve is asked for "
            "(each asks for a tenth of force_tol g over the current residual, or 0.05 "
            "while the soil yields)"},
    {.name = "max_iter", LONG, .unit = "", .def = "500", IN(1, 100000),
     .offset = CFG(geo_max_iter),
     .doc = "method implicit: Krylov iterations per linear solve at most"},
    {.name = "amg_strong_threshold", DOUBLE, .unit = "", .def = "0.5", IN_OO(0, 1),
     .offset = CFG(geo_amg_strong_threshold),
     .doc = "method implicit: BoomerAMG strength threshold (systems AMG, one function per "
            "displacement component and particle sub-lattice)"},
    {.name = "stabilisation", DOUBLE, .unit = "", .def = "0", IN(0, 10),
     .offset = CFG(geo_stabilisation),
     .doc = "method implicit: weight beta of a Laplacian penalty beta G/rho lap(u) added "
            "to the matrix BoomerAMG is built on, never to the equations; 0 = none "
            "(fastest, see docs/geostatic.md)"},
    {.name = "corrections", LONG, .unit = "", .def = "20", IN(1, 1000),
     .offset = CFG(geo_corrections),
     .doc = "method implicit: linear solves at most; each corrects the state by the "
            "residual of the explicit scheme (then returns it to the yield surface), "
            "until its rms / g is below force_tol"},
    {.name = "apply_displacement", BOOL, .unit = "", .def = "false",
     .offset = CFG(geo_apply_displacement),
     .doc = "method implicit: move the soil particles by the solved displacement (the "
            "matrix misses the geometric stiffness, so the corrections converge worse)"},
};

static const struct config_key output_keys[] = {
    {.name = "dir", STRING(SPH_PATH_MAX), .unit = "", .def = "",
     .def_doc = "output/<run.name>", .offset = CFG(output_dir),
     .doc = "output directory; the command line option --output overrides it"},
    {.name = "snapshot_shortening", DOUBLE, .unit = "m", .def = "0.01", GE(0),
     .offset = CFG(snapshot_shortening),
     .doc = "shortening between snapshots; 0 = none by shortening"},
    {.name = "snapshot_time", DOUBLE, .unit = "s", .def = "0", GE(0),
     .offset = CFG(snapshot_time),
     .doc = "push time between snapshots; 0 = none by time"},
    {.name = "series_interval", LONG, .unit = "steps", .def = "100", GE(1),
     .offset = CFG(series_interval), .doc = "steps between rows of the CSV time series"},
    {.name = "snapshot_geostatic", BOOL, .unit = "", .def = "true",
     .offset = CFG(snapshot_geostatic),
     .doc = "write a snapshot at the end of the geostatic stage"},
    {.name = "snapshot_wall", DOUBLE, .unit = "s (wall clock)", .def = "0", GE(0),
     .offset = CFG(snapshot_wall),
     .doc = "wall-clock time between snapshots; 0 = none by wall clock"},
    {.name = "compress", INT, .unit = "", .def = "0", IN(0, 9),
     .offset = CFG(compress),
     .doc = "gzip level of the snapshot datasets (chunked); 0 = uncompressed"},
};

static const struct config_key checkpoint_keys[] = {
    {.name = "every_steps", LONG, .unit = "steps", .def = "0", GE(0),
     .offset = CFG(ckpt_steps), .doc = "steps between checkpoints; 0 = none by steps"},
    {.name = "every_time", DOUBLE, .unit = "s", .def = "0", GE(0),
     .offset = CFG(ckpt_time),
     .doc = "simulated push time between checkpoints; 0 = none by time"},
    {.name = "every_wall", DOUBLE, .unit = "s (wall clock)", .def = "1800", GE(0),
     .offset = CFG(ckpt_wall),
     .doc = "wall-clock time between checkpoints; 0 = none by wall clock"},
    {.name = "keep", INT, .unit = "", .def = "2", IN(1, 1000),
     .offset = CFG(ckpt_keep), .doc = "checkpoints kept; older ones are removed"},
};

static const struct config_key analysis_keys[] = {
    {.name = "pusher", STRING(SPH_NAME_MAX), .unit = "", .def = "auto",
     .offset = CFG(analysis_pusher),
     .doc = "the wall (NAME or wall.NAME of a [wall.NAME] section) whose face the analysis "
            "measures the wedge or the extension from (docs/analysis.md); auto: the "
            "tallest mobile wall; the run does not use it"},
};

/* The keys every material has; each model adds its own (config_register_models). */
static struct config_key material_keys[SPH_CONFIG_MAX_SECTION_KEYS] = {
    {.name = "density", DOUBLE, .unit = "kg/m^3", .def = "1560", IN_OC(0, 1e5),
     .offset = MAT(density), .doc = "bulk density rho0"},
    {.name = "young", DOUBLE, .unit = "Pa", .def = "5e6", GT(0),
     .offset = MAT(young), .doc = "Young's modulus E"},
    {.name = "poisson", DOUBLE, .unit = "", .def = "0.3", IN_CO(0, 0.5),
     .offset = MAT(poisson), .doc = "Poisson's ratio nu"},
    {.name = "friction", DOUBLE, .unit = "deg", .def = "32", IN(0, 89),
     .offset = MAT(friction), .doc = "internal friction angle phi"},
    {.name = "dilation", DOUBLE, .unit = "deg", .def = "0", IN(0, 89),
     .offset = MAT(dilation), .doc = "dilation angle psi, <= friction"},
    {.name = "cohesion", DOUBLE, .unit = "Pa", .def = "10", GE(0),
     .offset = MAT(cohesion), .doc = "cohesion c"},
    {.name = "model", ENUM(constitutive_model_names), .unit = "", .def = "drucker_prager",
     .offset = MAT(model),
     .doc = "constitutive model (src/constitutive/): drucker_prager (elastic-perfectly "
            "plastic, the paper's), drucker_prager_softening (friction and cohesion fall "
            "linearly with the plastic strain eps_p from friction, cohesion to "
            "friction_residual, cohesion_residual between softening_start and softening_end: "
            "its own keys, below) or elastic (linear, ignores friction, dilation, cohesion). "
            "A model's own keys come from its file (struct constitutive_model keys)"},
    {.name = "dp_match", ENUM(dp_match_names), .unit = "", .def = "plane_strain",
     .offset = MAT(dp_match),
     .doc = "how the Drucker-Prager cone is fitted to Mohr-Coulomb: plane_strain (the "
            "paper's; plastic flow with psi < phi then mobilises less than phi: 30.5 deg "
            "in-plane, 26.9 deg on a psi = 0 band for phi = 32), plane_strain_flow (the "
            "plane-strain flow state meets phi for the chosen psi; = plane_strain at psi = "
            "phi), compression_cone (triaxial outer cone)"},
};
enum { material_common_keys = 8 }; /* the entries above (checked by config_register_models) */

static const struct config_key region_keys[] = {
    {.name = "material", STRING(SPH_NAME_MAX), .unit = "", .def = NULL,
     .offset = REG(material), .doc = "name of a [material.NAME] section"},
    {.name = "shape", ENUM(region_shape_names), .unit = "", .def = NULL,
     .offset = REG(shape), .doc = "box or polygon"},
    {.name = "box", LIST(4), .unit = "m", .def = NULL, .when_key = "shape",
     .when_value = "box", .offset = REG(box),
     .doc = "xmin xmax ymin ymax, inside the domain"},
    {.name = "vertices", .type = config_type_list, .count = 0, .min_count = 6,
     .max_count = 2 * SPH_MAX_VERTICES, .group = 2,
     .count_offset = REG(nvertices), .unit = "m", .def = NULL,
     .when_key = "shape", .when_value = "polygon", .offset = REG(vertices),
     .doc = "x0 y0 x1 y1 ...: 3 to 32 vertices, inside the domain, non-zero area"},
    {.name = "marker_thickness", DOUBLE, .unit = "m", .def = "0", GE(0),
     .offset = REG(marker_thickness),
     .doc = "thickness of the passive marker layers, counted from the region's own lowest "
            "point (plus marker_offset); 0 = one marker for the region"},
    {.name = "marker_offset", INT, .unit = "", .def = "0",
     .offset = REG(marker_offset), .doc = "added to the marker layer index"},
    {.name = "priority", INT, .unit = "", .def = "0", .offset = REG(priority),
     .doc = "where regions overlap, the higher priority (then the later one) wins"},
};

/* The keys every wall has; each shape adds its own (config_register_plugin). */
static struct config_key wall_keys[SPH_CONFIG_MAX_SECTION_KEYS] = {
    {.name = "shape", ENUM(wall_shape_names), .unit = "", .def = NULL,
     .offset = WAL(shape),
     .doc = "the wall's shape (a plug-in, src/walls/shape_<name>.c, with its own keys below: "
            "box filled with lattice particles; segment; polygon, a rigid body filled with "
            "particles, rows along its edges and the lattice inside; circle, a rigid disc "
            "filled with rings of particles at the spacing)"},
    {.name = "side", ENUM(side_names), .unit = "", .def = "left",
     .offset = WAL(side),
     .doc = "segment: particle layers on the left or right of p0 -> p1"},
    {.name = "layers", INT, .unit = "", .def = "3", IN(3, 10),
     .offset = WAL(layers),
     .doc = "segment: number of particle layers; polygon: rows along each edge; "
            "circle: not used (rings down to the centre)"},
    {.name = "velocity", LIST(2), .unit = "m/s", .def = "0 0",
     .offset = WAL(velocity),
     .doc = "vx vy after the geostatic stage; non-zero makes the wall mobile"},
    {.name = "ramp_time", DOUBLE, .unit = "s", .def = "0", GE(0),
     .offset = WAL(ramp_time),
     .doc = "the velocity ramps linearly from 0 over this time"},
    {.name = "slip", ENUM(slip_names), .unit = "", .def = "noslip",
     .offset = WAL(slip),
     .doc = "noslip (Adami), freeslip, or coulomb: sticks like noslip until the "
            "soil's shear traction on the wall reaches c_b + tan(phi_b) N, then "
            "slides with that traction (docs/theory.md)"},
    {.name = "friction_angle", DOUBLE, .unit = "deg", .def = NULL, IN(0, 60),
     .when_key = "slip", .when_value = "coulomb", .offset = WAL(friction_angle),
     .doc = "slip = coulomb: the wall's friction angle phi_b"},
    {.name = "friction_cohesion", DOUBLE, .unit = "Pa", .def = "0", GE(0),
     .when_key = "slip", .when_value = "coulomb", .offset = WAL(friction_cohesion),
     .doc = "slip = coulomb: the wall's cohesion c_b"},
    {.name = "angular_velocity", DOUBLE, .unit = "rad/s", .def = "0",
     .offset = WAL(angular_velocity),
     .doc = "rotation rate (counter-clockwise > 0) about `pivot` after the geostatic stage, "
            "ramped like the velocity over ramp_time; the wall moves rigidly: x = pivot + "
            "d(t) + R(theta(t)) (x0 - pivot), its normal turns with it; 0 = no rotation"},
    {.name = "pivot", LIST(2), .unit = "m", .def = "0 0", .offset = WAL(pivot),
     .doc = "x y of the rotation centre at rest (it moves with the wall's velocity); "
            "required with a non-zero angular_velocity; also the point wall torques are "
            "taken about (series.csv)"},
    {.name = "stop_time", DOUBLE, .unit = "s", .def = "0", GE(0),
     .offset = WAL(stop_time),
     .doc = "push time after which the wall rests where it is (velocity and rotation 0; "
            "the push time of the run, after any quasi_static speed-up); 0 = never"},
    {.name = "stop_travel", DOUBLE, .unit = "m", .def = "0", GE(0),
     .offset = WAL(stop_travel),
     .doc = "the wall rests once its translation has covered this distance (its rotation "
            "stops with it; needs a velocity); 0 = no limit; with stop_time, the earlier "
            "ends the motion"},
};
enum { wall_common_keys = 12 }; /* the entries above (checked by config_register_plugin) */

/* The keys every process has (its schedule, and the surface sedimentation
 * fills to or erosion cuts at); each kind adds its own (config_register_plugin)
 * and its check refuses the common keys it does not read. */
static struct config_key process_keys[SPH_CONFIG_MAX_SECTION_KEYS] = {
    {.name = "kind", ENUM(process_kind_names), .unit = "", .def = NULL, .offset = PRC(kind),
     .doc = "what the process does between push steps (a plug-in, src/process/process_<kind>.c, "
            "with its own keys below): sedimentation fills the surface up to `surface` with new "
            "soil at rest in its geostatic state; erosion removes the soil above `surface`; "
            "remove_wall takes a wall's particles out (a gate lifted out of the sand)"},
    {.name = "every", ENUM(process_every_names), .unit = "", .def = "shortening",
     .offset = PRC(every),
     .doc = "what start and interval count: the push's shortening (m) or its time (s)"},
    {.name = "interval", DOUBLE, .unit = "m or s", .def = "0", GE(0), .offset = PRC(interval),
     .doc = "between two actions, in shortening or time (`every`); 0 = once, at start"},
    {.name = "start", DOUBLE, .unit = "m or s", .def = "0", GE(0), .offset = PRC(start),
     .doc = "the first action, after the first push step at or past this shortening or time"},
    {.name = "surface", ENUM(process_surface_names), .unit = "", .def = "flat",
     .offset = PRC(surface),
     .doc = "flat: y = level; slope: y = level + tan(slope) (x - point_x); fill_lows "
            "(sedimentation): y = the highest soil point - margin, at each action"},
    {.name = "level", DOUBLE, .unit = "m", .def = "0", .offset = PRC(level),
     .doc = "surface = flat: its height; slope: its height at x = point_x"},
    {.name = "slope", DOUBLE, .unit = "deg", .def = "0", IN_OO(-90, 90), .offset = PRC(slope),
     .doc = "surface = slope: its dip, rising towards +x (> 0) or towards -x (< 0)"},
    {.name = "point_x", DOUBLE, .unit = "m", .def = "0", .offset = PRC(point_x),
     .doc = "surface = slope: the x at which it has height `level`"},
    {.name = "margin", DOUBLE, .unit = "m", .def = "0", GE(0), .offset = PRC(margin),
     .doc = "surface = fill_lows: how far below the highest soil point the fill stops"},
};
enum { process_common_keys = 9 }; /* the entries above (checked by config_register_plugin) */

#define NKEYS(a) ((int)(sizeof(a) / sizeof((a)[0])))
#define PLAIN(n, k, d) \
  {.name = (n), .instance = 0, .keys = (k), .nkeys = NKEYS(k), .doc = (d)}
#define INSTANCE(n, arr, cnt, type, max, k, d)                               \
  {.name = (n), .instance = 1, .max_instances = (max),                      \
   .array_offset = CFG(arr), .count_offset = CFG(cnt),                      \
   .stride = sizeof(type), .name_offset = offsetof(type, name),             \
   .line_offset = offsetof(type, line), .keys = (k), .nkeys = NKEYS(k),     \
   .doc = (d)}

struct config_section config_sections[] = {
    PLAIN("run", run_keys, "What the run is called and what ends it. At least "
          "one of shortening, end_time and max_steps must be > 0."),
    PLAIN("domain", domain_keys, "The box every particle stays in."),
    PLAIN("particles", particles_keys, "The particle lattice."),
    PLAIN("kernel", kernel_keys, "The smoothing kernel."),
    PLAIN("sph", sph_keys, "SPH discretisation and stabilisation."),
    PLAIN("gravity", gravity_keys, "Gravity, rotated by the tilt."),
    PLAIN("time", time_keys, "Time stepping."),
    PLAIN("walls", walls_keys, "Settings shared by all walls."),
    PLAIN("parallel", parallel_keys, "Domain decomposition and threads. Results "
          "do not depend on these settings (bit for bit)."),
    PLAIN("geostatic", geostatic_keys, "The initial stress state under gravity, "
          "before the walls move: damped relaxation, K0, or the implicit elastic "
          "equilibrium (docs/geostatic.md)."),
    PLAIN("output", output_keys, "Snapshots and time series."),
    PLAIN("checkpoint", checkpoint_keys, "Complete state for exact continuation "
          "(`sandsph run SCENE --restart DIR_OR_FILE`), written atomically into "
          "<output>/checkpoints; SIGTERM, SIGINT and SIGUSR1 also write one and stop."),
    PLAIN("analysis", analysis_keys, "Choices for the analysis of the run "
          "(tools/analyze_run.py, sandsph analyze); the run itself ignores them."),
    {.name = "material", .instance = 1, .max_instances = SPH_MAX_MATERIALS,
     .array_offset = CFG(materials), .count_offset = CFG(nmaterials),
     .stride = sizeof(struct sph_material_config),
     .name_offset = offsetof(struct sph_material_config, name),
     .line_offset = offsetof(struct sph_material_config, line), .keys = material_keys,
     .nkeys = material_common_keys, /* + the models' own keys (config_register_models) */
     .doc = "One section per material, e.g. [material.sand]; regions name "
            "it. The defaults are the quartz sand of Table 1."},
    INSTANCE("region", regions, nregions, struct sph_region_config,
             SPH_MAX_REGIONS, region_keys,
             "Soil particles on the lattice inside a shape, e.g. [region.layer1]. "
             "At least one region is needed."),
    {.name = "wall", .instance = 1, .max_instances = SPH_MAX_WALLS,
     .array_offset = CFG(walls), .count_offset = CFG(nwalls),
     .stride = sizeof(struct sph_wall_config),
     .name_offset = offsetof(struct sph_wall_config, name),
     .line_offset = offsetof(struct sph_wall_config, line), .keys = wall_keys,
     .nkeys = wall_common_keys, /* + the shapes' keys, as they register */
     .doc = "Layers of boundary particles, e.g. [wall.base]. A wall with a "
            "non-zero velocity is mobile. The keys of each shape come from its plug-in "
            "(src/walls/shape_<name>.c)."},
    {.name = "process", .instance = 1, .max_instances = SPH_MAX_PROCESSES,
     .array_offset = CFG(processes), .count_offset = CFG(nprocesses),
     .stride = sizeof(struct sph_process_config),
     .name_offset = offsetof(struct sph_process_config, name),
     .line_offset = offsetof(struct sph_process_config, line), .keys = process_keys,
     .nkeys = process_common_keys, /* + the kinds' keys, as they register */
     .doc = "A timed process of the push stage that adds or removes particles between steps, "
            "e.g. [process.sediment] (docs/scenes.md, processes). Its schedule and the particle "
            "ids it gave are checkpointed; series.csv gets the mass ledger (docs/output.md). "
            "The keys of each kind come from its plug-in (src/process/process_<kind>.c)."},
};
const int config_nsections = NKEYS(config_sections);

_Static_assert(NKEYS(config_sections) <= SPH_CONFIG_MAX_SECTIONS,
               "raise SPH_CONFIG_MAX_SECTIONS");
_Static_assert(NKEYS(run_keys) <= SPH_CONFIG_MAX_SECTION_KEYS &&
                   NKEYS(domain_keys) <= SPH_CONFIG_MAX_SECTION_KEYS &&
                   NKEYS(sph_keys) <= SPH_CONFIG_MAX_SECTION_KEYS &&
                   NKEYS(geostatic_keys) <= SPH_CONFIG_MAX_SECTION_KEYS &&
                   NKEYS(output_keys) <= SPH_CONFIG_MAX_SECTION_KEYS &&
                   material_common_keys <= SPH_CONFIG_MAX_SECTION_KEYS &&
                   NKEYS(region_keys) <= SPH_CONFIG_MAX_SECTION_KEYS &&
                   wall_common_keys <= SPH_CONFIG_MAX_SECTION_KEYS &&
                   process_common_keys <= SPH_CONFIG_MAX_SECTION_KEYS,
               "raise SPH_CONFIG_MAX_SECTION_KEYS");

/* Named materials: their values replace the defaults for that section name. */
static const char *const quartz_sand_values[][2] = {{NULL, NULL}};
static const char *const microbeads_values[][2] = {{"friction", "21"},
                                                   {NULL, NULL}};

const struct config_preset config_presets[] = {
    {"material", "quartz_sand", "Table 1 quartz sand (the defaults)",
     quartz_sand_values},
    {"material", "microbeads", "glass microbeads", microbeads_values},
};
const int config_npresets = NKEYS(config_presets);

/* ---- plug-ins (config.h) ---------------------------------------------------- */

static const struct config_plugin *plugins[SPH_CONFIG_MAX_PLUGINS];
static int nplugins;

/* The sections that take plug-ins: the enum key choosing one, the
 * section's mutable key table, its common keys, the enum's names, and
 * whether a plug-in key may have a default (not where the plug-ins share
 * one parameter block: the wall shapes' geom). */
static const struct plugin_host {
  const char *section, *selector;
  struct config_key *keys;
  int ncommon;
  struct config_enum_name *names;
  int defaults;
} plugin_hosts[] = {
    {"wall", "shape", wall_keys, wall_common_keys, wall_shape_names, 0},
    {"process", "kind", process_keys, process_common_keys, process_kind_names, 1},
};

int config_register_plugin(const struct config_plugin *p) {
  const struct plugin_host *host = NULL;
  for (int h = 0; h < NKEYS(plugin_hosts); h++)
    if (!strcmp(p->section, plugin_hosts[h].section) &&
        !strcmp(p->selector, plugin_hosts[h].selector))
      host = &plugin_hosts[h];
  if (!host)
    sph_error("plug-in %s: only [wall] shape and [process] kind plug-ins are supported", p->name);
  int id = 0; /* the id among its section's plug-ins */
  for (int i = 0; i < nplugins; i++)
    if (!strcmp(plugins[i]->section, p->section)) {
      if (plugins[i] == p) return id;
      id++;
    }
  struct config_section *sec = NULL;
  for (int i = 0; i < config_nsections; i++)
    if (!strcmp(config_sections[i].name, p->section)) sec = &config_sections[i];
  if (!sec || sec->keys != host->keys || !host->keys[host->ncommon - 1].name)
    sph_error("plug-in %s: the [%s] section is not laid out for plug-ins", p->name, p->section);
  if (nplugins == SPH_CONFIG_MAX_PLUGINS || id == SPH_CONFIG_MAX_PLUGINS ||
      sec->nkeys + p->nkeys > SPH_CONFIG_MAX_SECTION_KEYS)
    sph_error("plug-in %s: raise SPH_CONFIG_MAX_PLUGINS or SPH_CONFIG_MAX_SECTION_KEYS", p->name);
  for (int k = 0; k < p->nkeys; k++) {
    for (int j = 0; j < sec->nkeys; j++)
      if (!strcmp(sec->keys[j].name, p->keys[k].name))
        sph_error("plug-in %s: key %s is already a key of [%s]", p->name, p->keys[k].name,
                  p->section);
    if (p->keys[k].def && !host->defaults)
      sph_error("plug-in %s: key %s has a default (the shapes share one parameter block)",
                p->name, p->keys[k].name);
  }
  for (int i = 0; host->names[i].name; i++)
    if (!strcmp(host->names[i].name, p->name))
      sph_error("plug-in %s: the name is taken", p->name);
  host->names[id] = (struct config_enum_name){p->name, id};
  host->names[id + 1] = (struct config_enum_name){NULL, 0};
  for (int k = 0; k < p->nkeys; k++) {
    struct config_key key = p->keys[k];
    key.when_key = p->selector;
    key.when_value = p->name;
    host->keys[sec->nkeys++] = key;
  }
  plugins[nplugins++] = p;
  return id;
}

const struct config_plugin *config_plugin_of(const char *section, int id) {
  for (int i = 0, n = 0; i < nplugins; i++)
    if (!strcmp(plugins[i]->section, section) && n++ == id) return plugins[i];
  return NULL;
}

/* Each constitutive model's own keys, into the [material] section:
 * required when `model = <name>`, refused otherwise; their values are
 * stored in struct sph_material_config.model_par (the model's layout). */
void config_register_models(void) {
  static int done;
  if (done) return;
  done = 1;
  struct config_section *sec = &config_sections[cfg_section_index("material")];
  if (sec->keys != material_keys || !material_keys[material_common_keys - 1].name ||
      material_keys[material_common_keys].name)
    sph_error("schema: [material] is not laid out for the models' keys");
  for (int m = 0; m < constitutive_nmodels; m++) {
    const struct constitutive_model *mod = constitutive_model(m);
    for (int k = 0; k < mod->nkeys; k++) {
      struct config_key key = mod->keys[k];
      for (int j = 0; j < sec->nkeys; j++)
        if (!strcmp(sec->keys[j].name, key.name))
          sph_error("model %s: key %s is already a key of [material]", mod->name, key.name);
      if (sec->nkeys == SPH_CONFIG_MAX_SECTION_KEYS || key.def ||
          key.type != config_type_double ||
          key.offset + sizeof(double) > sizeof((struct sph_material_config *)0)->model_par)
        sph_error("model %s: key %s: too many keys, a default, not a number, or past "
                  "CONSTITUTIVE_KEYS_MAX", mod->name, key.name);
      key.offset += offsetof(struct sph_material_config, model_par);
      key.when_key = "model";
      key.when_value = mod->name;
      material_keys[sec->nkeys++] = key;
    }
  }
}
