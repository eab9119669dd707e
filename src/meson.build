# The modules of sandsph, bottom to top (docs/architecture.md). Each is a
# static library that names the modules it may use; a module's sources and
# headers may include only its own headers and those of the modules it
# names. check_modules.py, run by every build (the 'module-layering'
# target), fails the build on an #include of an undeclared module or on a
# cycle, naming the file and line.
module_order = ['core', 'kernel', 'constitutive', 'analytic', 'config', 'state', 'walls',
                'sph', 'time', 'parallel', 'process', 'scene', 'io', 'control', 'geostatic', 'run',
                'app']
module_uses = {
  'core': [],
  'kernel': ['core'],
  'constitutive': ['core'],
  'analytic': [],
  'config': ['core', 'kernel', 'constitutive'],
  'state': ['core', 'kernel', 'constitutive', 'config'],
  'walls': ['core', 'kernel', 'state'],
  'sph': ['core', 'kernel', 'state'],
  'time': ['core', 'constitutive', 'config', 'state', 'sph'],
  'parallel': ['core', 'state', 'walls', 'sph', 'time'],
  'process': ['core', 'config', 'state', 'parallel'],
  'scene': ['core', 'config', 'state', 'walls', 'time', 'parallel', 'process'],
  'io': ['core', 'config', 'state', 'parallel'],
  'control': ['core', 'state', 'parallel', 'io'],
  'geostatic': ['core', 'state', 'walls', 'sph', 'parallel', 'io', 'control'],
  'run': ['core', 'state', 'walls', 'time', 'parallel', 'process', 'scene', 'io', 'control',
          'geostatic'],
  'app': ['core', 'config', 'io', 'control', 'run'],
}
module_sources = {
  'core': files('core/error.c', 'core/particles.c', 'core/grid.c', 'core/nlist.c', 'core/progress.c',
                    'core/simd.c', 'core/polygon.c'),
  'kernel': files('kernel/kernel.c'),
  'constitutive': files('constitutive/registry.c', 'constitutive/drucker_prager.c',
                        'constitutive/drucker_prager_avx2.c', 'constitutive/drucker_prager_avx512.c',
                        'constitutive/elastic.c', 'constitutive/drucker_prager_softening.c'),
  'analytic': files('analytic/critical_taper.c'),
  'config': files('config/schema.c', 'config/access.c', 'config/values.c', 'config/messages.c',
                  'config/load.c', 'config/validate.c', 'config/write.c',
                    'config/quasi_static.c'),
  'state': files('state/gravity.c'),
  'walls': files('walls/setup.c', 'walls/motion.c', 'walls/extrapolate.c',
                 'walls/extrapolate_avx2.c', 'walls/extrapolate_avx512.c', 'walls/shapes.c',
                 'walls/shape_box.c', 'walls/shape_segment.c', 'walls/shape_polygon.c', 'walls/conditions.c',
                 'walls/shape_circle.c',
                 'walls/condition_noslip.c', 'walls/condition_freeslip.c',
                 'walls/condition_coulomb.c'),
  'sph': files('sph/rates.c', 'sph/rates_portable.c', 'sph/rates_avx2.c', 'sph/rates_avx512.c',
               'sph/artificial_stress.c'),
  'time': files('time/integrator.c', 'time/symplectic_euler.c', 'time/symplectic_euler_avx2.c',
                'time/symplectic_euler_avx512.c', 'time/timestep.c'),
  'parallel': files('parallel/decomposition.c', 'parallel/halo.c', 'parallel/stage_step.c', 'parallel/diagnostics.c',
                    'parallel/wall_forces.c', 'parallel/step.c'),
  'process': files('process/processes.c', 'process/process_sedimentation.c',
                   'process/process_erosion.c', 'process/process_remove_wall.c'),
  'scene': files('scene/scene.c', 'scene/setup.c', 'scene/jitter.c'),
  'io': files('io/h5.c', 'io/rundir.c', 'io/snapshot.c', 'io/stress_invariants.c', 'io/resume.c',
              'io/xdmf.c', 'io/series.c', 'io/checkpoint.c',
              'io/timings.c'),
  'control': files('control/control.c', 'control/stage.c'),
  'geostatic': files('geostatic/dispatch.c', 'geostatic/damped.c', 'geostatic/k0.c',
                     'geostatic/common.c') +
               (hypre_dep.found() ? files('geostatic/implicit/rows.c', 'geostatic/implicit/operator.c',
                                           'geostatic/implicit/solver.c',
                                           'geostatic/implicit/stage.c') : []),
  'run': files('run/setup.c', 'run/push.c'),
}
# external libraries per module
module_external = {
  'core': [mpi_dep, m_dep, omp_dep], 'kernel': [m_dep], 'constitutive': [m_dep], 'analytic': [m_dep],
  'config': [inih_dep, m_dep], 'state': [mpi_dep], 'walls': [omp_dep], 'sph': [omp_dep],
  'time': [omp_dep], 'parallel': [mpi_dep, omp_dep], 'process': [m_dep], 'scene': [], 'io': [hdf5_dep, omp_dep],
  'control': [], 'geostatic': hypre_dep.found() ? [hypre_dep] : [], 'run': [], 'app': [omp_dep],
}

# the SMPI build (-Dsmpi=true): the modules below io only
smpi_modules = ['core', 'kernel', 'constitutive', 'config', 'state', 'walls', 'sph', 'time',
                'parallel', 'process', 'scene']
module_dep = {}
foreach m : module_order
  if m == 'app' or (smpi and m not in smpi_modules)
    continue
  endif
  uses = []
  foreach u : module_uses[m]
    uses += module_dep[u]
  endforeach
  lib = static_library('sandsph_' + m, module_sources[m], vcs,
    include_directories: inc, dependencies: uses + module_external[m])
  module_dep += {m: declare_dependency(link_with: lib, include_directories: inc,
                                       dependencies: uses + module_external[m])}
endforeach

if not smpi
# every module, for the tests and tools that link the whole library
sandsph_dep = declare_dependency(dependencies: [module_dep['run'], module_dep['analytic']])

app_uses = []
foreach u : module_uses['app']
  app_uses += module_dep[u]
endforeach
sandsph_exe = executable('sandsph', 'app/main.c', vcs,
  dependencies: app_uses + module_external['app'], install: true)
endif

layering_args = []
foreach m : module_order
  layering_args += m + '=' + ','.join(module_uses[m])
endforeach
module_layering = custom_target('module-layering',
  output: 'module-layering.stamp',
  command: [python3_build, files('check_modules.py'), '--root', meson.project_source_root(),
            '--stamp', '@OUTPUT@'] + layering_args,
  depend_files: files(run_command(python3_build, files('check_modules.py'), '--list-files',
                                  '--root', meson.project_source_root(), check: true)
                      .stdout().strip().split('\n')),
  build_by_default: true)
