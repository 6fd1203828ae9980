#!/usr/bin/env bash
# Parallel speed-up of one series' encode: threads 1 vs 2 in one process, and MPI ranks 1 vs 2
# (single-threaded ranks, `mpirun -n P funcvol --threads 1 encode`; issue 7's target: 2 ranks
# ≥ 1.7× one single-threaded process on a GOF-split series).
#
#   bench/scaling.sh [--size 32] [--steps 100] [--gof 16] [--dataset tornado] [--repeat 1] [-o DIR]
#
# Generates the data set (default the paper's tornado, 32³ × 100), encodes it with
# --temporal de --normalize max --reproducible in four ways, prints wall time (the fastest of
# --repeat rounds; the rounds interleave the four ways so that a change of the machine's load
# hits all of them), CPU time (user + sys of all processes), speed-up against one single-threaded
# process (threads1) and efficiency (speed-up / workers), and checks that all files are the same
# bytes (cmp). On a shared machine wall time measures the cores we got; CPU time shows the
# overhead of the parallel runs whatever the load. The run with P ranks can at best be
# (steps)/(steps of the busiest rank) faster: 100 steps of GOF 16 are 6 groups of 16 and one of 4,
# so round-robin gives 2 ranks 52 + 48 steps (at most 1.92×). A fifth way, pair1, runs two
# single-threaded encodes of the whole series side by side: 2 × threads1 / pair1 is what two
# workers of this machine can give at all (the throughput ceiling; a VM's two vCPUs may give well
# under 2). Outputs in DIR (default
# out/scaling): the input, run_*.fvol, scaling.txt (the table), load.txt (1-min load average every
# 5 s; above nproc the cores were shared and times are inflated). Prints, never asserts on time.
# FUNCVOL=path overrides the binary; MPIRUN=path the launcher (default mpirun); MPI_FLAGS its
# options (default --mca pml ob1, see below).
set -euo pipefail
trap 'echo "scaling.sh: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
source "$(dirname "$0")/common.sh"
size=32 steps=100 gof=16 dataset=tornado repeat=1 out=$root/out/scaling
while [[ $# -gt 0 ]]; do
  case $1 in
    --size) need_value "$@"; positive_int "$1" "$2"; size=$2; shift 2 ;;
    --steps) need_value "$@"; positive_int "$1" "$2"; steps=$2; shift 2 ;;
    --gof) need_value "$@"; positive_int "$1" "$2"; gof=$2; shift 2 ;;
    --dataset) need_value "$@"; dataset=$2; shift 2 ;;
    --repeat) need_value "$@"; positive_int "$1" "$2"; repeat=$2; shift 2 ;;
    -o | --output) need_value "$@"; out=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -x $fv ]] || die "$fv: not found or not executable; build first or set FUNCVOL"
mpirun=${MPIRUN:-mpirun}
command -v "$mpirun" >/dev/null || die "$mpirun not found (Debian: openmpi-bin)"
# One machine: OpenMPI's shared-memory transport (pml ob1, btl vader) starts each rank ~0.2 s
# sooner than the UCX layer it picks by default (measured: `mpirun -n 1` of a one-step encode,
# 1.49 → 1.27 s). On a cluster leave the choice to OpenMPI: MPI_FLAGS="" drops it.
read -r -a site_flags <<<"${MPI_FLAGS---mca pml ob1}"
mpi_flags=(-q --oversubscribe "${site_flags[@]}")
[[ $(id -u) -eq 0 ]] && mpi_flags+=(--allow-run-as-root)

mkdir -p "$out"
log() { echo "scaling.sh: $*" >&2; }
log "generating $dataset ${size}^3 x $steps into $out/input"
rm -rf "$out/input"
"$fv" gen "$dataset" --size "$size" --steps "$steps" -o "$out/input" >/dev/null
( while :; do cut -d' ' -f1 /proc/loadavg; sleep 5; done ) >"$out/load.txt" &
sampler=$!
trap 'kill $sampler 2>/dev/null || true' EXIT

