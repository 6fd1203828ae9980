#!/usr/bin/env bash
# Paper Figs. 8c and 9 on the tornado: total functions against GOF, and functions, RMS error
# and encoding time against e_th.
#
#   bench/sweeps.sh [--size 32] [--steps 100] [-o DIR] [--threads N]
#                   [--gofs 4,8,...] [--eths 0.02,...] [--only gof|eth]
#
# GOF sweep: --temporal de at GOF 4, 8, 12, 16, 20, 24, 28, 32 (e_th 0.05, α 0.6).
# e_th sweep: --temporal de (GOF 16) and --temporal ie at e_th 0.02, 0.03, 0.05, 0.08, 0.1.
# All with --normalize max. Each encoding writes DIR/stats/de_gofNN.csv or
# DIR/stats/{de,ie}_ethX.csv; scripts/report reads the swept value and the series from
# those names and draws DIR/gof_sweep.png and DIR/eth_sweep.png, and the tables it prints
# are kept in DIR/gof_sweep.txt and DIR/eth_sweep.txt. Default DIR: out/sweeps.
#
# Slow: 8 + 10 encodings, the IE ones the slowest (a DE encode of 32³ × 100 is ~40 s on
# 2 cores). Use --size/--steps to shorten, e.g. --size 24 --steps 40; GOFs larger than
# --steps are still run (they give one I-frame). Times are printed, never asserted on.
# A step over e_th is reported by the encoder as a warning and in the tables; the sweep
# goes on. FUNCVOL=path overrides the binary (default build/funcvol).
set -euo pipefail
trap 'echo "sweeps.sh: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
source "$(dirname "$0")/common.sh"
size=32 steps=100 out=$root/out/sweeps threads=0 only=""
gofs=4,8,12,16,20,24,28,32
eths=0.02,0.03,0.05,0.08,0.1

while [[ $# -gt 0 ]]; do
  case $1 in
    --size) need_value "$@"; positive_int "$1" "$2"; size=$2; shift 2 ;;
    --steps) need_value "$@"; positive_int "$1" "$2"; steps=$2; shift 2 ;;
    -o | --output) need_value "$@"; out=$2; shift 2 ;;
    --threads) need_value "$@"; [[ $2 =~ ^[0-9]+$ ]] || die "--threads must be an integer"
      threads=$2; shift 2 ;;
    --gofs) need_value "$@"; [[ $2 =~ ^[1-9][0-9]*(,[1-9][0-9]*)*$ ]] ||
      die "--gofs must be a comma-separated list of positive integers, got '$2'"
      gofs=$2; shift 2 ;;
    --eths) need_value "$@"; [[ $2 =~ ^0?\.[0-9]+(,0?\.[0-9]+)*$ ]] ||
      die "--eths must be a comma-separated list of fractions below 1 (0.05), got '$2'"
      eths=$2; shift 2 ;;
    --only) need_value "$@"; [[ $2 == gof || $2 == eth ]] || die "--only takes gof or eth"
      only=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -x $fv ]] || die "$fv: not found or not executable; build with 'ninja -C build' or set FUNCVOL"
[[ -x /usr/bin/python3 ]] || die "/usr/bin/python3 is missing (scripts/report needs it)"

log() { echo "sweeps.sh: $*" >&2; }
mkdir -p "$out/stats" "$out/fvol"
title="tornado ${size}³ × $steps steps"

log "generating the tornado, ${size}^3 points x $steps steps, into $out/tornado"
rm -rf "$out/tornado"
"$fv" gen tornado --size "$size" --steps "$steps" -o "$out/tornado" >/dev/null

# encode NAME ARGS...: one encoding into fvol/NAME.fvol and stats/NAME.csv. An encoder that
# exits non-zero after writing both (a step over e_th) is a data point, not a crash.
encode() {
  local name=$1 rc=0 line
  shift
  rm -f "$out/fvol/$name.fvol" "$out/stats/$name.csv"  # no stale results if encode dies
  line=$("$fv" encode "$out/tornado" -o "$out/fvol/$name.fvol" --normalize max \
    --stats "$out/stats/$name.csv" --force --threads "$threads" "$@") || rc=$?
  [[ -f $out/stats/$name.csv && -n $line ]] ||
    { echo "sweeps.sh: error: funcvol encode $* failed (exit $rc)" >&2; exit 1; }
  if ((rc)); then line+=" (exit $rc: some step over e_th)"; fi
  log "  $name: $line"
}

started=$SECONDS
if [[ $only != eth ]]; then
  log "GOF sweep (DE, e_th 0.05): $gofs"
  gof_files=()
  for gof in ${gofs//,/ }; do
    name=$(printf 'de_gof%02d' "$gof")
    encode "$name" --temporal de --gof "$gof" --error 0.05
    gof_files+=("$out/stats/$name.csv")
  done
  /usr/bin/python3 "$root/scripts/report" --gof-sweep "${gof_files[@]}" --title "$title" \
    -o "$out" | tee "$out/gof_sweep.txt"
fi
if [[ $only != gof ]]; then
  log "e_th sweep (DE GOF 16 and IE): $eths"
  eth_files=()
  for mode in de ie; do
    for eth in ${eths//,/ }; do
      name="${mode}_eth$eth"
      encode "$name" --temporal "$mode" --error "$eth"
      eth_files+=("$out/stats/$name.csv")
    done
  done
  /usr/bin/python3 "$root/scripts/report" --eth-sweep "${eth_files[@]}" --title "$title" \
    -o "$out" | tee "$out/eth_sweep.txt"
fi
log "done in $(( SECONDS - started )) s; figures and tables in $out"
