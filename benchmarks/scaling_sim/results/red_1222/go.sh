#!/bin/bash
# the reduction overlap off/on at 4-64 ranks, 3 interleaved repeats (SimGrid's
# MPI_Iallreduce sends every rank's buffer to every rank: P^2 messages, so
# past 64 ranks it measures SimGrid, not the overlap); then the 0.15 mm box
mkdir -p "$(dirname "$0")/../../../../runs/smpi_red"
cd "$(dirname "$0")/../../../.."
PLAT=benchmarks/scaling_sim/platforms
SIM=$PWD/runs/smpi_red/step_bench
cp build-smpi/benchmarks/scaling_sim/step_bench $SIM
OUT=runs/smpi_red/raw
mkdir -p $OUT
CFG=(--cfg=smpi/host-speed:1Gf --cfg=smpi/bw-factor:0:1 --cfg=smpi/lat-factor:0:1
     --cfg=smpi/coll-selector:ompi --cfg=contexts/factory:thread
     --cfg=smpi/test:2e-7 --cfg=smpi/grow-injected-times:no --cfg=smpi/display-timing:no)
export OMP_NUM_THREADS=1
run() { local name=$1 n=$2; shift 2; local t0=$SECONDS
  nice -n 5 smpirun -np $n -platform $PLAT/cluster_64x16.xml -hostfile $PLAT/cluster_64x16.hosts "${CFG[@]}" \
    $SIM "$@" --warmup 3 --steps 10 --csv $OUT/$name.csv > $OUT/$name.log 2>&1
  echo "$name: rc $? $((SECONDS-t0)) s load $(cut -d' ' -f1 /proc/loadavg)"; }
S=(benchmarks/strong_scaling/spoint_double.ini --set particles.spacing=0.0003)
for k in 1 2 3; do for n in 4 16 64; do for ov in false true; do
  run strong_0.0003_n${n}_ov${ov}_k$k $n "${S[@]}" --set parallel.overlap_reduction=$ov; done; done; done
S=(benchmarks/strong_scaling/spoint_double.ini --set particles.spacing=0.00015 --set parallel.overlap_reduction=false)
for n in 1 64 256 1024; do run strong_0.00015_n${n} $n "${S[@]}"; done
