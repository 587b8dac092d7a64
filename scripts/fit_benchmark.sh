#!/usr/bin/env bash
# Warp-fit wall time on the interval-table case of the tests (tests/optimize/warp_fit_test.cpp,
# IntervalFit): a 300 -> 700 rpm spin-up, dt 0.001 s, print interval 2 s, GPPP and GPRMS with 2%
# noise from a true axial warp of 0.006 in, fitted from 0.005 in. Prints the median wall time
# of `amcd fit-warp` and the fitted amplitude; with a second amcd binary (an older build), the
# two alternate run by run and the ratio is printed.
# Usage: bash scripts/fit_benchmark.sh [repetitions, default 5] [other amcd binary]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/benchmark_support.sh"
reps="${1:-5}"
other="${2:-}"
"$amcd" synth-data --dt 0.001 --print-interval 2 --rpm-initial 300 --rpm-final 700 --axial-warp 0.006 \
  --noise-relative 0.02 --seed 11 --out "$work/data.csv" >/dev/null
fit() {  # binary, json: prints the wall time in seconds
  wall_seconds "$1" fit-warp --data "$work/data.csv" --dt 0.001 --columns GPPP,GPRMS --noise-relative 0.02 \
    --axial-warp 0.005 --json "$2"
}
value() { python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(j['axial_warp'], j['evaluations'])" "$1"; }
for ((r = 0; r < reps; ++r)); do
  fit "$amcd" "$work/this.json" >> "$work/this"
  [ -z "$other" ] || fit "$other" "$work/other.json" >> "$work/other"
done
this_time="$(median < "$work/this")"
printf 'fit-warp, 300 -> 700 rpm interval table, median of %s: %s s (axial_warp, simulations: %s)\n' \
  "$reps" "$this_time" "$(value "$work/this.json")"
if [ -n "$other" ]; then
  other_time="$(median < "$work/other")"
  printf '  %s: %s s (axial_warp, simulations: %s); speed-up %s\n' "$other" "$other_time" "$(value "$work/other.json")" \
    "$(awk -v a="$other_time" -v b="$this_time" 'BEGIN { printf "%.2fx", a / b }')"
fi
