# Tests: unit tests of the pure modules, config rejection table, output
# read-back, and physics scenes checked against analytic/published numbers.
# MPI tests run on 2 ranks; as root Open MPI needs the two ALLOW variables.
mpiexec = find_program('mpiexec', 'mpirun')
python3 = find_program('/usr/bin/python3', 'python3')  # Debian's, with numpy/h5py
test_env = environment()
test_env.set('OMPI_ALLOW_RUN_AS_ROOT', '1')
test_env.set('OMPI_ALLOW_RUN_AS_ROOT_CONFIRM', '1')
test_env.set('OMPI_MCA_rmaps_base_oversubscribe', '1')
test_env.set('OMP_NUM_THREADS', '1')
# Where an OpenCL ICD (pocl) is installed, hwloc's OpenCL plugin in mpiexec
# takes SIGUSR1 and mpiexec stops forwarding it (docs/cluster.md); the
# signal tests test sandsph, not that.
test_env.set('HWLOC_COMPONENTS', '-opencl')
test_env.set('OMP_WAIT_POLICY', 'passive')      # oversubscribed ranks must not spin
test_env.set('OMPI_MCA_mpi_yield_when_idle', '1')
test_env.set('PYTHONDONTWRITEBYTECODE', '1')
# tests/isolated.py: every MPI start gets a private Open MPI session
# directory (concurrent starts otherwise race for it and fail at random)
test_env.prepend('PYTHONPATH', meson.current_source_dir())
# the sandsph Python package (python/sandsph, docs/python.md), not installed
test_env.prepend('PYTHONPATH', meson.project_source_root() / 'python')
test_env.set('MPLBACKEND', 'Agg')                # figures without a display
isolated = files('isolated.py')
mpi_args = ['--oversubscribe', '--bind-to', 'none']

subdir('unit')      # kernel, Drucker-Prager, critical taper
subdir('config')    # bad-input table, config reference in sync with schema
subdir('output')    # HDF5/XDMF read-back
subdir('physics')   # scenes: elastic layer, heap, stable wedge, determinism
subdir('geostatic') # [geostatic] method: implicit layer, wedge start, config
subdir('restart')   # checkpoints, restart, signals, blow-ups, disk full
subdir('analysis')
subdir('launch')   # concurrent MPI starts never race
subdir('regression') # push stage on two layouts; two builds bit for bit
subdir('reliability') # issue 12: faults, signals, bad input (suite reliability, not run by default)
