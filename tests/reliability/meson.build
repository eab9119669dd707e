# Issue 12: reliability under faults, signals and bad input. Every test here
# reproduced a defect of issue 12 when it was written (each script's
# docstring says which checks failed before the fix). Part of the default
# run; alone:
#     meson test -C build --suite reliability
# check_disk_full.py mounts a tmpfs (root); check_shm.py passes since
# 2374ed7 (tests/isolated.py). SANDSPH_SEED changes the seeded draws of
# check_mutations.py and check_kill_restart.py; SANDSPH_KEEP=1 keeps the
# run directories.
foreach t : [
    # name                  script                         timeout  alone  defect
    # (alone: timing-sensitive kills and signals, or a tmpfs mount)
    ['hangs',               'check_hangs.py',              240,  false],  # 1
    ['restart-edges',       'check_restart_edges.py',      180,  false],  # 2 3 4 8 10
    ['kill-restart',        'check_kill_restart.py',       400,  true],   # 2 3 4 (kills at random moments)
    ['signals',             'check_signals.py',            500,  true],   # 5 (and 4)
    ['disk-full',           'check_disk_full.py',          300,  true],   # 6 (and 4)
    ['corrupt-checkpoint',  'check_corrupt_checkpoint.py', 180,  false],  # 7
    ['parallel-settings',   'check_parallel_settings.py',  300,  false],  # 9
    ['input-limits',        'check_input_limits.py',       180,  false],  # 10
    ['mutations',           'check_mutations.py',          300,  false],  # 1 10 (seeded mutants)
    ['shm',                 'check_shm.py',                120,  false],  # 11 (regression)
    ['restart-mutants',     'check_restart_mutants.py',    180,  false],  # issue 24: the restart check fails mutants
  ]
  test('reliability-' + t[0], python3, args: [files(t[1]), sandsph_exe],
       env: test_env, suite: 'reliability', timeout: t[2], is_parallel: not t[3])
endforeach
