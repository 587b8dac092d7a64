#!/usr/bin/env bash
# Throughput of the many-run jobs, in two pictures:
#   lanes.png: steps x cases per second of one core on golden case g2 (2,040,001 samples per
#     case) for the batch simulator at 1..16 lanes, with the library's and the polynomial sin/cos,
#     against simulate() one case after another (Google Benchmark, medians of 5, CPU time);
#   tune.png: the best feasible GPRMS against wall time (the candidates CSV's elapsed_s) of
#     `amcd tune --tune kaa,kar --objective gprms --max-evaluations 200` on 2 threads, the batched default
#     (halton+pattern, polynomial search) against direct-l+bobyqa one candidate at a time (the
#     default before the batched search), with each run's wall time in the legend.
# Usage (from anywhere): bash experiments/throughput/run.sh   (about 2 minutes on 2 cores)
# Writes, next to this script: lanes.csv, lanes.png, tune.csv (the runs' times and results),
# tune.png, and out/ (the benchmark's JSON, the two tunes' candidate histories and reports).
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
source "$here/../../scripts/experiment_env.sh"
bench="$root/build/bench/amcd_benchmarks"
[[ -x "$bench" ]] || { echo "run.sh: $bench is missing (build the project: scripts/setup.sh)" >&2; exit 1; }

out="$here/out"
mkdir -p "$out"
cd "$here"

"$bench" --benchmark_filter='BatchG2/.*/0/.*' --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_format=json > "$out/batch.json" 2>/dev/null
python3 - "$out/batch.json" <<'PY' > lanes.csv
import json, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
rate = {}
for b in runs:
    if b.get("aggregate_name") != "median":
        continue
    lanes, _, trig = (int(x) for x in b["run_name"].split("/")[1:4])
    rate[(lanes, trig)] = b["steps_cases_per_s"] / 1e6
print("lanes,library_M_steps_cases_per_s,polynomial_M_steps_cases_per_s,simulate_library,simulate_polynomial")
for lanes in (1, 2, 4, 8, 16):
    print(f"{lanes},{rate[(lanes, 0)]:.4g},{rate[(lanes, 1)]:.4g},{rate[(0, 0)]:.4g},{rate[(0, 1)]:.4g}")
PY

tune_run() {  # name, then tune options: writes out/NAME.csv and out/NAME.json, prints the wall time
  local name="$1" start end
  shift
  start=$(date +%s.%N)
  "$amcd" tune --tune kaa,kar --objective gprms --max-evaluations 200 --threads 2 --quiet \
    --csv "$out/$name.csv" --json "$out/$name.json" "$@" > "$out/$name.log"
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }'
}
batched_s=$(tune_run tune_batched)
sequential_s=$(tune_run tune_sequential --algorithm direct-l+bobyqa --search-trig library)
python3 - "$out" "$batched_s" "$sequential_s" <<'PY' > tune.csv
import csv, json, sys
out, times = sys.argv[1], {"tune_batched": sys.argv[2], "tune_sequential": sys.argv[3]}
print("run,algorithm,wall_s,evaluations,nonlinear_runs,runs_stopped_early,tuned_gprms_in,kaa,kar")
for name, wall in times.items():
    j = json.load(open(f"{out}/{name}.json"))
    print(f"{name},{j['algorithm']},{wall},{j['evaluations']},{j['nonlinear_runs']},{j['early_stop']['runs_stopped']},"
          f"{j['metrics']['tuned']['gprms']!r},{j['tuned']['kaa']:.6g},{j['tuned']['kar']:.6g}")
    # best feasible GPRMS so far against the evaluation count, for the plot
    rows = [r for r in csv.DictReader(l for l in open(f"{out}/{name}.csv") if not l.startswith("#"))]
    rows.sort(key=lambda r: int(r["evaluation"]))
    best = None
    with open(f"{out}/{name}_best.dat", "w") as f:
        f.write("# elapsed_s best_feasible_gprms_in evaluation\n")
        for r in rows:
            if r["feasible"] == "1":
                g = float(r["gprms"])
                best = g if best is None else min(best, g)
            if best is not None:
                f.write(f"{r['elapsed_s']} {best!r} {r['evaluation']}\n")
PY

batched_label="halton+pattern (batched, 4 lanes x 2 threads, polynomial search): ${batched_s} s"
sequential_label="direct-l+bobyqa (one candidate at a time, 2 threads): ${sequential_s} s"
gnuplot <<GP
set terminal pngcairo size 900,560 font "Sans,11"
set datafile separator ","
set output "lanes.png"
set title "Batch simulator throughput on one core, golden case g2 (AB2, dt 0.5 ms, 0 to 1000 rpm)"
set xlabel "lanes (cases in lock-step in one thread)"
set ylabel "steps x cases per second of CPU time (millions)"
set logscale x 2
set xrange [0.8:20]
set yrange [0:30]
set key top left box opaque
set grid
plot "lanes.csv" skip 1 using 1:3 with linespoints lw 2 pt 7 title "batch, polynomial sin/cos", \
     "" skip 1 using 1:2 with linespoints lw 2 pt 5 title "batch, library sin/cos (bit-identical to the listing)", \
     "" skip 1 using 1:4 with lines dt 2 lw 2 title "simulate() one case after another (library)", \
     "" skip 1 using 1:(2.5*\$4) with lines dt 3 lw 1 lc rgb "gray40" title "target: 2.5 x simulate()"
set output "tune.png"
unset logscale x
set datafile separator whitespace
set title "amcd tune --tune kaa,kar --objective gprms --max-evaluations 200 (2 threads)"
set xlabel "wall time since the search started (s)"
set ylabel "best feasible GPRMS so far (in)"
set format y "%.4f"
set xrange [0:*]
set yrange [0.00205:0.0032]
set key top right box opaque
plot "out/tune_batched_best.dat" using 1:2 with steps lw 2 title "$batched_label", \
     "out/tune_sequential_best.dat" using 1:2 with steps lw 2 title "$sequential_label"
GP
echo "run.sh: wrote lanes.csv, lanes.png, tune.csv, tune.png in $here"
