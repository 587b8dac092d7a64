#!/usr/bin/env bash
# Sweep throughput: a 200-case grid (KAA x KAR) of 0-1000 rpm spin-ups (dt 0.0005 s, the
# listing's case), with 1 thread, 2 threads and 2 MPI ranks x 1 thread, each run twice: one
# case at a time with the library's sin/cos (--batch 1: the sweep before the batch simulator),
# and batched (--batch 0) with the trigonometry asked. Prints cases/s, the parallel efficiency
# and the batched/one-at-a-time ratio.
# Usage: bash scripts/sweep_benchmark.sh [repetitions, default 3] [library|polynomial, default polynomial]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/benchmark_support.sh"
reps="${1:-3}"
trig="${2:-polynomial}"
cat > "$work/grid.toml" <<'TOML'
[case]
dt = 0.0005
print_interval = 10
rpm_final = 1000
axial_warp = 0.005
TRIG_LINE

[grid]
kaa = { from = 4000, to = 8500, step = 500 }
kar = { from = 10, to = 48, step = 2 }
TOML
sed "s/TRIG_LINE/trig = \"library\"/" "$work/grid.toml" > "$work/grid_library.toml"
sed "s/TRIG_LINE/trig = \"$trig\"/" "$work/grid.toml" > "$work/grid_batched.toml"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rate() {  # the sweep's own figure: "N cases computed in T s (R cases/s)"
  grep -o '([0-9.]* cases/s)' "$1" | tr -d '(' | awk '{print $1}'
}
declare -A results
for config in threads1 threads2 mpi2; do
  for mode in one batched; do
    if [ $mode = one ]; then study="$work/grid_library.toml" batch=1; else study="$work/grid_batched.toml" batch=0; fi
    for ((r = 0; r < reps; ++r)); do
      case $config in
        threads1) "$amcd" sweep --study "$study" --out "$work/out.csv" --threads 1 --batch $batch --no-plot >/dev/null 2>"$work/err" ;;
        threads2) "$amcd" sweep --study "$study" --out "$work/out.csv" --threads 2 --batch $batch --no-plot >/dev/null 2>"$work/err" ;;
        mpi2) mpirun -np 2 --oversubscribe "$amcd" sweep --study "$study" --out "$work/out.csv" --threads 1 --batch $batch --no-plot >/dev/null 2>"$work/err" ;;
      esac
      rate "$work/err" >> "$work/$config.$mode"
    done
    results[$config.$mode]="$(median < "$work/$config.$mode")"
  done
done
printf '200-case grid, 0-1000 rpm spin-ups, median of %s runs; one at a time (--batch 1, library sin/cos) and batched (--batch 0, %s sin/cos):\n' "$reps" "$trig"
for config in threads1 threads2 mpi2; do
  workers=1; [ "$config" = threads1 ] || workers=2
  awk -v name="$config" -v a="${results[$config.one]}" -v b="${results[$config.batched]}" \
      -v a1="${results[threads1.one]}" -v b1="${results[threads1.batched]}" -v w="$workers" \
    'BEGIN { printf "  %-9s one at a time %6.2f cases/s (efficiency %3.0f%%)  batched %6.2f cases/s (efficiency %3.0f%%)  batched/one %.2fx\n", name, a, 100 * a / a1 / w, b, 100 * b / b1 / w, b / a }'
done
