#!/usr/bin/env bash
# Sweep throughput: a 200-case grid (KAA x KAR) of 0-1000 rpm spin-ups (dt 0.0005 s, the
# listing's case), with 1 thread, 2 threads and 2 MPI ranks x 1 thread. Prints cases/s and
# the parallel efficiency. Usage: bash scripts/sweep_benchmark.sh [repetitions, default 3]
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
amcd="$top/build/apps/amcd"
[ -x "$amcd" ] || bash "$top/scripts/setup.sh"
reps="${1:-3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cat > "$work/grid.toml" <<'TOML'
[case]
dt = 0.0005
print_interval = 10
rpm_final = 1000
axial_warp = 0.005

[grid]
kaa = { from = 4000, to = 8500, step = 500 }
kar = { from = 10, to = 48, step = 2 }
TOML
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rate() {  # the sweep's own figure: "N cases computed in T s (R cases/s)"
  grep -o '([0-9.]* cases/s)' "$1" | tr -d '(' | awk '{print $1}'
}
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
declare -A results
for config in threads1 threads2 mpi2; do
  for ((r = 0; r < reps; ++r)); do
    case $config in
      threads1) "$amcd" sweep --study "$work/grid.toml" --out "$work/out.csv" --threads 1 --no-plot >/dev/null 2>"$work/err" ;;
      threads2) "$amcd" sweep --study "$work/grid.toml" --out "$work/out.csv" --threads 2 --no-plot >/dev/null 2>"$work/err" ;;
      mpi2) mpirun -np 2 --oversubscribe "$amcd" sweep --study "$work/grid.toml" --out "$work/out.csv" --threads 1 --no-plot >/dev/null 2>"$work/err" ;;
    esac
    rate "$work/err" >> "$work/$config"
  done
  results[$config]="$(median < "$work/$config")"
done
one="${results[threads1]}"
printf '200-case grid, 0-1000 rpm spin-ups, median of %s runs:\n' "$reps"
for config in threads1 threads2 mpi2; do
  workers=1; [ "$config" = threads1 ] || workers=2
  awk -v name="$config" -v r="${results[$config]}" -v one="$one" -v w="$workers" \
    'BEGIN { printf "  %-9s %7.2f cases/s  speed-up %.2f  efficiency %.0f%%\n", name, r, r / one, 100 * r / one / w }'
done
