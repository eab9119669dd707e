# step_bench: the real step timed on a fresh scene, without I/O (README.md).
# Built against Open MPI here and against SimGrid SMPI with -Dsmpi=true.
step_bench = executable('step_bench', 'step_bench.c',
  dependencies: [module_dep['scene'], omp_dep], link_args: smpi ? ['-shared'] : [])
if not smpi
  test('scaling-sim-step-bench', python3,
       args: [files('check_step_bench.py'), step_bench,
              files('../strong_scaling/spoint_double.ini')],
       env: test_env, suite: 'benchmarks', timeout: 60)
endif
pingpong = executable('pingpong', 'pingpong.c', dependencies: mpi_dep,
  link_args: smpi ? ['-shared'] : [])
