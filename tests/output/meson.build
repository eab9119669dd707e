# tests/output: HDF5/XDMF/CSV read-back (C, 1 and 2 ranks), the same files
# read with h5py, and the plotting tool run on them.
roundtrip_exe = executable('test_output_roundtrip', 'test_output_roundtrip.c', vcs,
  dependencies: sandsph_dep)

test('output-roundtrip', python3,
  args: [isolated, mpiexec.full_path()] + mpi_args + ['-n', '1', roundtrip_exe, meson.current_build_dir() / 'roundtrip-1'],
  env: test_env, is_parallel: false, suite: 'output', timeout: 60)
test('output-roundtrip-2ranks', python3,
  args: [isolated, mpiexec.full_path()] + mpi_args + ['-n', '2', roundtrip_exe, meson.current_build_dir() / 'roundtrip-2'],
  env: test_env, is_parallel: false, suite: 'output', timeout: 60)

# The Python checks run the C writer themselves (into their own directory),
# so they never read files another test is writing.
tools_dir = meson.project_source_root() / 'tools'
test('output-h5py', python3,
  args: [files('check_h5py.py'), meson.current_build_dir() / 'h5py-2',
         '--', mpiexec.full_path()] + mpi_args +
        ['-n', '2', roundtrip_exe.full_path(), meson.current_build_dir() / 'h5py-2'],
  depends: roundtrip_exe,
  env: test_env, is_parallel: false, suite: 'output', timeout: 120)
test('output-plot', python3,
  args: [files('check_plot.py'), tools_dir, meson.current_build_dir() / 'plot-1',
         '--', mpiexec.full_path()] + mpi_args +
        ['-n', '1', roundtrip_exe.full_path(), meson.current_build_dir() / 'plot-1'],
  depends: roundtrip_exe,
  env: test_env, is_parallel: false, suite: 'output', timeout: 180)

# tools/make_movie.py on a small real run (5 snapshots): MP4 and GIF.
# Without ffmpeg the GIF checks still run, then exit 77 (SKIP) with why.
test('output-movie', python3,
  args: [files('check_movie.py'), sandsph_exe, meson.project_source_root() / 'config', tools_dir,
         meson.current_build_dir() / 'movie'],
  env: test_env, is_parallel: false, suite: 'output', timeout: 180)

# [output] compress (gzip level, same bits, smaller files) and [checkpoint]
# keep rotation and every_wall cadence, each on the flat elastic layer.
foreach t : [['compress', 'check_compress.py'], ['checkpoint-options', 'check_checkpoint_options.py']]
  test('output-' + t[0], python3, args: [files(t[1]), sandsph_exe],
       env: test_env, is_parallel: false, suite: 'output', timeout: 120)
endforeach

# tools/paraview_state.py under pvpython and Xvfb (skipped without them).
test('output-paraview', python3,
  args: [files('check_paraview.py'), sandsph_exe, meson.project_source_root() / 'config', tools_dir,
         meson.current_build_dir() / 'paraview'],
  env: test_env, is_parallel: false, suite: 'output', timeout: 300)

# The step's task graph from its trace: each task once, none before its
# dependencies, the halos; per-thread phase times in timings.json.
test('output-task-trace', python3,
  args: [files('check_task_trace.py'), sandsph_exe, meson.project_source_root() / 'config', tools_dir],
  env: test_env, is_parallel: false, suite: 'output', timeout: 120)
