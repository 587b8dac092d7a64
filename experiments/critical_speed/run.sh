#!/usr/bin/env bash
# AMCD rim spin-up through the critical speed: AB2 (listing) vs RK4.
# Usage (from the repo root, after the build): bash experiments/critical_speed/run.sh
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
AMCD="${AMCD:-$here/../../build/apps/amcd}"

if [[ ! -x "$AMCD" ]]; then
    echo "amcd binary not found at: $AMCD" >&2
    echo "Build it first (see README.md), from the repo root:" >&2
    echo "    cmake -S . -B build && cmake --build build -j2" >&2
    echo "or set AMCD=/path/to/amcd." >&2
    exit 1
fi

cd "$here"

for integ in ab2 rk4; do
    echo "running amcd simulate --integrator $integ -> $integ.csv"
    "$AMCD" simulate --dt 0.0005 --print-interval 10 --rpm-initial 0 --rpm-final 1000 \
        --axial-warp 0.005 --integrator "$integ" --report none --csv "$integ.csv"
done

gnuplot plot.gp
if command -v python3 >/dev/null; then python3 figures.py; fi
echo "wrote $here/ab2.csv, $here/rk4.csv, $here/critical_speed.png"
