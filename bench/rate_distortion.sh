#!/usr/bin/env bash
# Bytes against max error: funcvol (the default format) and Debian's zfp CLI on the same tornado.
#
#   bench/rate_distortion.sh [--size 32] [--steps 100] [-o DIR] [--errors "0.005 0.01 0.02 0.05 0.1"]
#
# Generates the tornado (size³ × steps), encodes it with funcvol at each e_th (DE, --normalize
# max) and reads each file's max absolute error back from `funcvol info --json` (e_max × scale of
# every step, the encoder's measurement on every point, which `verify` checks). For each it then
# runs zfp on the same values as one 4D float32 array in fixed-accuracy mode, tightening the
# tolerance (halving, then bisecting) until zfp's own max error (`zfp -s`: maxe) is at most
# ours, and keeps the smallest such stream. Prints one row per e_th and a one-line summary, and
# draws DIR/rate_distortion.png (bytes against max error, both codecs, log axes).
#
# Outputs in DIR (default out/rate_distortion): tornado/, e*.fvol, all.raw (the 4D array),
# rate_distortion.txt (the table as printed), rate_distortion.png. Exit status 0 when every
# encoding ran; non-zero on bad arguments or when a tool fails. FUNCVOL=path overrides the binary.
set -euo pipefail
trap 'echo "rate_distortion.sh: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
source "$(dirname "$0")/common.sh"
size=32 steps=100 out=$root/out/rate_distortion errors="0.005 0.01 0.02 0.05 0.1"
while [[ $# -gt 0 ]]; do
  case $1 in
    --size) need_value "$@"; positive_int "$1" "$2"; size=$2; shift 2 ;;
    --steps) need_value "$@"; positive_int "$1" "$2"; steps=$2; shift 2 ;;
    -o | --output) need_value "$@"; out=$2; shift 2 ;;
    --errors) need_value "$@"; errors=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -x $fv ]] || die "$fv: not found or not executable; build with 'ninja -C build' or set FUNCVOL"
command -v zfp > /dev/null || die "zfp is missing (Debian package zfp; scripts/install-deps)"
[[ -x /usr/bin/python3 ]] || die "/usr/bin/python3 is missing (the plot needs matplotlib)"
mkdir -p "$out"
if [[ ! -f $out/tornado/series.json ]]; then
  "$fv" gen tornado --size "$size" --steps "$steps" -o "$out/tornado" --force > /dev/null
fi
cat "$out"/tornado/*.f32 > "$out/all.raw"
dims="$size $size $size $steps"

# Our max |f̂ − f| in data units, from the file (every step's e_max in its own scale).
max_abs_error() {
  "$fv" info "$1" --json | /usr/bin/python3 -c '
import json, sys
j = json.load(sys.stdin)
print(repr(max(f["e_max"] * f["scale"] for f in j["frames"])))'
}
# zfp at tolerance $1: "bytes maxe"
zfp_at() {
  zfp -f -4 $dims -a "$1" -i "$out/all.raw" -z "$out/z.zfp" -s 2>&1 |
    sed -n 's/.* zfp=\([0-9]*\) .* maxe=\([^ ]*\) .*/\1 \2/p'
}
# The smallest zfp stream whose max error is at most $1.
zfp_matching() {
  /usr/bin/python3 - "$1" <<'PY' 3>&1
import subprocess, sys, os
target = float(sys.argv[1])
def run(tol):
    out = subprocess.run(["bash", "-c", f"zfp_at {tol!r}"], capture_output=True, text=True,
                         env=os.environ).stdout.split()
    return int(out[0]), float(out[1])
tol = 4 * target
b, e = run(tol)
while e > target:
    tol /= 2
    b, e = run(tol)
lo, hi, best = tol, 2 * tol, (b, e, tol)   # lo passes; hi = the last that failed (or untried)
for _ in range(8):
    mid = (lo + hi) / 2
    bm, em = run(mid)
    if em <= target:
        lo, best = mid, min(best, (bm, em, mid))
    else:
        hi = mid
print(*best)
PY
}
export -f zfp_at
export out dims

table=$out/rate_distortion.txt
printf "%-7s %10s %12s %10s %12s %12s %8s\n" e_th funcvol_B funcvol_maxe zfp_B zfp_maxe zfp_tol zfp/ours | tee "$table"
rows=()
for e in $errors; do
  f=$out/e$e.fvol
  line=$("$fv" encode "$out/tornado" -o "$f" --normalize max --error "$e" --force | tail -1)
  bytes=$(stat -c %s "$f")
  ours=$(max_abs_error "$f")
  read -r zb ze zt < <(zfp_matching "$ours")
  ratio=$(/usr/bin/python3 -c "print(f'{$zb / $bytes:.2f}')")
  printf "%-7s %10d %12.5g %10d %12.5g %12.4g %8s\n" "$e" "$bytes" "$ours" "$zb" "$ze" "$zt" "$ratio" | tee -a "$table"
  rows+=("$e $bytes $ours $zb $ze")
  echo "  funcvol: $line" >> "$table"
done
printf "%s\n" "${rows[@]}" > "$out/rate_distortion.dat"
version=$("$fv" info --json "$f" | /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["format_version"])')
/usr/bin/python3 "$root/bench/plot_rate_distortion.py" "$out/rate_distortion.dat" \
  "$out/rate_distortion.png" "tornado ${size}³ × ${steps}" "$version"
awk 'NR > 1 && $1 !~ /funcvol:/ && NF == 7 { if (min == "" || $7 < min) min = $7; n++ }
     END { printf "rate_distortion: %d error levels, zfp needs %.2f× our bytes or more (smallest ratio)\n", n, min }' "$table" | tee -a "$table"
