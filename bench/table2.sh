#!/usr/bin/env bash
# Paper Table 2: octree against BSP tree over the function supports, summed over all steps —
# hierarchical cells and functions stored on the GPU (with duplicates) — plus packed texture
# bytes and points evaluated per second, hierarchical against brute force.
#
#   bench/table2.sh [-o DIR] [--large-size 128] [--large-steps 8] [--max-per-cell 32]
#                   [--max-level 6] [--threads N]
#
# Data sets: the paper's tornado (32³ × 100, DE, --normalize max) and a larger tornado
# (large-size³ × large-steps, default 128³ × 8 = 2.1 M points per step), both generated and
# encoded into DIR (default out/table2) unless the .fvol files are already there. The paper's
# row is its vortex data (128³ × 80, 80 steps): octree 26,533 cells / 1,816,677 functions, BSP
# 11,182 / 932,696 (1.95× fewer). Evaluation rates come from build/bench/bench_hierarchy on steps
# 0 and 16 or the last step (a lattice of 64 points per side over the domain).
#
# Times are printed, never asserted on. Exit status: 0 when every tool ran; non-zero on bad
# arguments, a failing tool, or a hierarchical evaluation that differs from brute force.
# FUNCVOL=path overrides the binary (default build/funcvol).
set -euo pipefail
trap 'echo "table2.sh: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
source "$(dirname "$0")/common.sh"
out=$root/out/table2 large_size=128 large_steps=8 max_per_cell=32 max_level=6 threads=0
while [[ $# -gt 0 ]]; do
  case $1 in
    -o | --output) need_value "$@"; out=$2; shift 2 ;;
    --large-size) need_value "$@"; positive_int "$1" "$2"; large_size=$2; shift 2 ;;
    --large-steps) need_value "$@"; positive_int "$1" "$2"; large_steps=$2; shift 2 ;;
    --max-per-cell) need_value "$@"; positive_int "$1" "$2"; max_per_cell=$2; shift 2 ;;
    --max-level) need_value "$@"; [[ $2 =~ ^[0-9]+$ ]] || die "--max-level must be an integer"
      max_level=$2; shift 2 ;;
    --threads) need_value "$@"; [[ $2 =~ ^[0-9]+$ ]] || die "--threads must be an integer"
      threads=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
bench=$(dirname "$fv")/bench/bench_hierarchy
[[ -x $fv ]] || die "$fv: not found or not executable; build with 'ninja -C build' or set FUNCVOL"
[[ -x $bench ]] || die "$bench: not found; build the benchmarks (FUNCVOL_BUILD_BENCH=ON)"
[[ -x /usr/bin/python3 ]] || die "/usr/bin/python3 is missing"
mkdir -p "$out"

encode() {  # name size steps
  local name=$1 size=$2 steps=$3
  if [[ ! -f $out/$name.fvol ]]; then
    echo "== generating and encoding $name ($size³ × $steps, DE, --normalize max)"
    rm -rf "$out/$name"
    "$fv" --threads "$threads" gen tornado --size "$size" --steps "$steps" -o "$out/$name" >/dev/null
    "$fv" --threads "$threads" encode "$out/$name" -o "$out/$name.fvol" --normalize max
  fi
}
encode tornado 32 100
encode "tornado$large_size" "$large_size" "$large_steps"

opts=(--max-per-cell "$max_per_cell" --max-level "$max_level")
for name in tornado "tornado$large_size"; do
  for type in octree bsp; do
    "$fv" hierarchy "$out/$name.fvol" --all --type "$type" "${opts[@]}" --json >"$out/${name}_$type.json"
  done
done

{
  echo "Paper Table 2 analog: octree vs BSP over all steps (M_max $max_per_cell, L_max $max_level)"
  /usr/bin/python3 - "$out" tornado "tornado$large_size" <<'EOF'
import json, sys
out, names = sys.argv[1], sys.argv[2:]
print(f"{'data set':<34} {'type':<7} {'steps':>5} {'functions':>10} {'cells':>9} {'stored':>11} "
      f"{'max':>5} {'mean':>7} {'texture MB':>11}")
print(f"{'paper: vortex 128³ × 80':<34} {'octree':<7} {80:>5} {'':>10} {26533:>9,} {1816677:>11,}")
print(f"{'paper: vortex 128³ × 80':<34} {'bsp':<7} {80:>5} {'':>10} {11182:>9,} {932696:>11,}")
print(f"{'':<34} paper: BSP stores {1816677/932696:.2f}× fewer functions, {26533/11182:.2f}× fewer cells")
for name in names:
    rows = {t: json.load(open(f"{out}/{name}_{t}.json")) for t in ("octree", "bsp")}
    for t, j in rows.items():
        print(f"{'ours: ' + name + ' (DE)':<34} {t:<7} {j['steps']:>5} {j['functions']:>10,} "
              f"{j['cells']:>9,} {j['functions_stored']:>11,} {j['max_per_cell']:>5} "
              f"{j['mean_per_cell']:>7.2f} {j['texture_bytes'] / 1e6:>11.2f}")
    o, b = rows["octree"], rows["bsp"]
    print(f"{'':<34} ours: BSP stores {o['functions_stored'] / b['functions_stored']:.2f}× fewer "
          f"functions, {o['cells'] / b['cells']:.2f}× fewer cells")
EOF
  echo
  echo "Evaluation, points per second (bench_hierarchy, 64³ lattice over the domain):"
  "$bench" "$out/tornado.fvol" --steps 0,16,69 --lattice 64 --threads "$threads" "${opts[@]}"
  last=$((large_steps - 1))
  "$bench" "$out/tornado$large_size.fvol" --steps "0,$last" --lattice 64 --threads "$threads" "${opts[@]}"
  echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$out/table2.txt"
