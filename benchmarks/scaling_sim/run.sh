#!/bin/bash
# Scaling beyond this machine by simulation (SimGrid SMPI): README.md.
#
#   benchmarks/scaling_sim/run.sh [--quick] --out DIR [--build B] [--smpi-build BS]
#
# B (default build): the normal build, for the real Open MPI runs of
# step_bench; BS (default build-smpi): the SMPI build, configured here with
# -Dsmpi=true if missing. Writes DIR/validation.csv, DIR/strong.csv,
# DIR/weak.csv (summarize.py), DIR/scaling.png (plot.py) and every run's
# per-rank CSV and log under DIR/raw/. --quick: validation 3 repeats, strong
# scaling of the 0.3 mm box to 256 ranks, weak scaling to 256 ranks, each
# simulated point 3 times but weak 256 once (<= 15 min here); the full study: validation 5
# repeats, 0.3 mm and 0.15 mm to 1024 ranks (past half the cell columns
# the ranks split along y as well: [parallel] ranks_y = 0), weak scaling to
# 1024. A simulated point is the least of its
# repeats: SMPI times each burst in thread CPU time, which the other jobs
# on this machine's two (hyper)threads inflate, never deflate.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
QUICK=0 OUT="" BUILD=build SBUILD=build-smpi
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) QUICK=1 ;;
    --out) OUT=$2; shift ;;
    --build) BUILD=$2; shift ;;
    --smpi-build) SBUILD=$2; shift ;;
    *) echo "run.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
[ -n "$OUT" ] || { echo "usage: run.sh [--quick] --out DIR [--build B] [--smpi-build BS]" >&2; exit 2; }
cd "$ROOT"
mkdir -p "$OUT/raw"
OUT=$(cd "$OUT" && pwd)
ninja -C "$BUILD" benchmarks/scaling_sim/step_bench >/dev/null
[ -d "$SBUILD" ] || meson setup "$SBUILD" -Dsmpi=true --buildtype=release >/dev/null
ninja -C "$SBUILD" benchmarks/scaling_sim/step_bench >/dev/null
REAL=$ROOT/$BUILD/benchmarks/scaling_sim/step_bench
SIM=$ROOT/$SBUILD/benchmarks/scaling_sim/step_bench
PLAT=$HERE/platforms
STRONG=$ROOT/benchmarks/strong_scaling/spoint_double.ini
WEAK=$HERE/weak_box.ini
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Compute bursts as measured here (1 Gf hosts, host-speed 1 Gf), network
# time = latency + size / bandwidth (factors 1), collectives chosen as
# Open MPI chooses them (the default SMPI alltoallv waits on P^2 requests
# one by one: minutes at 256 ranks), and every simulated rank on its own
# OS thread (contexts/factory:thread; run one at a time): with the default
# contexts all ranks share one thread, hence libgomp's thread-local team,
# and the step's tasks, which call MPI (the halo polls), hang. An MPI_Test
# costs 0.2 us, not growing (SMPI's defaults inject 100 us per MPI_Test and
# grow it while tests fail: a floor of ~0.9 ms per step with the polling
# halo tasks); 0.2 us is of the order of the 0.14 us one-way latency here.
SMPI_CFG=(--cfg=smpi/host-speed:1Gf --cfg=smpi/bw-factor:0:1 --cfg=smpi/lat-factor:0:1
          --cfg=smpi/coll-selector:ompi --cfg=contexts/factory:thread
          --cfg=smpi/test:2e-7 --cfg=smpi/grow-injected-times:no --cfg=smpi/display-timing:no)
if [ $QUICK = 1 ]; then
  REPEATS=3 SREPEATS=3 MAXR=256 SPACINGS="0.0003" WARM=3 STEPS=10
else
  REPEATS=5 SREPEATS=3 MAXR=1024 SPACINGS="0.0003 0.00015" WARM=3 STEPS=20
fi

