#!/usr/bin/env bash
# What a newer format version saves against an older one on the data sets of bench/temporal.py:
# by default version 9 (a P-frame's statistics as differences) against 7 (a section per group of
# frames); `--versions 6,7` measures what version 7 saved against 6 (a section per frame).
#
#   bench/format_versions.sh [-o DIR] [--steps 100] [--versions OLD,NEW]
#
# Generates (unless DIR holds them) the tornado, the slow tornado (--time-scale 0.1), the still
# tornado, the moving Gaussians, the heating room and the turbulence, 32³ × STEPS, and encodes each
# with `--reproducible` in both versions (DE, rate modes, e_th 5 %, GOF 16; the tornado and the
# slow tornado also at GOF 100), verifies every file of the newer version against its input, and
# prints one row per file pair (bytes, bytes saved, in % and per frame) and a one-line summary.
# Outputs in DIR (default out/formats), the table in formats.txt. The axis basis (version 8 holds
# the oriented basis only).
# FUNCVOL=path overrides the binary (default build/funcvol).
set -euo pipefail
trap 'echo "format_versions.sh: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
source "$(dirname "$0")/common.sh"
out=$root/out/formats steps=100 old=7 new=9
while [[ $# -gt 0 ]]; do
  case $1 in
    -o | --output) need_value "$@"; out=$2; shift 2 ;;
    --steps) need_value "$@"; positive_int "$1" "$2"; steps=$2; shift 2 ;;
    --versions)
      need_value "$@"
      # The axis basis: not 5 (weighted domains) or 8 (the oriented basis).
      [[ $2 =~ ^([34679]),([34679])$ && ${BASH_REMATCH[1]} -lt ${BASH_REMATCH[2]} ]] ||
        die "--versions: OLD,NEW of 3, 4, 6, 7 and 9, OLD < NEW, not '$2'"
      old=${BASH_REMATCH[1]} new=${BASH_REMATCH[2]}
      shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -x $fv ]] || die "$fv: not found or not executable; build with 'ninja -C build' or set FUNCVOL"
mkdir -p "$out"
table=$out/formats.txt
printf "%-11s %4s %9s %9s %7s %6s %9s\n" data gof "v$old" "v$new" saved "%" B/frame | tee "$table"
total_old=0 total_new=0
for spec in "tornado tornado max 16" "slow tornado max 16 --time-scale 0.1" \
            "still tornado max 16 --time-scale 0" "gaussians gaussians max 16" \
            "heating heating range 16" "turbulence turbulence max 16" \
            "tornado tornado max 100" "slow tornado max 100 --time-scale 0.1"; do
  read -r name generator normalize gof extra <<< "$spec"
  # shellcheck disable=SC2086  # extra: the generator's flags, split on purpose
  [[ -f $out/$name/series.json ]] ||
    "$fv" gen "$generator" --size 32 --steps "$steps" $extra -o "$out/$name" --force > /dev/null
  declare -A bytes=()
  for v in "$old" "$new"; do
    f=$out/${name}_gof${gof}_v$v.fvol
    "$fv" encode "$out/$name" -o "$f" --normalize "$normalize" --error 0.05 --gof "$gof" \
      --format-version "$v" --reproducible --force > /dev/null
    bytes[$v]=$(stat -c %s "$f")
  done
  "$fv" verify "$out/${name}_gof${gof}_v$new.fvol" "$out/$name" > /dev/null
  total_old=$((total_old + bytes[$old])) total_new=$((total_new + bytes[$new]))
  awk -v n="$name" -v g="$gof" -v a="${bytes[$old]}" -v b="${bytes[$new]}" -v s="$steps" \
    'BEGIN { printf "%-11s %4s %9d %9d %7d %6.1f %9.1f\n", n, g, a, b, a - b, 100 * (a - b) / a, (a - b) / s }' |
    tee -a "$table"
done
awk -v a="$total_old" -v b="$total_new" -v o="$old" -v n="$new" 'BEGIN { printf "format_versions: 8 encodings, version %d %d bytes against version %d %d (%.1f %% fewer), every version-%d file verified\n", n, b, o, a, 100 * (a - b) / a, n }' |
  tee -a "$table"
