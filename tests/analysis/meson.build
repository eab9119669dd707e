# The analysis package (python/sandsph: wedges, thrusts, effective indenter,
# critical taper, analyze_run, plots) and its tools on synthetic data, and every config/ scene runs a few
# steps. Suite 'analysis'; each test prints 'N passed, N failed'.
analysis_env = test_env
foreach t : [
    ['critical-taper', 'test_critical_taper.py', [], 30],
    ['slope', 'test_slope.py', [], 60],
    ['geometry', 'test_geometry.py', [], 60],
    ['thrusts', 'test_thrusts.py', [], 60],
    ['effective-indenter', 'test_effective_indenter.py', [], 60],
    ['tools', 'test_tools.py', [], 60],
    ['summary', 'test_summary.py', [], 60],
    ['extension', 'test_extension.py', [], 60],
    ['scenes', 'test_scenes.py', [sandsph_exe, meson.project_source_root() / 'config'], 180],
  ]
  test('analysis-' + t[0], python3, args: [files(t[1])] + t[2], env: analysis_env,
       suite: 'analysis', timeout: t[3], is_parallel: t[0] != 'scenes')
endforeach
# issue 27: the extension scenes on 2 ranks report normal faults
test('analysis-extension-scenes', python3,
     args: [files('check_extension_scenes.py'), sandsph_exe, meson.project_source_root() / 'config'],
     env: analysis_env, suite: 'analysis', timeout: 180, is_parallel: false)
# the installed binary finds the installed summary, not the source tree
test('analysis-installed-summary', python3,
     args: [files('check_installed_summary.py'), meson.project_build_root(), sandsph_exe],
     env: analysis_env, suite: 'analysis', timeout: 120, is_parallel: false)
# issue 29: the thrust band-width measure of benchmarks/accuracy/band_width.py
# on synthetic Gaussian bands of known FWHM (the runs are not needed)
test('analysis-band-width', python3,
     args: [files('../../benchmarks/accuracy/band_width.py'), '--selftest'],
     env: analysis_env, suite: 'analysis', timeout: 60)
