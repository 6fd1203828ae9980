#!/usr/bin/env bash
# Cost per inserted function against N (issue 7): one I-frame of the tornado (t = 0, --normalize
# max, e_th 5 %, H1) at 32³, 64³, 128³ (… 256³ with --sizes), single-threaded by default. If the
# fitter scanned all N points per function, ms/function would grow ×8 per doubling of the size;
# it should follow the points inside a function's support instead (column support_pts: points
# seen by the joint refinements, per function), which grow with the resolution because the same
# features cover more grid points.
#
#   bench/per_function.sh [--sizes "32 64 128"] [--threads 1] [--timeout 1800] [-o DIR]
#
# Prints a table (and writes DIR/per_function.txt, default out/per_function, and the scaling plot
# DIR/per_function.png where /usr/bin/python3 has matplotlib), never asserts on
# time. A size that runs past --timeout seconds is reported as such. BENCH_DIR=path overrides the
# folder of bench_tornado_step (default build/bench).
set -euo pipefail
trap 'echo "per_function.sh: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
source "$(dirname "$0")/common.sh"
sizes="32 64 128" threads=1 limit=1800 out=$root/out/per_function
while [[ $# -gt 0 ]]; do
  case $1 in
    --sizes) need_value "$@"; sizes=$2; shift 2 ;;
    --threads) need_value "$@"; positive_int "$1" "$2"; threads=$2; shift 2 ;;
    --timeout) need_value "$@"; positive_int "$1" "$2"; limit=$2; shift 2 ;;
    -o | --output) need_value "$@"; out=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
bench=${BENCH_DIR:-$root/build/bench}/bench_tornado_step
[[ -x $bench ]] || die "$bench: not found; build the bench_tornado_step target"
mkdir -p "$out"
{
  echo "tornado t=0, one I-frame per size, $threads thread(s), $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg) at start"
  printf "%6s %10s %9s %9s %10s %11s %12s %6s\n" size points functions seconds ms/func support_pts us/supp_pt load
  for n in $sizes; do
    [[ $n =~ ^[0-9]+$ ]] || die "--sizes: '$n' is not a size"
    log=$out/size_$n.txt
    if ! timeout "$limit" "$bench" --size "$n" --threads "$threads" >"$log" 2>&1; then
      printf "%6d %10d  (no result within %d s or failed: see %s)\n" "$n" $((n * n * n)) "$limit" "$log"
      continue
    fi
    # bench_tornado_step: a row "threads functions spikes e_max e_rms seconds ms/func" and
    # "last run: … N points per function".
    read -r _ functions _ _ _ seconds msf < <(awk -v t="$threads" '$1 == t && NF == 7' "$log")
    pts=$(sed -n 's/.*, \([0-9]*\) points per function.*/\1/p' "$log")
    printf "%6d %10d %9d %9.2f %10.2f %11d %12.3f %6s\n" "$n" $((n * n * n)) "$functions" "$seconds" \
      "$msf" "$pts" "$(awk "BEGIN { print 1000 * $msf / $pts }")" "$(cut -d' ' -f1 /proc/loadavg)"
  done
} | tee "$out/per_function.txt"
# The scaling plot (issue 7), where Debian's python3 has matplotlib.
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  /usr/bin/python3 "$root/bench/plot_per_function.py" "$out/per_function.txt" -o "$out/per_function.png"
fi
