#!/usr/bin/env bash
# The accuracy study of issue 15 (why our tapers stand above critical):
# the beta = 0 all-sand taper and the shortening benchmark at several
# spacings (convergence), and one change at a time at the paper's
# 1.25 mm. Each run writes runs/accuracy/<name>; tools/analyze_run.py
# measures it. One rank by default, so the study can run beside other work:
#   RANKS=1 EXE=build/src/sandsph benchmarks/accuracy/study.sh SECTION...
# Sections: taper_dx taper_dx_fine taper_dx_finest shortening_dx shortening_dx_fine
# shortening_dx_finest taper_changes taper_V10
# taper_weak_dx_fine taper_coulomb shortening_coulomb
# taper_long spoint_long_dx taper_series_fine taper_weak_fine taper_changes2
# taper_nominal taper_av2_cfl qs_auto qs_scatter spoint_dx spoint_weak_freeslip spoint_long_dx_fine
# spoint_long_ensemble (SEEDS="1 2 3 4")
# (see below). Wall times
# are printed and kept in runs/accuracy/<name>/timings.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
export OMP_WAIT_POLICY=passive
exe=${EXE:-build/src/sandsph}
ranks=${RANKS:-1}
out=runs/accuracy
mkdir -p "$out"
run() { # name scene args...; a failed run is reported and the study goes on
  local name=$1 scene=$2; shift 2
  if [ -f "$out/$name/timings.json" ]; then echo "$name: done before, skipped"; return 0; fi
  local t0=$(date +%s) rc=0
  if [ "$ranks" -gt 1 ]; then
    mpiexec -n "$ranks" --bind-to none "$exe" run "$scene" --output "$out/$name" --force --quiet "$@" || rc=$?
  else
    "$exe" run "$scene" --output "$out/$name" --force --quiet "$@" || rc=$?
  fi
  echo "$name: exit $rc, $(( $(date +%s) - t0 )) s wall"
  [ $rc -eq 0 ] && /usr/bin/python3 tools/analyze_run.py "$out/$name" --quiet || true
}
taper=config/taper_sand_quick.ini
for what in "${@:-taper_dx}"; do
  case $what in
  taper_dx)   # spacings that divide the 7.5 mm of the scene's geometry
    for dx in 0.0025 0.001875 0.00125; do run "taper_b0_dx$dx" $taper --set particles.spacing=$dx; done ;;
  taper_dx_fine)
    run "taper_b0_dx0.000833333" $taper --set particles.spacing=0.000833333333333 ;;
  taper_dx_finest)   # 0.625 mm: the fifth point of the line (about 3x the 0.83 mm run)
    run "taper_b0_dx0.000625" $taper --set particles.spacing=0.000625 ;;
  shortening_dx)
    for dx in 0.0025 0.00125; do
      run "shortening_dx$dx" config/shortening_quick.ini --set particles.spacing=$dx \
          --set output.snapshot_shortening=0.005
    done ;;
  shortening_coulomb)   # issue 29 item 3: a Coulomb base of the paper's phi_b, no drag below the beads
    run shortening_dx0.00125_coulomb config/shortening_quick.ini --set particles.spacing=0.00125 \
        --set output.snapshot_shortening=0.005 \
        --set wall.base.slip=coulomb --set wall.base.friction_angle=25.3 ;;
  shortening_dx_fine)   # the convergence line's other spacings (0.83 mm: ~30 min on one core)
    for dx in 0.001875 0.000833333333333; do
      run "shortening_dx${dx:0:11}" config/shortening_quick.ini --set particles.spacing=$dx \
          --set output.snapshot_shortening=0.005
    done ;;
  shortening_dx_finest)   # 0.625 mm (~1 h on one core)
    run shortening_dx0.000625 config/shortening_quick.ini --set particles.spacing=0.000625 \
        --set output.snapshot_shortening=0.005 ;;
  taper_changes)   # one change at a time at the paper's spacing
    d="--set particles.spacing=0.00125"
    run taper_b0_dx0.00125_av0.1 $taper $d --set sph.av_alpha=0.1 --set sph.av_beta=0.1
    run taper_b0_dx0.00125_nobl $taper $d --set sph.bonet_lok=false
    run taper_b0_dx0.00125_norep $taper $d --set walls.repulsion=0
    run taper_b0_dx0.00125_h1.5 $taper $d --set kernel.h_over_spacing=1.5
    run taper_b0_dx0.00125_c0 $taper $d --set material.quartz_sand.cohesion=0
    run taper_b0_dx0.00125_V0.2 $taper $d --set "wall.mobile.velocity=-0.002 0" ;;
  taper_coulomb)   # a Coulomb base of the paper's phi_b instead of the no-slip one
    for dx in 0.0025 0.00125; do
      run "taper_b0_dx${dx}_coulomb25.3" $taper --set particles.spacing=$dx \
          --set wall.base.slip=coulomb --set wall.base.friction_angle=25.3
    done ;;
  taper_long)   # the same layer and pre-formed wedge in a 70 cm box: is alpha set by the box?
    L=(--set domain.xmax=0.725 --set "region.sand.box=0.0075 0.7075 0.0075 0.0425"
       --set "region.wedge.vertices=0.6075 0.0425 0.7075 0.0425 0.7075 0.060133"
       --set "wall.base.box=0 0.725 0 0.0075" --set "wall.mobile.box=0.7075 0.715 0.0 0.12")
    C=(--set wall.base.slip=coulomb --set wall.base.friction_angle=25.3)
    for dx in 0.0025 0.00125; do
      run "taper_b0_long70_dx${dx}_noslip" $taper "${L[@]}" --set particles.spacing=$dx
      run "taper_b0_long70_dx${dx}_coulomb" $taper "${L[@]}" "${C[@]}" --set particles.spacing=$dx
    done ;;
  taper_series_fine)   # paper Fig. 9 at the paper's spacing, sand base (beta = 0 is taper_dx)
    for b in -5 5 10 15 20; do
      run "taper_b${b}_dx0.00125" $taper --set particles.spacing=0.00125 --set "gravity.tilt=$b"
    done ;;
  taper_weak_fine)   # the weak base (70 cm box) at the paper's spacing: paper Fig. 9's series
    for b in -5 0 5 10 15 20; do
      run "taper_weak_long_b${b}_dx0.00125" config/taper_weak_long_quick.ini \
          --set particles.spacing=0.00125 --set "gravity.tilt=$b"
    done ;;
  taper_V10)   # the quick E with V/10 (0.2 cm/s), at 2.5 mm: at 1.25 mm it would take ~7 h here
    run taper_b0_dx0.0025_V0.2 $taper --set "wall.mobile.velocity=-0.002 0" ;;
  taper_weak_dx_fine)   # the weak base's beta = 0 at 0.83 mm (6 rows of weak layer)
    run "taper_weak_long_b0_dx0.000833333" config/taper_weak_long_quick.ini \
        --set particles.spacing=0.000833333333333 ;;
  taper_changes2)   # more single changes at 1.25 mm
    d="--set particles.spacing=0.00125"
    run taper_b0_dx0.00125_av0.5 $taper $d --set sph.av_alpha=0.5 --set sph.av_beta=0.5
    run taper_b0_dx0.00125_av2 $taper $d --set sph.av_alpha=2 --set sph.av_beta=2
    run taper_b0_dx0.00125_wsiso $taper $d --set walls.stress_extrapolation=isotropic
    run taper_b0_dx0.00125_Epaper $taper $d --set material.quartz_sand.young=5e6
    # the mobile wall standing on the base instead of reaching into it
    run taper_b0_dx0.00125_wallabove $taper $d --set "wall.mobile.box=0.3575 0.365 0.0075 0.12" ;;
  taper_nominal)   # a material that delivers the paper's nominal phi = 32 and phi_b = 25.3 (the
    # element tests: dp_match = plane_strain_flow gives phi_eff = phi; a Coulomb base its own phi_b)
    for dx in 0.0025 0.00125; do
      run "taper_b0_dx${dx}_nominal" $taper --set particles.spacing=$dx \
          --set material.quartz_sand.dp_match=plane_strain_flow \
          --set wall.base.slip=coulomb --set wall.base.friction_angle=25.3
    done ;;
  taper_av2_cfl)   # AV 2 is stable to CFL 0.4 on the stability map: the same slopes in half the steps?
    run taper_b0_dx0.00125_av2_cfl0.4 $taper --set particles.spacing=0.00125 \
        --set sph.av_alpha=2 --set sph.av_beta=2 --set time.cfl=0.4 ;;
  spoint_long_dx)   # the double-length S-point at the paper's spacing, quick E and V
    Q=(--set "wall.film.velocity=-0.02 0" --set "wall.mobile.velocity=-0.02 0"
       --set material.quartz_sand.young=2e5)
    run spoint_long_dx0.00125_quick config/spoint_long_paper.ini "${Q[@]}"
    run spoint_long_weak_dx0.00125_quick config/spoint_long_weak_paper.ini "${Q[@]}" \
        --set material.weak_base.young=2e5 ;;
  spoint_long_ensemble)   # issue 29 item 5: Table 2's double-length S-points at 1.25 mm as
    # ensembles of 4 (lattice jitter, seeds ${SEEDS:-1 2 3 4}), quick E and V as spoint_long_dx
    Q=(--set "wall.film.velocity=-0.02 0" --set "wall.mobile.velocity=-0.02 0"
       --set material.quartz_sand.young=2e5 --set particles.jitter=0.05)
    for seed in ${SEEDS:-1 2 3 4}; do
      run spoint_long_dx0.00125_quick_s$seed config/spoint_long_paper.ini "${Q[@]}" \
          --set particles.jitter_seed=$seed
      run spoint_long_weak_dx0.00125_quick_s$seed config/spoint_long_weak_paper.ini "${Q[@]}" \
          --set material.weak_base.young=2e5 --set particles.jitter_seed=$seed
    done ;;
  qs_auto)   # [run] quasi_static = auto against 4x smaller V and 4x larger E (all targets / 4),
    # and a 2.8x faster choice (targets x 2), at 2.5 mm from the paper's E (issue 13)
    A=(--set run.quasi_static=auto --set material.quartz_sand.young=5e6)
    R=(--set run.quasi_static_strain=0.001 --set run.quasi_static_kinetic=0.05
       --set run.quasi_static_inertial=0.00075)
    F=(--set run.quasi_static_strain=0.008 --set run.quasi_static_kinetic=0.4
       --set run.quasi_static_inertial=0.006)
    M=(--set run.quasi_static_strain=0.002 --set run.quasi_static_kinetic=0.1
       --set run.quasi_static_inertial=0.0015)   # targets / 2: 2.8x the steps of auto
    for sc in taper:$taper spoint:config/spoint_quick.ini \
              backstop1_15:config/backstop_type1_15_quick.ini; do
      name=${sc%%:*}; args=(${sc#*:})
      run "qs_${name}_auto" "${args[@]}" "${A[@]}"
      run "qs_${name}_fast" "${args[@]}" "${A[@]}" "${F[@]}"
      run "qs_${name}_mid" "${args[@]}" "${A[@]}" "${M[@]}"
    done
    for sc in taper:$taper spoint:config/spoint_quick.ini \
              backstop1_15:config/backstop_type1_15_quick.ini; do
      name=${sc%%:*}; args=(${sc#*:})
      run "qs_${name}_ref" "${args[@]}" "${A[@]}" "${R[@]}"
    done ;;
  qs_scatter)   # the scatter of one run: qs_auto's auto and ref runs again from slightly
    # different initial states (the damped geostatic stage kept going to min_steps; it
    # converges at 1300-1900 steps), so auto - ref can be set against it (issue 13)
    A=(--set run.quasi_static=auto --set material.quartz_sand.young=5e6)
    R=(--set run.quasi_static_strain=0.001 --set run.quasi_static_kinetic=0.05
       --set run.quasi_static_inertial=0.00075)
    for g in 2500 3000 3500; do
      for sc in taper:$taper spoint:config/spoint_quick.ini \
                backstop1_15:config/backstop_type1_15_quick.ini; do
        name=${sc%%:*}; args=(${sc#*:})
        run "qs_${name}_auto_g$g" "${args[@]}" "${A[@]}" --set geostatic.min_steps=$g
      done
    done
    for g in 2500 3000 3500; do
      for sc in taper:$taper spoint:config/spoint_quick.ini; do
        name=${sc%%:*}; args=(${sc#*:})
        run "qs_${name}_ref_g$g" "${args[@]}" "${A[@]}" "${R[@]}" --set geostatic.min_steps=$g
      done
    done ;;
  spoint_dx)   # the S-point under quasi_static = auto at finer spacings (the speed-accuracy chart)
    for dx in 0.00125; do   # 1.875 mm does not divide the 5 mm film
      run "qs_spoint_auto_dx$dx" config/spoint_quick.ini --set particles.spacing=$dx \
          --set run.quasi_static=auto --set material.quartz_sand.young=5e6
    done ;;
  spoint_long_dx_fine)   # the double-length S-points at 0.83 mm under auto (3 rows of film, 6 of
    # weak layer; ~1 h each on one core): a third spacing for Tables 2-3's alpha_p, alpha_r. The
    # 3.75 mm walls are 4.5 spacings: their faces lie on lattice points (docs/scenes.md, Regions)
    for sc in spoint_long_weak spoint_long; do
      run "${sc}_auto_dx0.000833333" config/${sc}_paper.ini --set run.quasi_static=auto \
          --set particles.spacing=0.000833333333333
    done ;;
  spoint_weak_freeslip)   # is the weak-base retro slope steepened by the no-slip mobile wall?
    for slip in noslip freeslip; do   # quick, 2.5 mm (both with the thin-film fix)
      run "spoint_long_weak_quick_wall$slip" config/spoint_long_weak_quick.ini \
          --set wall.mobile.slip=$slip
    done
    run spoint_long_weak_auto_dx0.00125_wallfreeslip config/spoint_long_weak_paper.ini \
        --set run.quasi_static=auto --set wall.mobile.slip=freeslip ;;
  *) echo "unknown section $what"; exit 2 ;;
  esac
done
