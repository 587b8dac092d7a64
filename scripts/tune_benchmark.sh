#!/usr/bin/env bash
# Tuning wall time on the acceptance case of the tuning tests: `amcd tune --tune kaa,kar
# --objective gprms --max-evaluations 200` (the spin-up through the critical speed, 2 threads).
# Prints the median wall time and the tuned GPRMS; with a second amcd binary (an older build),
# the two alternate run by run and the ratio is printed. Extra arguments go to both runs.
# Usage: bash scripts/tune_benchmark.sh [repetitions, default 3] [other amcd binary or -] [tune options...]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/benchmark_support.sh"
reps="${1:-3}"
other="${2:--}"
shift $(( $# < 2 ? $# : 2 ))
tune() {  # binary, json, options: prints the wall time in seconds
  wall_seconds "$1" tune --tune kaa,kar --objective gprms --max-evaluations 200 --threads 2 --quiet --json "$2" "${@:3}"
}
summary() {
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); t=j['metrics']['tuned']
print('GPRMS %r in, KAA %.6g, KAR %.6g, %s, %d evaluations' % (t['gprms'], j['tuned']['kaa'], j['tuned']['kar'], j['algorithm'], j['evaluations']))" "$1"
}
for ((r = 0; r < reps; ++r)); do
  tune "$amcd" "$work/this.json" "$@" >> "$work/this"
  [ "$other" = - ] || tune "$other" "$work/other.json" >> "$work/other"
done
this_time="$(median < "$work/this")"
printf 'tune kaa,kar, gprms, 200 evaluations, 2 threads, median of %s: %s s (%s)\n' "$reps" "$this_time" "$(summary "$work/this.json")"
if [ "$other" != - ]; then
  other_time="$(median < "$work/other")"
  printf '  %s: %s s (%s); speed-up %s\n' "$other" "$other_time" "$(summary "$work/other.json")" \
    "$(awk -v a="$other_time" -v b="$this_time" 'BEGIN { printf "%.2fx", a / b }')"
fi
