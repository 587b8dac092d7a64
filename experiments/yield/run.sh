#!/usr/bin/env bash
# Monte Carlo yield of the AMCD spin-up (0 -> 1000 rpm) under manufacturing and sample-period
# tolerances, with the listing's axial gains (listing.toml) and the tuned gains of
# experiments/tuning (tuned.toml), 1000 paired cases each; plus an RK4 check (4 plant substeps
# per sample, the zero-order-hold hardware) on the first 100 draws of each (*_rk4.toml).
# Usage (from anywhere): bash experiments/yield/run.sh
# An interrupted run continues where it stopped (amcd sweep --resume).
# Writes, next to this script: out/<study>.csv, out/<study>.csv.summary.json,
# out/<study>_histograms.png, out/<study>.log, out/sweep_runs.log, out/checks.txt, out/*.dat,
# out/linearize/*, out/campbell/*.json, campbell.csv, yield.csv, yield_by_dt.csv, margins.csv, throughput.csv, yield.png.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
# root, amcd (built if missing), python3 and gnuplot checked:
source "$here/../../scripts/experiment_env.sh"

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

# Linear margins of the axial loop (sampled-data model, the hardware) at the nominal tolerances,
# for the ends and middle of the dt range: how close the tuned gains come to the sampled-loop limit.
mkdir -p out/linearize
for ctrl in listing tuned; do
    if [[ $ctrl == listing ]]; then gains=(--kaa 5965 --kar 20.2); else gains=(--kaa 4945.1 --kar 120); fi
    for dt in 0.0005 0.001 0.0015; do
        for rpm in 0 560 1000; do
            "$amcd" linearize --rpm "$rpm" --dt "$dt" "${gains[@]}" \
                --json "out/linearize/${ctrl}_dt${dt}_rpm${rpm}.json" > "out/linearize/${ctrl}_dt${dt}_rpm${rpm}.txt"
        done
    done
done

# Where the tuned gains' AB2 simulation model loses stability at the nominal tolerances
# (amcd campbell over the same 0..1000 rpm, 50 rpm steps, boundary bisected).
mkdir -p out/campbell
for dt in 0.0007 0.00072 0.00073 0.00075 0.0008 0.00082 0.00084 0.00086 0.0009 0.001 0.0015; do
    "$amcd" campbell --dt "$dt" --rpm-min 0 --rpm-max 1000 --rpm-step 50 --kaa 4945.1 --kar 120 \
        --threads "$threads" --json "out/campbell/tuned_dt${dt}.json" > /dev/null
done
"$amcd" campbell --dt 0.0015 --rpm-min 0 --rpm-max 1000 --rpm-step 50 --kaa 5965 --kar 20.2 \
    --threads "$threads" --json "out/campbell/listing_dt0.0015.json" > /dev/null

python3 yield.py
gnuplot plot.gp
echo "run.sh: done in $((SECONDS - start)) s; wrote yield.csv, yield_by_dt.csv, margins.csv, campbell.csv, throughput.csv, yield.png"