# sim NAME PLATFORM RANKS ARGS...: one SMPI run into raw/NAME.csv (and .log)
sim() {
  local name=$1 plat=$2 np=$3
  shift 3
  local t0=$SECONDS
  # past 64 ranks without the reduction overlap: SimGrid's MPI_Iallreduce
  # sends every rank's buffer to every rank (P^2 messages; docs/parallel.md)
  local ov=()
  [ "$np" -le 64 ] || ov=(--set parallel.overlap_reduction=false)
  smpirun -np "$np" -platform "$PLAT/$plat.xml" -hostfile "$PLAT/$plat.hosts" "${SMPI_CFG[@]}" \
    "$SIM" "$@" "${ov[@]}" --warmup $WARM --steps $STEPS --csv "$OUT/raw/$name.csv" \
    >"$OUT/raw/$name.log" 2>&1 || { echo "run.sh: $name failed (raw/$name.log)" >&2; return 1; }
  echo "$name: $((SECONDS - t0)) s wall, load $(cut -d' ' -f1 /proc/loadavg)"
}
# real NAME RANKS ARGS...: one Open MPI run
real() {
  local name=$1 np=$2
  shift 2
  mpiexec -n "$np" --bind-to core "$REAL" "$@" --warmup $WARM --steps $STEPS \
    --csv "$OUT/raw/$name.csv" >"$OUT/raw/$name.log" 2>&1 \
    || { echo "run.sh: $name failed (raw/$name.log)" >&2; return 1; }
  echo "$name: load $(cut -d' ' -f1 /proc/loadavg)"
}

[ "${SKIP_TO_WEAK:-0}" = 1 ] || {
echo "== validation: this machine, 1 and 2 ranks, the 0.3 mm box, $REPEATS repeats interleaved"
for k in $(seq 1 $REPEATS); do
  for n in 1 2; do
    real "val_real_n${n}_k$k" $n "$STRONG" --set particles.spacing=0.0003
    sim "val_sim_n${n}_k$k" this_machine $n "$STRONG" --set particles.spacing=0.0003
  done
done

echo "== strong scaling: cluster 64 x 16"
for sp in $SPACINGS; do
  for n in 1 2 4 8 16 32 64 128 256 512 1024; do
    [ $n -le $MAXR ] || break
    # past half the cell columns the ranks split along y too ([parallel] ranks_y = 0: auto)
    reps=$SREPEATS
    [ $n -ge 512 ] && reps=1 # every rank builds the global scene: minutes per run
    for k in $(seq 1 $reps); do
      sim "strong_${sp}_n${n}_k$k" cluster_64x16 $n "$STRONG" --set particles.spacing=$sp
    done
  done
done

}
echo "== weak scaling: cluster 64 x 16, sand length N x 11.25 mm"
for n in 1 2 4 8 16 32 64 128 256 512 1024; do
  [ $n -le $MAXR ] || break
  # the scene file of N ranks (smpirun splits arguments at spaces: no --set of a box)
  /usr/bin/python3 - "$WEAK" $n >"$OUT/raw/weak_n$n.ini" <<'PY'
import sys
n = int(sys.argv[2])
xs = 0.00375 + n * 0.01125  # the sand's right end, the mobile wall's left face
xe = xs + 0.00375           # the mobile wall's right face, the domain's end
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
  reps=$SREPEATS
  # --quick: one run of 256 (its every rank builds the 1.2M-particle scene: minutes)
  [ $QUICK = 1 ] && [ $n -ge 256 ] && reps=1
  for k in $(seq 1 $reps); do
    sim "weak_n${n}_k$k" cluster_64x16 $n "$OUT/raw/weak_n$n.ini"
  done
done

/usr/bin/python3 "$HERE/summarize.py" "$OUT"
/usr/bin/python3 "$HERE/plot.py" "$OUT" || echo "run.sh: no plot (matplotlib?)" >&2
