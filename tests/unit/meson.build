# tests/unit: the pure numerical modules, each checked against closed forms
# and published numbers; every test prints what it checked and exits
# non-zero on failure.
foreach t : ['kernel', 'drucker_prager', 'constitutive', 'softening', 'critical_taper', 'integrator', 'rates', 'walls', 'material_point',
           'wall_forces', 'corrected_scheme', 'grid3d']
  exe = executable('test_' + t, 'test_' + t + '.c', dependencies: sandsph_dep)
  test('unit-' + t.replace('_', '-'), exe, suite: 'unit', env: test_env)
endforeach
