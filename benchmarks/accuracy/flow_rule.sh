#!/usr/bin/env bash
# Issue 29 item 2: is the non-associated flow rule (psi = 0) what keeps the
# beta = 0 taper above its minimum critical taper? The all-sand taper
# (config/taper_sand_quick.ini, quick E and V) at D = 1.25 mm, h/D = 1.3,
# on a Coulomb base of the paper's phi_b = 25.3 deg (no drag below a
# decollement), a short push (4.5 cm: an associated sand dilates without
# bound: by 7.5 cm its volume grew 62 % and the wedge stood above the
# walls, which stop at 12 cm; so the slopes are read at 2-4 cm), 3 replicas
# by the lattice jitter as benchmarks/accuracy/h_separation.sh:
#   N0: psi = 0, the paper's plane_strain match (delivers phi_eff 30.45)
#   NF: psi = 0, dp_match = plane_strain_flow (delivers phi 32 in flow)
#   A:  psi = phi = 32 (associated; the plane_strain match is exact)
# Each run goes to runs/accuracy/flow_rule/<name>_s<seed>, is measured by
# tools/analyze_run.py and benchmarks/accuracy/flow_rule.py --row, which
# appends to benchmarks/accuracy/results/flow_rule.csv; a run done before
# is skipped. One rank, one thread, nice 19:
#   EXE=build/src/sandsph benchmarks/accuracy/flow_rule.sh [SEEDS] [POINTS]
# Then: benchmarks/accuracy/flow_rule.py (table).
set -euo pipefail
cd "$(dirname "$0")/../.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
export OMP_WAIT_POLICY=passive
exe=${EXE:-build/src/sandsph}
out=runs/accuracy/flow_rule
csv=benchmarks/accuracy/results/flow_rule.csv
seeds=${1:-1 2 3}
m=material.quartz_sand
all="N0:$m.dilation=0 NF:$m.dilation=0,$m.dp_match=plane_strain_flow A:$m.dilation=32"
points=${2:-N0 NF A}
mkdir -p "$out"
for seed in $seeds; do
  for p in $all; do
    name=${p%%:*} sets=${p#*:}
    [[ " $points " == *" $name "* ]] || continue
    run=$out/${name}_s$seed
    if [ -f "$run/timings.json" ]; then
      echo "$run: done before (its row again)"
      PYTHONPATH=python nice -n 19 /usr/bin/python3 benchmarks/accuracy/flow_rule.py \
        --row "$run" --point "$name" --seed "$seed" --csv "$csv"
      continue
    fi
    extra=()
    for s in ${sets//,/ }; do extra+=(--set "$s"); done
    t0=$(date +%s) rc=0
    nice -n 19 "$exe" run config/taper_sand_quick.ini --output "$run" --force --quiet \
      --set run.shortening=0.045 --set particles.spacing=0.00125 --set kernel.h_over_spacing=1.3 \
      --set wall.base.slip=coulomb --set wall.base.friction_angle=25.3 \
      --set particles.jitter=0.05 --set particles.jitter_seed=$seed "${extra[@]}" || rc=$?
    echo "$run: exit $rc, $(( $(date +%s) - t0 )) s wall"
    [ $rc -eq 0 ] || continue
    nice -n 19 /usr/bin/python3 tools/analyze_run.py "$run" --quiet
    PYTHONPATH=python nice -n 19 /usr/bin/python3 benchmarks/accuracy/flow_rule.py \
      --row "$run" --point "$name" --seed "$seed" --csv "$csv"
  done
done
