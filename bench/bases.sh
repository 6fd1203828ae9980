#!/usr/bin/env bash
# Which basis makes the smaller file at equal e_th: axis (H1, the default) against oriented (L2,
# its best norm on the tornado), in the default format, on the three built-in data sets.
#
#   bench/bases.sh [-o DIR] [--error 0.05]
#
# Encodes, with DE and --normalize max: the tornado 32³ × 100, the turbulence 32³ × 20 and the
# moving Gaussians 32³ × 20, each with both bases; verifies every file against its input; prints
# one row per file (functions, bytes, bytes per function, encode seconds, worst e_max) and a
# one-line summary. Outputs in DIR (default out/bases): the inputs, the .fvol files, bases.txt.
# FUNCVOL=path overrides the binary (default build/funcvol).
set -euo pipefail
trap 'echo "bases.sh: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
source "$(dirname "$0")/common.sh"
out=$root/out/bases error=0.05
while [[ $# -gt 0 ]]; do
  case $1 in
    -o | --output) need_value "$@"; out=$2; shift 2 ;;
    --error) need_value "$@"; error=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -x $fv ]] || die "$fv: not found or not executable; build with 'ninja -C build' or set FUNCVOL"
mkdir -p "$out"
table=$out/bases.txt
printf "%-11s %-9s %9s %9s %8s %8s %10s\n" data basis functions bytes B/fn s emax | tee "$table"
wins=0 total=0
for spec in "tornado 100" "turbulence 20" "gaussians 20"; do
  read -r data steps <<< "$spec"
  [[ -f $out/$data/series.json ]] || "$fv" gen "$data" --size 32 --steps "$steps" -o "$out/$data" --force > /dev/null
  declare -A bytes=()
  for basis in axis oriented; do
    norm=h1
    [[ $basis == oriented ]] && norm=l2
    f=$out/${data}_$basis.fvol
    line=$("$fv" encode "$out/$data" -o "$f" --normalize max --error "$error" --basis "$basis" \
      --norm "$norm" --force | tail -1)
    "$fv" verify "$f" "$out/$data" > /dev/null
    fns=$(sed -n 's/.*functions=\([0-9]*\).*/\1/p' <<< "$line")
    b=$(sed -n 's/.* bytes=\([0-9]*\).*/\1/p' <<< "$line")
    s=$(sed -n 's/.* s=\([0-9.]*\).*/\1/p' <<< "$line")
    e=$(sed -n 's/.* emax=\([0-9.e-]*\).*/\1/p' <<< "$line")
    bytes[$basis]=$b
    printf "%-11s %-9s %9d %9d %8.2f %8s %10s\n" "$data" "$basis" "$fns" "$b" \
      "$(/usr/bin/python3 -c "print($b / max($fns, 1))")" "$s" "$e" | tee -a "$table"
  done
  total=$((total + 1))
  (( ${bytes[axis]} <= ${bytes[oriented]} )) && wins=$((wins + 1))
done
version=$("$fv" info --json "$out/tornado_axis.fvol" | /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["format_version"])')
echo "bases: axis is smaller on $wins of $total data sets (e_th $error, format $version, verify ok on every file)" | tee -a "$table"
