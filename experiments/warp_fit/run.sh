#!/usr/bin/env bash
# Does `amcd fit-warp` recover a known warp from synthetic data, and are its standard
# deviations honest?  Recovery versus noise level, coverage over seeds, plots.
# Usage (from anywhere): bash experiments/warp_fit/run.sh
# Environment (optional): INTERVAL_SEEDS (100), HISTORY_SEEDS (100), INTERVAL_BUDGET_S (420),
# COVERAGE_INTERVAL_VARIANTS (given,estimated; add floor for the --noise 1e-6 variant),
# WORKERS (2).  Writes, next to this script: recovery.csv, coverage.csv,
# coverage_summary.csv, start_phase.csv, model_mismatch.csv, timing.csv, problems.txt, recovery.png,
# coverage.png, example_fit.png and out/.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
# root, amcd (built if missing), python3 and gnuplot checked:
source "$here/../../scripts/experiment_env.sh"

start=$(date +%s)
cd "$here"
rm -rf "$here/out"
python3 "$here/warp_fit.py" "$amcd" "$here"
gnuplot "$here/plot.gp"
echo "run.sh: done in $(( $(date +%s) - start )) s; see $here/README.md"
