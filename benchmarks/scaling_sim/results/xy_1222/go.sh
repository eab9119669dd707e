#!/bin/bash
# the strong (0.3 mm box) and weak scaling by SMPI with the x-y decomposition
# and the loop fix (469bc7d), one repeat per point from 256 ranks
cd /work/lead
while pgrep -f smpimain > /dev/null || pgrep -f 'meson test' > /dev/null; do sleep 10; done
PLAT=benchmarks/scaling_sim/platforms
SIM=$PWD/runs/smpi_xy2/step_bench
cp build-smpi/benchmarks/scaling_sim/step_bench $SIM
OUT=runs/smpi_xy2/raw
CFG=(--cfg=smpi/host-speed:1Gf --cfg=smpi/bw-factor:0:1 --cfg=smpi/lat-factor:0:1
     --cfg=smpi/coll-selector:ompi --cfg=contexts/factory:thread
     --cfg=smpi/test:2e-7 --cfg=smpi/grow-injected-times:no --cfg=smpi/display-timing:no)
export OMP_NUM_THREADS=1
run() { local name=$1 n=$2; shift 2; local t0=$SECONDS
  smpirun -np $n -platform $PLAT/cluster_64x16.xml -hostfile $PLAT/cluster_64x16.hosts "${CFG[@]}" \
    $SIM "$@" --warmup 3 --steps 10 --csv $OUT/$name.csv > $OUT/$name.log 2>&1
  echo "$name: rc $? $((SECONDS-t0)) s load $(cut -d' ' -f1 /proc/loadavg)"; }
S=(benchmarks/strong_scaling/spoint_double.ini --set particles.spacing=0.0003)
for n in 1 4 16 64; do for k in 1 2; do run strong_0.0003_n${n}_k$k $n "${S[@]}"; done; done
for n in 128 256 512 1024; do run strong_0.0003_n${n}_k1 $n "${S[@]}"; done
run y8_n1024_k1 1024 "${S[@]}" --set parallel.ranks_y=8
for n in 1 16 128 256 512; do
  /usr/bin/python3 - benchmarks/scaling_sim/weak_box.ini $n > $OUT/weak_n$n.ini <<'PY'
import sys
n = int(sys.argv[2])
xs = 0.00375 + n * 0.01125
xe = xs + 0.00375
sec = None
for line in open(sys.argv[1]):
    s = line.strip()
    if s.startswith("["):
        sec = s
    key = s.split("=")[0].strip()
    if sec == "[domain]" and key == "xmax":
        line = "xmax = %.6g\n" % xe
    elif key == "box" and sec == "[region.sand]":
        line = "box = 0.00375 %.6g 0.0025 0.0375\n" % xs
    elif key == "box" and sec == "[wall.base]":
        line = "box = 0.0 %.6g 0.0 0.0025\n" % xe
    elif key == "box" and sec == "[wall.mobile]":
        line = "box = %.6g %.6g 0.0025 0.07\n" % (xs, xe)
    sys.stdout.write(line)
PY
  run weak_n${n}_k1 $n $OUT/weak_n$n.ini
done
echo done
