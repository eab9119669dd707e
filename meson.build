project('sandsph', 'c',
  version: '0.1.0',
  license: 'GPL-3.0-or-later',
  meson_version: '>= 0.63',
  default_options: ['buildtype=release', 'c_std=c11', 'warning_level=2',
                    'b_ndebug=if-release'])

cc = meson.get_compiler('c')

# ---- dependencies: all found here, in one place -------------------------
# -Dsmpi=true: SimGrid's SMPI instead of Open MPI, with the flags smpicc
# adds (Meson cannot identify smpicc itself: its --version prints SimGrid's);
# the program is a shared object that smpirun loads (benchmarks/scaling_sim).
# The parallel HDF5 and hypre of Debian link Open MPI, so neither is used and
# only the modules below io are built (src/meson.build).
smpi = get_option('smpi')
if smpi
  simgrid_dep = dependency('simgrid')
  smpi_inc = simgrid_dep.get_variable(pkgconfig: 'includedir') / 'smpi'
  mpi_dep = declare_dependency(dependencies: simgrid_dep,
    compile_args: ['-I' + smpi_inc, '-include', smpi_inc / 'smpi_helpers.h', '-fPIC'])
else
  mpi_dep = dependency('mpi', language: 'c')
endif
omp_dep = dependency('openmp')
inih_dep = dependency('inih')
m_dep = cc.find_library('m')
hdf5_dep = smpi ? dependency('', required: false) : dependency('hdf5', language: 'c')
if not smpi and cc.get_define('H5_HAVE_PARALLEL', prefix: '#include <H5pubconf.h>',
                 dependencies: [hdf5_dep, mpi_dep]) == ''
  error('HDF5 was found but it is the serial build: sandsph needs parallel HDF5 ' +
        '(Debian: apt-get install libhdf5-openmpi-dev)')
endif

# hypre ships no pkg-config file on Debian: find the library and headers.
hypre_dep = dependency('HYPRE', required: false)
if smpi
  hypre_dep = dependency('', required: false)
elif not hypre_dep.found()
  hypre_lib = cc.find_library('HYPRE', required: get_option('hypre'))
  if hypre_lib.found()
    hypre_inc = include_directories('/usr/include/hypre', is_system: true)
    hypre_dep = declare_dependency(dependencies: hypre_lib,
                                   include_directories: hypre_inc)
  endif
endif

add_project_arguments('-D_POSIX_C_SOURCE=200809L', '-D_DEFAULT_SOURCE',
                      language: 'c')
# Results must not depend on the build: no a*b+c fused into one rounding
# (the default of -std=c11 already; stated for any -march or vector code).
add_project_arguments(cc.get_supported_arguments(['-ffp-contract=off']), language: 'c')
# -Dsimd=portable: the lane loops (core/lanes.h) only in their portable
# variant, which the tests then compare with the scalar reference.
if get_option('simd') == 'portable'
  add_project_arguments('-DSPH_SIMD_PORTABLE=1', language: 'c')
endif
if get_option('buildtype') == 'release'
  add_project_arguments(cc.get_supported_arguments(['-fno-math-errno']),
                        language: 'c')
endif

conf = configuration_data()
conf.set_quoted('SANDSPH_VERSION', meson.project_version())
conf.set('SANDSPH_HAVE_HYPRE', hypre_dep.found() ? 1 : 0)
# sandsph run / analyze print the result summary with tools/summary.py and
# the sandsph Python package, installed into <datadir>/sandsph/{tools,python}
# (tools/_find_package.py finds python/ beside tools/). The binary looks
# there relative to itself, so an installed tree can move; only a binary
# that runs from this build directory falls back to the source tree.
sandsph_share = get_option('datadir') / 'sandsph'
install_data('tools/summary.py', 'tools/_find_package.py', install_dir: sandsph_share / 'tools')
install_subdir('python/sandsph', install_dir: sandsph_share / 'python',
               exclude_directories: ['__pycache__'])
if get_option('bindir') == 'bin' and not get_option('datadir').startswith('/')
  conf.set_quoted('SANDSPH_SHARE_FROM_BIN', '..' / sandsph_share)
else
  conf.set_quoted('SANDSPH_SHARE_FROM_BIN', get_option('prefix') / sandsph_share)
endif
conf.set_quoted('SANDSPH_TOOLS_DIR', meson.project_source_root() / 'tools')
conf.set_quoted('SANDSPH_BUILD_BIN_DIR', meson.project_build_root() / 'src')
vcs = vcs_tag(input: 'src/version.h.in', output: 'version.h',
              command: ['git', 'describe', '--always', '--dirty', '--tags'],
              fallback: meson.project_version())
configure_file(output: 'sandsph_config.h', configuration: conf)

inc = include_directories('include', '.')
deps = [mpi_dep, omp_dep, inih_dep, m_dep] + (smpi ? [] : [hdf5_dep])
if hypre_dep.found()
  deps += hypre_dep
endif

python3_build = find_program('python3')  # build-time scripts (stdlib only)
subdir('src')
if not smpi
  subdir('tests')
endif
subdir('benchmarks')
