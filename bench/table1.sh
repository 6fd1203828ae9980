#!/usr/bin/env bash
# Paper Table 1, tornado row: independent (IE) against time-dependent (DE) encoding.
#
#   bench/table1.sh [--size 32] [--steps 100] [-o DIR] [--threads N]
#
# Generates the tornado (size³ points × steps, default the paper's 32³ × 100), encodes it
# with --temporal ie and --temporal de (--normalize max, e_th 0.05, GOF 16, α 0.6), checks
# every step against e_th twice (the encoder's met_threshold column and `funcvol verify`,
# which recomputes the errors from the file), prints our numbers beside the paper's and
# draws the IE-vs-DE figures (paper Figs. 10a/10b) with scripts/report.
#
# Outputs in DIR (default out/table1): tornado/ (input), tornado_ie.fvol, tornado_de.fvol,
# stats_ie.csv, stats_de.csv, load_{ie,de}.txt (load average every 5 s), table1.txt (the table as printed), functions_rms.png,
# seconds.png, cumulative.png. Storage is the .fvol file size in MB = 10^6 bytes (the
# paper's 0.75 MB are 26,840 functions × 7 floats × 4 bytes). Encode time is the encoder's
# own `s=` (wall clock of the encoding, reading the input included).
#
# Times are printed, never asserted on. Exit status: 0 when both encodings ran, whatever
# the numbers; non-zero on bad arguments or when a tool fails to produce its output.
# FUNCVOL=path overrides the binary (default build/funcvol).
set -euo pipefail
trap 'echo "table1.sh: error: line $LINENO: $BASH_COMMAND failed" >&2' ERR
source "$(dirname "$0")/common.sh"
size=32 steps=100 out=$root/out/table1 threads=0

while [[ $# -gt 0 ]]; do
  case $1 in
    --size) need_value "$@"; positive_int "$1" "$2"; size=$2; shift 2 ;;
    --steps) need_value "$@"; positive_int "$1" "$2"; steps=$2; shift 2 ;;
    -o | --output) need_value "$@"; out=$2; shift 2 ;;
    --threads) need_value "$@"; [[ $2 =~ ^[0-9]+$ ]] || die "--threads must be an integer"
      threads=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -x $fv ]] || die "$fv: not found or not executable; build with 'ninja -C build' or set FUNCVOL"
[[ -x /usr/bin/python3 ]] || die "/usr/bin/python3 is missing (scripts/report needs it)"

e_th=0.05
mkdir -p "$out"
log() { echo "table1.sh: $*" >&2; }

log "generating the tornado, ${size}^3 points x $steps steps, into $out/tornado"
rm -rf "$out/tornado"
"$fv" gen tornado --size "$size" --steps "$steps" -o "$out/tornado" >/dev/null

# encode MODE: runs the encoder, keeps its summary line; a step over e_th makes the encoder
# exit non-zero after writing everything, which is a result to report, not a crash.
declare -A summary encode_rc load_peak
encode() {
  local mode=$1 rc=0 sampler
  rm -f "$out/tornado_$mode.fvol" "$out/stats_$mode.csv"  # no stale results if encode dies
  # the peak 1-min load average while encoding: above nproc means shared cores, inflated time
  ( while :; do cut -d' ' -f1 /proc/loadavg; sleep 5; done ) >"$out/load_$mode.txt" &
  sampler=$!
  log "encoding with --temporal $mode (e_th $e_th, --normalize max, threads $threads)"
  summary[$mode]=$("$fv" encode "$out/tornado" -o "$out/tornado_$mode.fvol" --normalize max \
    --temporal "$mode" --error "$e_th" --stats "$out/stats_$mode.csv" --force \
    --threads "$threads") || rc=$?
  encode_rc[$mode]=$rc
  kill "$sampler" 2>/dev/null || true
  wait "$sampler" 2>/dev/null || true
  load_peak[$mode]=$(sort -g "$out/load_$mode.txt" | tail -n 1)
  [[ -f $out/tornado_$mode.fvol && -f $out/stats_$mode.csv && -n ${summary[$mode]} ]] ||
    { echo "table1.sh: error: funcvol encode --temporal $mode failed (exit $rc)" >&2; exit 1; }
  log "  ${summary[$mode]}"
}
encode ie
encode de

field() { # field KEY "SUMMARY LINE" → value of KEY=value
  local word
  for word in $2; do [[ $word == "$1="* ]] && { echo "${word#*=}"; return; }; done
  echo "?"
}
# steps whose met_threshold column is not 1, from the stats CSV
missed() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "met_threshold") c = i; next }
           c && $c != 1 { n++ } END { if (!c) print "?"; else print n + 0 }' "$1"
}
declare -A functions bytes seconds missed_steps verified
for mode in ie de; do
  functions[$mode]=$(field functions "${summary[$mode]}")
  seconds[$mode]=$(field s "${summary[$mode]}")
  bytes[$mode]=$(stat -c %s "$out/tornado_$mode.fvol")
  missed_steps[$mode]=$(missed "$out/stats_$mode.csv")
  if verify_line=$("$fv" verify "$out/tornado_$mode.fvol" "$out/tornado" | tail -n 1); then
    verified[$mode]="ok"
  else
    verified[$mode]="FAILED"
  fi
  log "  verify $mode: $verify_line"
done
# input as the encoder counts it (the encoded field's samples, 4 bytes each)
input_bytes=$("$fv" info "$out/tornado_de.fvol" --json |
  awk -F'[:,]' '/"input_bytes"/ { gsub(/ /, "", $2); print $2; exit }')
[[ $input_bytes =~ ^[0-9]+$ ]] || input_bytes=$(( size * size * size * steps * 4 ))

