#!/usr/bin/env bash
# Parallel speed-up of one series' encode: threads 1 vs 2 in one process, and MPI ranks 1 vs 2
# (single-threaded ranks, `mpirun -n P funcvol --threads 1 encode`; issue 7's target: 2 ranks
# ≥ 1.7× one single-threaded process on a GOF-split series).
#
#   bench/scaling.sh [--size 32] [--steps 100] [--gof 16] [--dataset tornado] [-o DIR]
#
# Generates the data set (default the paper's tornado, 32³ × 100), encodes it with
# --temporal de --normalize max --reproducible four times, prints wall time, speed-up against the
# single-threaded process (threads1) and efficiency (speed-up / workers), and checks that all four files are the same bytes
# (cmp). The run with P ranks can at best be (groups)/(⌈groups/P⌉) faster: 100 steps of GOF 16
# are 7 groups, so 2 ranks split them 4 + 3 (at most 1.75×). Outputs in DIR (default
# out/scaling): the input, run_*.fvol, scaling.txt (the table), load.txt (1-min load average every
# 5 s; above nproc the cores were shared and times are inflated). Prints, never asserts on time.
# FUNCVOL=path overrides the binary; MPIRUN=path the launcher (default mpirun).
set -euo pipefail
trap 'echo "scaling.sh: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
source "$(dirname "$0")/common.sh"
size=32 steps=100 gof=16 dataset=tornado out=$root/out/scaling
while [[ $# -gt 0 ]]; do
  case $1 in
    --size) need_value "$@"; positive_int "$1" "$2"; size=$2; shift 2 ;;
    --steps) need_value "$@"; positive_int "$1" "$2"; steps=$2; shift 2 ;;
    --gof) need_value "$@"; positive_int "$1" "$2"; gof=$2; shift 2 ;;
    --dataset) need_value "$@"; dataset=$2; shift 2 ;;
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

names=() walls=() workers=()
run() {  # run NAME WORKERS COMMAND…
  local name=$1 w=$2 t0 t1
  shift 2
  rm -f "$out/run_$name.fvol"
  log "$name: $*"
  t0=$(date +%s.%N)
  "$@" encode "$out/input" -o "$out/run_$name.fvol" --normalize max --gof "$gof" --reproducible \
    >"$out/summary_$name.txt"
  t1=$(date +%s.%N)
  names+=("$name") walls+=("$(awk "BEGIN { print $t1 - $t0 }")") workers+=("$w")
}
run threads1 1 "$fv" --threads 1
run threads2 2 "$fv" --threads 2
run ranks1 1 "$mpirun" "${mpi_flags[@]}" -n 1 "$fv" --threads 1
run ranks2 2 "$mpirun" "${mpi_flags[@]}" -n 2 "$fv" --threads 1

same=yes
for n in "${names[@]}"; do cmp -s "$out/run_threads1.fvol" "$out/run_$n.fvol" || same=no; done
{
  echo "$dataset ${size}^3 x $steps, --temporal de --normalize max --gof $gof, $(nproc) cores"
  echo "$(sed 's/ s=.*//' "$out/summary_threads1.txt")"
  printf "%-10s %8s %9s %9s %11s\n" run workers wall_s speed_up efficiency
  for i in "${!names[@]}"; do  # speed-up against one single-threaded process (threads1)
    su=$(awk "BEGIN { print ${walls[0]} / ${walls[$i]} }")
    printf "%-10s %8d %9.2f %9.2f %11.2f\n" "${names[$i]}" "${workers[$i]}" "${walls[$i]}" "$su" \
      "$(awk "BEGIN { print $su / ${workers[$i]} }")"
  done
  echo "all four files byte-identical (cmp): $same"
  echo "1-min load average while running: max $(sort -g "$out/load.txt" | tail -1) (nproc $(nproc))"
} | tee "$out/scaling.txt"
