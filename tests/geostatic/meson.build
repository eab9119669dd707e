# [geostatic] method = damped | k0 | implicit (docs/geostatic.md): the
# implicit elastic state of a flat layer on 1 and 2 ranks, how quietly the
# stable wedge starts pushing (implicit against k0), and the config checks.
geostatic_env = test_env
test('geostatic-config', python3,
     args: [files('check_config.py'), sandsph_exe, hypre_dep.found() ? 'true' : 'false'],
     env: geostatic_env, suite: 'geostatic', timeout: 60)
foreach t : [
    ['implicit-layer', 'check_implicit_layer.py'],
    ['wedge-start', 'check_wedge_start.py'],
  ]
  if hypre_dep.found()
    test('geostatic-' + t[0], python3, args: [files(t[1]), sandsph_exe],
         env: geostatic_env, suite: 'geostatic', timeout: 120, is_parallel: false)
  else  # listed as SKIP (exit 77) with the reason, not left out silently
    test('geostatic-' + t[0], python3, args: ['-c', 'print("SKIP: sandsph is built without hypre ' +
         '(libhypre-dev, scripts/install-deps; -Dhypre=enabled makes it required)"); raise SystemExit(77)'],
         suite: 'geostatic')
  endif
endforeach
# method = k0: the K0 formula, elastic and Jaky, 1 and 2 ranks, after the settle
test('geostatic-k0-stress', python3, args: [files('check_k0_stress.py'), sandsph_exe],
     env: geostatic_env, suite: 'geostatic', timeout: 120, is_parallel: false)
test('geostatic-unconverged', python3, args: [files('check_unconverged.py'), sandsph_exe],
     env: geostatic_env, suite: 'geostatic', timeout: 240, is_parallel: false)
# the settle of k0 / implicit obeys signals and the checkpoint cadence, and
# a restart inside it continues it (control/stage.c)
test('geostatic-settle-stop', python3, args: [files('check_settle_stop.py'), sandsph_exe],
     env: geostatic_env, suite: 'geostatic', timeout: 180, is_parallel: false)
