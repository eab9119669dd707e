# The file list reads like the architecture (docs/architecture.md).
sandsph_sources = files(
  'error.c',            # loud failure, checked allocation
  'config.c',           # INI parsing through inih, overrides, validation
  'config_schema.c',    # every key: type, unit, default, range, doc
  'kernel.c',           # smoothing kernels
  'particles.c',        # structure-of-arrays particle storage
  'grid.c',             # cell grid, sorting by (cell, gid)
  'scene.c',            # particles from regions and walls
  'constitutive/drucker_prager.c', # elasto-plastic stress update
  'critical_taper.c',   # Dahlen (1984) exact solution
  'walls.c',            # wall motion and Adami stress extrapolation
  'sph_rates.c',        # velocity gradient, continuity, momentum
  'integrate.c',        # symplectic Euler step and constitutive update
  'timestep.c',         # CFL time step
  'geostatic.c',        # damped relaxation under gravity
  'geostatic_k0.c',     # geostatic method dispatch, K0 state, projection, settle
  'geostatic_implicit.c', # implicit SPH elastic equilibrium with hypre
  'diagnostics.c',      # global measures, deterministic reductions
  'decomposition.c',    # cell columns owned by ranks
  'halo.c',             # ghost exchange and migration
  'output_hdf5.c',      # snapshots
  'output_xdmf.c',      # ParaView index of snapshots
  'output_series.c',    # CSV time series
  'checkpoint.c',       # complete state: write, find, read, config diff
  'simulation.c',       # the run: stages, time loop, output cadence
  'progress.c',         # progress lines and ETA
)
sandsph_lib = static_library('sandsph', sandsph_sources, vcs,
  include_directories: inc, dependencies: deps)
sandsph_dep = declare_dependency(link_with: sandsph_lib,
  include_directories: inc, dependencies: deps)
sandsph_exe = executable('sandsph', 'main.c', vcs, dependencies: sandsph_dep,
  install: true)
