# benchmarks
if not smpi
  subdir('geostatic') # geostatic methods: damped vs implicit vs k0
endif
subdir('scaling_sim') # step_bench: real MPI here, SimGrid SMPI with -Dsmpi=true
