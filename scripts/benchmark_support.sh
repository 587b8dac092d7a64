# Sourced by scripts/*_benchmark.sh: sets `top` (the project) and `amcd` (building it with
# scripts/setup.sh if it is missing), `work` (a temporary folder removed on exit), and defines
# median (of numbers on stdin, one per line) and wall_seconds (runs a command quietly and
# prints its wall time in seconds).
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
amcd="$top/build/apps/amcd"
[ -x "$amcd" ] || bash "$top/scripts/setup.sh"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
wall_seconds() {
  local start end
  start=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f\n", b - a }'
}
