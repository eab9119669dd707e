# Physics scenes checked against analytic or published numbers.
physics_env = test_env
foreach t : [
    ['elastic-layer', 'check_elastic_layer.py', []],
    ['heap', 'check_heap.py', []],
    ['stable-wedge', 'check_stable_wedge.py', []],
    ['tilting-table', 'check_tilting_table.py', []],
    ['tilting-table-cohesion', 'check_tilting_table_cohesion.py', []],
    ['dilatancy', 'check_dilatancy.py', []],
    ['coulomb-base', 'check_coulomb_base.py', []],
    ['quasi-static', 'check_quasi_static.py', []],
    ['quasi-static-auto', 'check_quasi_static_auto.py', []],
    ['dp-match', 'check_dp_match.py', []],
    ['stability-boundary', 'check_stability_boundary.py', []],
    ['determinism', 'check_determinism.py', []],
    ['lattice-faces', 'check_lattice_faces.py', []],
    ['softening', 'check_softening.py', []],
    ['circle-wall', 'check_circle_wall.py', []],
    ['rotating-wall', 'check_rotating_wall.py', []],
    ['wall-stop', 'check_wall_stop.py', []],
    ['processes', 'check_processes.py', []],
    ['jitter', 'check_jitter.py', []],
  ]
  test('physics-' + t[0], python3,
       args: [files(t[1]), sandsph_exe] + t[2],
       env: physics_env, suite: 'physics', timeout: 300, is_parallel: false)
endforeach
