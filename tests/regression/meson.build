# Regression: the push stage of three paper scenes on two layouts (bits
# identical, slopes and thrusts in bands), and two builds compared bit for
# bit (SKIP unless SANDSPH_REF_EXE names the reference sandsph).
test('regression-push-stage', python3, args: [files('check_push_stage.py'), sandsph_exe],
     env: test_env, suite: 'regression', timeout: 600, is_parallel: false)
test('regression-compare-builds', python3,
     args: [files('compare_builds.py'), sandsph_exe, '--quick'],
     env: test_env, suite: 'regression', timeout: 300, is_parallel: false)
