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
# overhead of the parallel runs whatever the load. The run with P ranks can at best be (groups)/(⌈groups/P⌉) faster: 100 steps of GOF 16
# are 7 groups, so 2 ranks split them 4 + 3 (at most 1.75×). Outputs in DIR (default
# out/scaling): the input, run_*.fvol, scaling.txt (the table), load.txt (1-min load average every
# 5 s; above nproc the cores were shared and times are inflated). Prints, never asserts on time.
# FUNCVOL=path overrides the binary; MPIRUN=path the launcher (default mpirun).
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
mpi_flags=(-q --oversubscribe)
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
for ((round = 1; round <= repeat; ++round)); do
  for n in "${names[@]}"; do run "$n"; done
done

same=yes
for n in "${names[@]}"; do cmp -s "$out/run_threads1.fvol" "$out/run_$n.fvol" || same=no; done
{
  echo "$dataset ${size}^3 x $steps, --temporal de --normalize max --gof $gof, $(nproc) cores, best of $repeat"
  echo "$(sed 's/ s=.*//' "$out/summary_threads1.txt")"
  printf "%-10s %8s %9s %9s %9s %11s\n" run workers wall_s cpu_s speed_up efficiency
  for i in "${!names[@]}"; do  # speed-up against one single-threaded process (threads1)
    n=${names[$i]}
    su=$(awk "BEGIN { print ${wall[threads1]} / ${wall[$n]} }")
    printf "%-10s %8d %9.2f %9.2f %9.2f %11.2f\n" "$n" "${workers[$i]}" "${wall[$n]}" "${cpu[$n]}" \
      "$su" "$(awk "BEGIN { print $su / ${workers[$i]} }")"
  done
  echo "all four files byte-identical (cmp): $same"
  echo "1-min load average while running: max $(sort -g "$out/load.txt" | tail -1) (nproc $(nproc))"
} | tee "$out/scaling.txt"