commas() { # 26840 → 26,840
  local n=$1 s=""
  [[ $n =~ ^[0-9]+$ ]] || { echo "$n"; return; }
  while (( ${#n} > 3 )); do s=",${n: -3}$s"; n=${n:0:${#n}-3}; done
  echo "$n$s"
}
calc() { awk "BEGIN { printf \"$1\", $2 }"; }
hours() { calc "%.4f h" "$1 / 3600"; }
met_text() {
  local mode=$1
  if [[ ${missed_steps[$mode]} == 0 && ${verified[$mode]} == ok ]]; then
    echo "yes"
  else
    echo "NO (${missed_steps[$mode]} over, verify ${verified[$mode]})"
  fi
}
cpu=$(awk -F': ' '/^model name/ { print $2; exit }' /proc/cpuinfo)
[[ -n $cpu ]] || cpu=$(uname -m)
# DE's mode-3 I-frames encode the same data the same way as IE's steps there: their times
# should match, and a mismatch says one run shared the cores with something else.
same_frames=$(awk -F, '
  FNR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
  FILENAME ~ /stats_ie/ { s[$(col["step"])] = $(col["seconds"]); f[$(col["step"])] = $(col["new_functions"]); next }
  $(col["frame"]) == "I" && $(col["mode"]) == 3 {
    n++; de += $(col["seconds"]); ie += s[$(col["step"])]
    if (f[$(col["step"])] != $(col["new_functions"])) diff++
    steps = steps (n > 1 ? "," : "") $(col["step"]) }
  END { printf "%d I-frames (steps %s): IE %.1f s, DE %.1f s, IE/DE %.2f; functions %s", n, steps,
        ie, de, (de > 0 ? ie / de : 0), (diff ? "DIFFER" : "identical") }' \
  "$out/stats_ie.csv" "$out/stats_de.csv")
ratio_f=$(calc "%.2f" "${functions[ie]} / ${functions[de]}")
ratio_b=$(calc "%.2f" "${bytes[ie]} / ${bytes[de]}")
speedup=$(calc "%.2f" "${seconds[ie]} / ${seconds[de]}")

{
  echo "Table 1, tornado row: IE (every step an I-frame) vs DE (I/P-frames, GOF 16, alpha 0.6)"
  echo "e_th $e_th of each step's max (--normalize max); paper: tornado 32^3 x 100 steps"
  echo "ours: tornado ${size}^3 x $steps steps, $(nproc) cores ($cpu), --threads $threads"
  echo
  printf '%-26s %12s %12s %14s %14s\n' "" "paper IE" "paper DE" "ours IE" "ours DE"
  printf '%-26s %12s %12s %14s %14s\n' "time steps" 100 100 "$steps" "$steps"
  printf '%-26s %12s %12s %14s %14s\n' "input size (MB)" 88 88 \
    "$(calc %.2f "$input_bytes / 1e6")" "$(calc %.2f "$input_bytes / 1e6")"
  printf '%-26s %12s %12s %14s %14s\n' "number of functions" 26,840 6,442 \
    "$(commas "${functions[ie]}")" "$(commas "${functions[de]}")"
  printf '%-26s %12s %12s %14s %14s\n' "storage (MB)" 0.75 0.18 \
    "$(calc %.3f "${bytes[ie]} / 1e6")" "$(calc %.3f "${bytes[de]} / 1e6")"
  printf '%-26s %12s %12s %14s %14s\n' "encoding time" "6.2 h" "1.4 h" \
    "$(calc %.1f "${seconds[ie]}") s" "$(calc %.1f "${seconds[de]}") s"
  printf '%-26s %12s %12s %14s %14s\n' "  (in hours)" "" "" "$(hours "${seconds[ie]}")" \
    "$(hours "${seconds[de]}")"
  printf '%-26s %12s %12s %14s %14s\n' "peak load avg (1 min)" "" "" "${load_peak[ie]}" \
    "${load_peak[de]}"
  printf '%-26s %12s %12s %14s %14s\n' "every step met e_th" "-" "-" "$(met_text ie)" \
    "$(met_text de)"
  echo
  printf '%-26s %25s %29s\n' "" "paper" "ours"
  printf '%-26s %25s %29s\n' "IE/DE functions" "4.17x" "${ratio_f}x"
  printf '%-26s %25s %29s\n' "IE/DE storage" "4.17x" "${ratio_b}x"
  printf '%-26s %25s %29s\n' "DE speed-up over IE" "4.43x" "${speedup}x"
  printf '%-26s %25s %29s\n' "machine" "8 cores, Nehalem 2.5 GHz" "$(nproc) cores"
  echo "  ours: $cpu"
  echo "  (a peak load average well above $(nproc) during an encode means something else shared"
  echo "  the cores and that time is inflated; the per-step seconds in the stats show where)"
  echo "same work in both runs, DE's mode-3 I-frames against IE at those steps (timing check):"
  echo "  $same_frames"
  echo
  echo "met e_th: stats met_threshold column and 'funcvol verify' (errors recomputed from the"
  echo "file): IE ${missed_steps[ie]} steps over, verify ${verified[ie]}; DE ${missed_steps[de]} steps over, verify ${verified[de]}"
  echo "IE: ${summary[ie]}"
  echo "DE: ${summary[de]}"
} | tee "$out/table1.txt"

log "drawing the IE-vs-DE figures into $out"
/usr/bin/python3 "$root/scripts/report" "$out/stats_ie.csv" "$out/stats_de.csv" --labels IE,DE \
  --title "tornado ${size}³ × $steps steps, e_th $e_th" -o "$out" >&2
