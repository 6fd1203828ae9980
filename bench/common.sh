# Shared by the bench/*.sh scripts (sourced, not run): the project root, the funcvol binary, and
# the small argument-checking helpers. Messages name the calling script.
root=$(cd "$(dirname "$0")/.." && pwd)
fv=${FUNCVOL:-$root/build/funcvol}
usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; }
die() { echo "$(basename "$0"): error: $*" >&2; exit 2; }
need_value() { [[ $# -ge 2 && -n $2 ]] || die "$1 needs a value"; }
positive_int() { [[ $2 =~ ^[1-9][0-9]*$ ]] || die "$1 must be a positive integer, got '$2'"; }
