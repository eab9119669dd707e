# Geostatic methods (docs/geostatic.md): wall time to the residual the damped
# relaxation reaches, damped vs implicit vs k0, 1 and 2 ranks. Run with
#   meson test -C BUILDDIR --benchmark --suite geostatic -v
if hypre_dep.found()
  bench_geo = files('bench_geostatic.py')
  benchmark('geostatic-shortening', python3,
            args: [bench_geo, sandsph_exe, '--spacings', '0.0025,0.00125,0.000625'],
            env: test_env, suite: 'geostatic', timeout: 3600)
  benchmark('geostatic-shortening-elastic', python3,
            args: [bench_geo, sandsph_exe, '--scene', files('shortening_elastic.ini'),
                   '--spacings', '0.0025,0.00125,0.000625'],
            env: test_env, suite: 'geostatic', timeout: 3600)
endif
