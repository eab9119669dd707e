#!/usr/bin/env bash
# Issue 29 item 1: separate the smoothing length h from the spacing D on the
# beta = 0 all-sand taper (config/taper_sand_quick.ini: E = 0.2 MPa,
# V = 2 cm/s, the "quick E and V" of the convergence line), replicas by the
# lattice jitter ([particles] jitter = 0.05, jitter_seed = 1..3):
#   R: D = 1.25 mm, h/D = 1.3, 2.0, 2.6
#   H: h = 3.25 mm, D = 2.5, 1.25, 0.833 mm (h/D = 1.3, 2.6, 3.9)
# (R's 2.6 is H's 1.25 mm point: run once, series "R+H"). One replica of
# every point, coarsest first, before the second replica of any. Each run
# goes to runs/accuracy/h_sep/<name>, is measured by tools/analyze_run.py
# and appended to benchmarks/accuracy/results/h_separation.csv; a run done
# before is skipped. One rank, one thread, nice 19 (other work times
# benchmarks on the machine):
#   EXE=build/src/sandsph benchmarks/accuracy/h_separation.sh [SEEDS] [POINTS]
# SEEDS default "1 2 3"; POINTS a subset of the names below (default all).
# Then: benchmarks/accuracy/h_separation.py (table and fit).
set -euo pipefail
cd "$(dirname "$0")/../.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
export OMP_WAIT_POLICY=passive
exe=${EXE:-build/src/sandsph}
out=runs/accuracy/h_sep
csv=benchmarks/accuracy/results/h_separation.csv
seeds=${1:-1 2 3}
# name:series:spacing:h_over_spacing, coarsest (and cheapest) first
all="H2.5:H:0.0025:1.3 R1.3:R:0.00125:1.3 R2.0:R:0.00125:2.0 R2.6:R+H:0.00125:2.6
H0.833:H:0.000833333333333:3.9"
points=${2:-$(for p in $all; do echo -n "${p%%:*} "; done)}
mkdir -p "$out"
for seed in $seeds; do
  for p in $all; do
    IFS=: read -r name series dx hr <<< "$p"
    [[ " $points " == *" $name "* ]] || continue
    run=$out/${name}_s$seed
    if [ -f "$run/timings.json" ]; then echo "$run: done before, skipped"; continue; fi
    t0=$(date +%s) rc=0
    nice -n 19 "$exe" run config/taper_sand_quick.ini --output "$run" --force --quiet \
      --set particles.spacing=$dx --set kernel.h_over_spacing=$hr \
      --set particles.jitter=0.05 --set particles.jitter_seed=$seed || rc=$?
    echo "$run: exit $rc, $(( $(date +%s) - t0 )) s wall"
    [ $rc -eq 0 ] || continue
    nice -n 19 /usr/bin/python3 tools/analyze_run.py "$run" --quiet
    PYTHONPATH=python nice -n 19 /usr/bin/python3 benchmarks/accuracy/h_separation.py \
      --row "$run" --series "$series" --seed "$seed" --csv "$csv"
  done
done
