#!/usr/bin/env bash
# Set up, build, and run the main job: the listing's default case (0 -> 1000 rpm through the
# critical speed, dt 0.0005 s, axial warp 0.005 in). Report on stdout; CSV and plot in out/.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$top/scripts/setup.sh"
mkdir -p "$top/out"
"$top/build/apps/amcd" simulate --csv "$top/out/simulate.csv" "$@"
if command -v gnuplot >/dev/null 2>&1; then
  LC_ALL=C.UTF-8 gnuplot -e "input='$top/out/simulate.csv'; output='$top/out/simulate.png'" "$top/scripts/plot_intervals.gp"
  echo " plot of GPPP, GPRMS and CRBAR versus RPM: out/simulate.png; per-interval table: out/simulate.csv"
fi
