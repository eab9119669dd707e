#!/usr/bin/env bash
# The quick-settings validation runs behind docs/results.md. Each run
# writes into runs/<name>; tools/analyze_run.py and tools/plot_studies.py
# then measure them. Run times are printed (2-core VM: see docs/results.md).
set -euo pipefail
cd "$(dirname "$0")/.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
exe=build/src/sandsph
run() { # name scene args...
  local name=$1 scene=$2; shift 2
  local t0=$(date +%s)
  $exe run "$scene" --output "runs/$name" --force --quiet "$@"
  echo "$name: $(( $(date +%s) - t0 )) s wall"
  /usr/bin/python3 tools/analyze_run.py "runs/$name" --quiet || true
}
what=${1:-all}
if [ "$what" = all ] || [ "$what" = stable_wedge ]; then
  for v in 0.02 0.01 0.005; do   # paper Fig. 4: rate dependence (quick: E = 0.5 MPa, 2.5 mm)
    run "stable_wedge_v$v" config/stable_wedge_quick.ini --set "wall.mobile.velocity=-$v 0" \
        --set output.snapshot_shortening=0.005
  done
fi
if [ "$what" = all ] || [ "$what" = shortening ]; then
  run shortening_quick config/shortening_quick.ini --set output.snapshot_shortening=0.005
fi
if [ "$what" = all ] || [ "$what" = spoint ]; then
  run spoint_quick config/spoint_quick.ini
fi
if [ "$what" = all ] || [ "$what" = calibration ]; then
  for phi in 20 30 40; do        # paper Fig. 1 (quick): infinite slope alpha = 30
    run "slope_a30_phi$phi" config/slope_quick.ini --set "material.quartz_sand.friction=$phi"
  done
fi
