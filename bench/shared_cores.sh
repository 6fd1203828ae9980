#!/usr/bin/env bash
# Encode seconds on cores that nobody else uses against cores shared with a second encode, under
# three ways for an idle OpenMP thread to wait: libgomp's default (it spins 300,000 times at a
# barrier before it sleeps: GOMP_SPINCOUNT=300000, set here explicitly), funcvol's (the spins of
# apps/funcvol/omp_waits.h, which the executable sets where the user chose nothing) and
# OMP_WAIT_POLICY=passive (it sleeps at once).
#
#   bench/shared_cores.sh [-o DIR] [--runs N]
#
# For the tornado 32³ × 16 and the turbulence 32³ × 5 (DE, --normalize max, e_th 5 %): one
# encode alone (the best of N runs, default 2), then two identical encodes started together
# (each with all cores, as a user who starts two jobs gets; the slower of the two). Both
# encodes of a pair must write the same bytes as the one alone (the waits change no result).
# Prints one row per data set and policy and a one-line summary. Outputs in DIR (default
# out/shared_cores). FUNCVOL=path overrides the binary (default build/funcvol).
set -euo pipefail
trap 'echo "shared_cores.sh: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
source "$(dirname "$0")/common.sh"
out=$root/out/shared_cores runs=2
while [[ $# -gt 0 ]]; do
  case $1 in
    -o | --output) need_value "$@"; out=$2; shift 2 ;;
    --runs) need_value "$@"; positive_int "$1" "$2"; runs=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -x $fv ]] || die "$fv: not found or not executable; build with 'ninja -C build' or set FUNCVOL"
mkdir -p "$out"
cores=$(nproc)
# The spins funcvol sets, as the second start of the executable reports them.
spins=$(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT OMP_DISPLAY_ENV=verbose "$fv" --version 2>&1 >/dev/null |
  sed -n "s/.*GOMP_SPINCOUNT = '\([0-9]*\)'.*/\1/p" | tail -1)
# seconds DATA OUT POLICY: wall seconds of one encode under the policy's environment.
seconds() {
  local env=(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT)
  [[ $3 == default ]] && env+=(GOMP_SPINCOUNT=300000)
  [[ $3 == passive ]] && env+=(OMP_WAIT_POLICY=passive)
  local t0 t1
  t0=$(date +%s.%N)
  "${env[@]}" "$fv" encode "$1" -o "$2" --normalize max --error 0.05 --reproducible --force > /dev/null
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }'
}
printf "%-11s %-26s %9s %9s %8s\n" data waits alone_s shared_s slowdown | tee "$out/shared_cores.txt"
declare -A slow=()
for spec in "tornado 16" "turbulence 5"; do
  read -r data steps <<< "$spec"
  [[ -f $out/$data/series.json ]] || "$fv" gen "$data" --size 32 --steps "$steps" -o "$out/$data" --force > /dev/null
  for policy in default funcvol passive; do
    best=
    for ((r = 0; r < runs; ++r)); do
      s=$(seconds "$out/$data" "$out/${data}_$policy.fvol" "$policy")
      best=$(awk -v a="$s" -v b="${best:-$s}" 'BEGIN { print (a < b ? a : b) }')
    done
    seconds "$out/$data" "$out/${data}_${policy}_a.fvol" "$policy" > "$out/a.s" &
    pid=$!
    sb=$(seconds "$out/$data" "$out/${data}_${policy}_b.fvol" "$policy")
    wait "$pid"
    sa=$(cat "$out/a.s")
    for f in a b; do
      cmp -s "$out/${data}_$policy.fvol" "$out/${data}_${policy}_$f.fvol" ||
        die "$data: the shared encode ($policy, $f) wrote other bytes than the one alone"
    done
    shared=$(awk -v a="$sa" -v b="$sb" 'BEGIN { print (a > b ? a : b) }')
    case $policy in
      default) label="libgomp (spin 300,000)" ;;
      funcvol) label="funcvol (spin $spins)" ;;
      passive) label="passive (no spin)" ;;
    esac
    slow[$data$policy]=$(awk -v a="$best" -v s="$shared" 'BEGIN { printf "%.1f", s / a }')
    printf "%-11s %-26s %9s %9s %7sx\n" "$data" "$label" "$best" "$shared" "${slow[$data$policy]}" |
      tee -a "$out/shared_cores.txt"
  done
done
echo "shared_cores: two encodes at once on $cores cores take ${slow[tornadodefault]}x / ${slow[turbulencedefault]}x the time of one alone with libgomp's default waits, ${slow[tornadofuncvol]}x / ${slow[turbulencefuncvol]}x with funcvol's, ${slow[tornadopassive]}x / ${slow[turbulencepassive]}x passive (tornado / turbulence; sharing the cores fairly would take 2x)" |
  tee -a "$out/shared_cores.txt"