names=(threads1 threads2 ranks1 ranks2) workers=(1 2 1 2)
declare -A wall cpu
command_of() {
  case $1 in
    threads1) echo "$fv --threads 1" ;;
    threads2) echo "$fv --threads 2" ;;
    ranks1) echo "$mpirun ${mpi_flags[*]} -n 1 $fv --threads 1" ;;
    ranks2) echo "$mpirun ${mpi_flags[*]} -n 2 $fv --threads 1" ;;
  esac
}
run() {  # run NAME: one encode; keeps the fastest wall time and its CPU time
  local name=$1 t
  rm -f "$out/run_$name.fvol"
  log "$name: $(command_of "$name")"
  TIMEFORMAT="%R %U %S"
  # shellcheck disable=SC2046
  t=$( { time $(command_of "$name") encode "$out/input" -o "$out/run_$name.fvol" --normalize max \
    --gof "$gof" --reproducible >"$out/summary_$name.txt" 2>"$out/stderr_$name.txt"; } 2>&1 )
  read -r r u s <<<"$t"
  if [[ -z ${wall[$name]:-} ]] || awk "BEGIN { exit !($r < ${wall[$name]}) }"; then
    wall[$name]=$r cpu[$name]=$(awk "BEGIN { print $u + $s }")
  fi
}
pair() {  # two single-threaded encodes of the whole series at once; keeps the fastest wall time
  local start end r
  rm -f "$out"/run_pair_{a,b}.fvol
  log "pair1: two of '$fv --threads 1 encode' side by side"
  start=$(date +%s.%N)
  "$fv" --threads 1 encode "$out/input" -o "$out/run_pair_a.fvol" --normalize max --gof "$gof" \
    --reproducible >/dev/null 2>&1 &
  local a=$!
  "$fv" --threads 1 encode "$out/input" -o "$out/run_pair_b.fvol" --normalize max --gof "$gof" \
    --reproducible >/dev/null 2>&1 &
  local b=$!
  wait $a && wait $b || die "pair1: an encode failed"
  end=$(date +%s.%N)
  r=$(awk "BEGIN { print $end - $start }")
  if [[ -z ${pair_wall:-} ]] || awk "BEGIN { exit !($r < $pair_wall) }"; then pair_wall=$r; fi
}
for ((round = 1; round <= repeat; ++round)); do
  for n in "${names[@]}"; do run "$n"; done
  pair
done

same=yes
for n in "${names[@]}" pair_a pair_b; do cmp -s "$out/run_threads1.fvol" "$out/run_$n.fvol" || same=no; done
{
  echo "$dataset ${size}^3 x $steps, --temporal de --normalize max --gof $gof, $(nproc) cores, best of $repeat"
  echo "mpirun ${mpi_flags[*]}"
  echo "$(sed 's/ s=.*//' "$out/summary_threads1.txt")"
  printf "%-10s %8s %9s %9s %9s %11s\n" run workers wall_s cpu_s speed_up efficiency
  for i in "${!names[@]}"; do  # speed-up against one single-threaded process (threads1)
    n=${names[$i]}
    su=$(awk "BEGIN { print ${wall[threads1]} / ${wall[$n]} }")
    printf "%-10s %8d %9.2f %9.2f %9.2f %11.2f\n" "$n" "${workers[$i]}" "${wall[$n]}" "${cpu[$n]}" \
      "$su" "$(awk "BEGIN { print $su / ${workers[$i]} }")"
  done
  printf "%-10s %8d %9.2f %9s %9s %11s   (two whole encodes at once)\n" pair1 2 "$pair_wall" - - -
  echo "throughput ceiling of 2 workers here: 2 × threads1 / pair1 = $(awk "BEGIN { printf \"%.2f\", 2 * ${wall[threads1]} / $pair_wall }")×"
  echo "all six files byte-identical (cmp): $same"
  echo "1-min load average while running: max $(sort -g "$out/load.txt" | tail -1) (nproc $(nproc))"
} | tee "$out/scaling.txt"
