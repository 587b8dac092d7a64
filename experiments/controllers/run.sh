#!/usr/bin/env bash
# Controllers beyond the listing's PD, side by side on the g2 spin-up (dt 0.5 ms, 0 -> 1000 rpm,
# axial warp 0.005 in): listing PD, tuned PD (experiments/tuning (a)), PD + 80 Hz notch, PID,
# zero-power, PD + 2/rev synchronous compensation; plus zero-power at rest (60 s, no spin).
# Usage (from anywhere): bash experiments/controllers/run.sh
# Writes, next to this script: out/<case>.csv (amcd simulate's interval rows), summary.csv (peak
# GPPP, GPRMS, CRBAR, CRU over the run and over the critical-speed band), zero_power_rest.csv,
# spinup.png (GPPP and CRU against rpm, one curve per controller).
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
source "$here/../../scripts/experiment_env.sh"

out="$here/out"
mkdir -p "$out"
cd "$here"
cases=(listing_pd tuned_pd pd_notch pid zero_power synchronous)
for c in "${cases[@]}"; do
  "$amcd" simulate --config "$c.toml" --csv "$out/$c.csv" --report none
done
"$amcd" simulate --config zero_power.toml --spin-torque 0 --duration 60 --csv "$out/zero_power_rest.csv" --report none
cp "$out/zero_power_rest.csv" zero_power_rest.csv

# Peaks over the run and over the band around the 2X critical speed (564 rpm, README Campbell):
# 400..750 rpm. Columns of amcd's CSV: 2 RPM, 4 GPRMS, 7 GPPP, 8 CRBAR, 10 CRU.
python3 - "$out" "${cases[@]}" <<'PY' > summary.csv
import csv, sys
out, cases = sys.argv[1], sys.argv[2:]
print("controller,peak_gppp_in,peak_gppp_rpm,peak_gprms_in,peak_crbar_A,peak_cru_A,peak_cru_rpm,"
      "band_peak_gppp_in,band_peak_cru_A,final_rpm,status")
for c in cases:
    rows = [r for r in csv.reader(l for l in open(f"{out}/{c}.csv") if not l.startswith("#"))][1:]
    rows = [[float(x) for x in r] for r in rows][1:]   # the TIME = 0 row is the start, not an interval
    gppp = max(rows, key=lambda r: r[6]); cru = max(rows, key=lambda r: r[9])
    band = [r for r in rows if 400.0 <= r[1] <= 750.0]
    status = "completed" if rows[-1][1] >= 1000.0 else "stopped"
    print(f"{c},{gppp[6]:.4e},{gppp[1]:.1f},{max(r[3] for r in rows):.4e},{max(r[7] for r in rows):.3f},"
          f"{cru[9]:.3f},{cru[1]:.1f},{max(r[6] for r in band):.4e},{max(r[9] for r in band):.3f},{rows[-1][1]:.1f},{status}")
PY
cat summary.csv

gnuplot <<GP
set terminal pngcairo size 1100,800 font ",11"
set output "spinup.png"
set datafile separator ","
set termoption noenhanced
files = "listing_pd tuned_pd pd_notch pid zero_power synchronous"
titles = "listing-PD tuned-PD PD+80Hz-notch PID zero-power PD+2/rev-synchronous"
set multiplot layout 2,1 title "g2 spin-up 0 → 1000 rpm, axial warp 0.005 in, dt 0.5 ms: six axial controllers"
set grid
set key outside right top
set logscale y
set format y "%.0e"
set xlabel "spin speed (rpm)"
set ylabel "GPPP, station A gap peak-to-peak (in)"
plot for [i=1:6] "out/".word(files,i).".csv" skip 4 using 2:7 with linespoints pt 7 ps 0.4 lw 1.5 title word(titles,i)
unset logscale y
set format y "%g"
set ylabel "CRU, peak supply current (A)"
plot for [i=1:6] "out/".word(files,i).".csv" skip 4 using 2:10 with linespoints pt 7 ps 0.4 lw 1.5 title word(titles,i)
unset multiplot
GP
echo "run.sh: wrote summary.csv, zero_power_rest.csv, spinup.png in $here"
