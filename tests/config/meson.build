# tests/config: the config module on valid input (defaults, presets,
# overrides, round trip), the table of rejected inputs, and docs/config.md
# in sync with the schema.
config_check = executable('config_check', 'config_check.c',
  dependencies: sandsph_dep)
config_reference = executable('config_reference', 'config_reference.c',
  dependencies: sandsph_dep)
config_unit = executable('config_unit', 'config_unit.c',
  dependencies: sandsph_dep)

config_good = files('good/minimal.ini', 'good/full.ini')

test('config-good-minimal', config_check, args: [config_good[0]],
  env: test_env, suite: 'config')
test('config-good-full', config_check, args: [config_good[1]],
  env: test_env, suite: 'config')
test('config-unit', config_unit, args: config_good,
  env: test_env, suite: 'config')

# Every class of bad input must be rejected with exit code 2 and a
# FILE:LINE message. The same runner drives the program once it exists:
#   run_bad_inputs.py --driver build/src/sandsph --driver-arg run
test('config-bad-inputs', python3,
  args: [files('run_bad_inputs.py'), '--driver', config_check,
         '--table', files('bad_inputs.tsv')],
  env: test_env, suite: 'config', timeout: 120)

# docs/config.md is generated from the schema; this fails when it is stale.
# Regenerate: ninja -C BUILDDIR update-config-reference
#         or: tests/config/update_reference.sh BUILDDIR
config_reference_md = meson.project_source_root() / 'docs' / 'config.md'
test('config-reference', python3,
  args: [files('check_reference.py'), config_reference, config_reference_md],
  env: test_env, suite: 'config')
run_target('update-config-reference',
  command: [config_reference, config_reference_md])

# The same table through the real program (`sandsph check`: parse, build
# the scene, write nothing), so
# geometry errors found while building particles are covered too.
test('config-bad-inputs-sandsph', python3,
  args: [files('run_bad_inputs.py'), '--driver', sandsph_exe, '--driver-arg', 'check',
         '--table', files('bad_inputs.tsv')],
  env: test_env, suite: 'config', timeout: 300)
test('config-bad-scenes', python3,
  args: [files('run_bad_inputs.py'), '--driver', sandsph_exe, '--driver-arg', 'check',
         '--table', files('bad_scenes.tsv')],
  env: test_env, suite: 'config', timeout: 120)

# config/*.ini are written by the scene generator (tools/make_scenes.py,
# python/sandsph/scenes.py); this fails when a file and the generator
# disagree. Regenerate: tools/make_scenes.py
test('config-scene-files', python3,
  args: [files('check_scene_files.py'), meson.project_source_root() / 'config'],
  env: test_env, suite: 'config', timeout: 60)

# docs/building_scenes.md: its scene files exist, are generated, pass
# `sandsph check` and run 20 steps; every key it names is in docs/config.md.
test('config-scene-examples', python3,
  args: [files('check_scene_examples.py'), sandsph_exe],
  env: test_env, suite: 'config', timeout: 120)
