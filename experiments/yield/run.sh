#!/usr/bin/env bash
# Monte Carlo yield of the AMCD spin-up (0 -> 1000 rpm) under manufacturing and sample-period
# tolerances, with the listing's axial gains (listing.toml) and the tuned gains of
# experiments/tuning (tuned.toml), 1000 paired cases each; plus an RK4 check (4 plant substeps
# per sample, the zero-order-hold hardware) on the first 100 draws of each (*_rk4.toml).
# Usage (from anywhere): bash experiments/yield/run.sh
# An interrupted run continues where it stopped (amcd sweep --resume).
# Writes, next to this script: out/<study>.csv, out/<study>.csv.summary.json,
# out/<study>_histograms.png, out/<study>.log, out/sweep_runs.log, out/checks.txt, out/*.dat,
# yield.csv, yield_by_dt.csv, throughput.csv, yield.png.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
amcd="$root/build/apps/amcd"

if [[ ! -x "$amcd" ]]; then
    echo "run.sh: $amcd is missing; building it with scripts/setup.sh" >&2
    bash "$root/scripts/setup.sh"
fi
command -v python3 >/dev/null || { echo "run.sh: python3 is required" >&2; exit 1; }
command -v gnuplot >/dev/null || { echo "run.sh: gnuplot is required" >&2; exit 1; }

threads="${THREADS:-2}"
mkdir -p "$here/out"
cd "$here"
start=$SECONDS

for study in listing tuned listing_rk4 tuned_rk4; do
    echo "== amcd sweep --study $study.toml --out out/$study.csv --threads $threads --resume"
    t0=$SECONDS
    # stdout: the sweep's summary; stderr: progress and the throughput line (kept in out/$study.log)
    "$amcd" sweep --study "$study.toml" --out "out/$study.csv" --threads "$threads" --resume \
        2> "out/$study.log"
    grep "cases computed" "out/$study.log" | sed "s/^/$study\t/" >> out/sweep_runs.log
    grep "cases computed" "out/$study.log" || true
    echo "   ($((SECONDS - t0)) s wall)"
done

python3 yield.py
gnuplot plot.gp
echo "run.sh: done in $((SECONDS - start)) s; wrote yield.csv, yield_by_dt.csv, throughput.csv, yield.png"
