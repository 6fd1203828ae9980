#!/usr/bin/env bash
# Which basis makes the smaller file at equal e_th: axis (H1, the default) against oriented (L2,
# its best norm on the tornado), each in the default format (9), on the three built-in data sets;
# and what the default saves the oriented basis against version 7 (version 8's steps, then 9's
# statistics as differences).
#
#   bench/bases.sh [-o DIR] [--error 0.05]
#
# Encodes, with DE and --normalize max: the tornado 32³ × 100, the turbulence 32³ × 20 and the
# moving Gaussians 32³ × 20, each with both bases and the oriented one again in version 7;
# verifies every file against its input; prints one row per file (format version, functions,
# bytes, file bytes per function, function-stream bytes per function as `info` counts them,
# encode seconds, worst e_max) and a one-line summary. Outputs in DIR (default out/bases): the
# inputs, the .fvol files, bases.txt.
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
printf "%-11s %-9s %3s %9s %9s %8s %8s %8s %10s\n" data basis v functions bytes B/fn fn_B/fn s emax | tee "$table"
wins=0 total=0 v7_total=0 default_total=0
for spec in "tornado 100" "turbulence 20" "gaussians 20"; do
  read -r data steps <<< "$spec"
  [[ -f $out/$data/series.json ]] || "$fv" gen "$data" --size 32 --steps "$steps" -o "$out/$data" --force > /dev/null
  declare -A bytes=()
  # The oriented basis in the default version (9) and in version 7 (its steps before 8).
  for variant in "axis h1 default" "oriented l2 7" "oriented l2 default"; do
    read -r basis norm version <<< "$variant"
    f=$out/${data}_${basis}_v$version.fvol
    flags=()
    [[ $version != default ]] && flags=(--format-version "$version")
    line=$("$fv" encode "$out/$data" -o "$f" --normalize max --error "$error" --basis "$basis" \
      --norm "$norm" "${flags[@]}" --force | tail -1)
    "$fv" verify "$f" "$out/$data" > /dev/null
    written=$("$fv" info --json "$f" | /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["format_version"])')
    # Bytes of the function streams per function, as `info` counts them.
    per_fn=$("$fv" info "$f" | sed -n 's/^functions: [0-9]* bytes, \([0-9.]*\) per function.*/\1/p')
    fns=$(sed -n 's/.*functions=\([0-9]*\).*/\1/p' <<< "$line")
    b=$(sed -n 's/.* bytes=\([0-9]*\).*/\1/p' <<< "$line")
    s=$(sed -n 's/.* s=\([0-9.]*\).*/\1/p' <<< "$line")
    e=$(sed -n 's/.* emax=\([0-9.e-]*\).*/\1/p' <<< "$line")
    bytes[$basis$version]=$b
    printf "%-11s %-9s %3s %9d %9d %8.2f %8s %8s %10s\n" "$data" "$basis" "$written" "$fns" "$b" \
      "$(awk -v b="$b" -v n="$fns" 'BEGIN { print b / (n > 0 ? n : 1) }')" "$per_fn" "$s" "$e" |
      tee -a "$table"
  done
  total=$((total + 1))
  (( ${bytes[axisdefault]} <= ${bytes[orienteddefault]} )) && wins=$((wins + 1))
  v7_total=$((v7_total + bytes[oriented7])) default_total=$((default_total + bytes[orienteddefault]))
done
awk -v w="$wins" -v t="$total" -v e="$error" -v a="$v7_total" -v b="$default_total" \
  'BEGIN { printf "bases: axis is smaller on %d of %d data sets (e_th %s, verify ok on every file); oriented in the default version %d bytes against version 7 %d (%.1f %% fewer)\n", w, t, e, b, a, 100 * (a - b) / a }' |
  tee -a "$table"
