#!/usr/bin/env bash
# Set up, build, and run the main job: the listing's default case (0 -> 1000 rpm through the
# critical speed, dt 0.0005 s, axial warp 0.005 in). Report on stdout; CSV and picture in out/.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$top/scripts/setup.sh"
mkdir -p "$top/out"
"$top/build/apps/amcd" simulate --csv "$top/out/simulate.csv" --plot "$top/out/simulate.png" "$@"
echo " picture of GPPP, GPRMS, CRBAR and CRU versus RPM: out/simulate.png; per-interval table: out/simulate.csv"
