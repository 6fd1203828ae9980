#!/usr/bin/env bash
# What format version 7 (a section per group of frames, a P-frame's budget only where it changes)
# saves against version 6 (a section per frame), on the data sets of bench/temporal.py.
#
#   bench/format_versions.sh [-o DIR] [--steps 100]
#
# Generates (unless DIR holds them) the tornado, the slow tornado (--time-scale 0.1), the still
# tornado, the moving Gaussians, the heating room and the turbulence, 32³ × STEPS, and encodes each
# with `--reproducible` in versions 6 and 7 (DE, rate modes, e_th 5 %, GOF 16; the tornado and the
# slow tornado also at GOF 100), verifies every version-7 file against its input, and prints one
# row per file pair (bytes, bytes saved, in % and per frame) and a one-line summary. Outputs in
# DIR (default out/formats), the table in formats.txt.
# FUNCVOL=path overrides the binary (default build/funcvol).
set -euo pipefail
trap 'echo "format_versions.sh: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
source "$(dirname "$0")/common.sh"
out=$root/out/formats steps=100
while [[ $# -gt 0 ]]; do
  case $1 in
    -o | --output) need_value "$@"; out=$2; shift 2 ;;
    --steps) need_value "$@"; positive_int "$1" "$2"; steps=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -x $fv ]] || die "$fv: not found or not executable; build with 'ninja -C build' or set FUNCVOL"
mkdir -p "$out"
table=$out/formats.txt
printf "%-11s %4s %9s %9s %7s %6s %9s\n" data gof v6 v7 saved "%" B/frame | tee "$table"
total6=0 total7=0
for spec in "tornado tornado max 16" "slow tornado max 16 --time-scale 0.1" \
            "still tornado max 16 --time-scale 0" "gaussians gaussians max 16" \
            "heating heating range 16" "turbulence turbulence max 16" \
            "tornado tornado max 100" "slow tornado max 100 --time-scale 0.1"; do
  read -r name generator normalize gof extra <<< "$spec"
  # shellcheck disable=SC2086  # extra: the generator's flags, split on purpose
  [[ -f $out/$name/series.json ]] ||
    "$fv" gen "$generator" --size 32 --steps "$steps" $extra -o "$out/$name" --force > /dev/null
  declare -A bytes=()
  for v in 6 7; do
    f=$out/${name}_gof${gof}_v$v.fvol
    "$fv" encode "$out/$name" -o "$f" --normalize "$normalize" --error 0.05 --gof "$gof" \
      --format-version "$v" --reproducible --force > /dev/null
    bytes[$v]=$(stat -c %s "$f")
  done
  "$fv" verify "$out/${name}_gof${gof}_v7.fvol" "$out/$name" > /dev/null
  total6=$((total6 + bytes[6])) total7=$((total7 + bytes[7]))
  awk -v n="$name" -v g="$gof" -v a="${bytes[6]}" -v b="${bytes[7]}" -v s="$steps" \
    'BEGIN { printf "%-11s %4s %9d %9d %7d %6.1f %9.1f\n", n, g, a, b, a - b, 100 * (a - b) / a, (a - b) / s }' |
    tee -a "$table"
done
awk -v a="$total6" -v b="$total7" 'BEGIN { printf "format_versions: 8 encodings, version 7 %d bytes against version 6 %d (%.1f %% fewer), every version-7 file verified\n", b, a, 100 * (a - b) / a }' |
  tee -a "$table"
