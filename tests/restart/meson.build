# Checkpoints, restart on another rank count, signals, blow-ups, disk full.
test('restart', python3, args: [files('check_restart.py'), sandsph_exe],
     env: test_env, suite: 'restart', timeout: 400, is_parallel: false)
