#!/usr/bin/env bash
# Controllers beyond the listing's PD, side by side on the g2 spin-up (dt 0.5 ms, 0 -> 1000 rpm,
# axial warp 0.005 in): listing PD, tuned PD (experiments/tuning (a)), PD + 80 Hz notch, PID,
# zero-power, PD + 2/rev synchronous compensation, modal PD with gyroscopic cross feedback,
# speed-scheduled PD; plus zero-power at rest (60 s, no spin).
# Usage (from anywhere): bash experiments/controllers/run.sh
# Writes, next to this script: out/<case>.csv (amcd simulate's interval rows), summary.csv (peak
# GPPP, GPRMS, CRBAR, CRU over the run and over the critical-speed band), zero_power_rest.csv,
# spinup.png (GPPP and CRU against rpm, one curve per controller), campbell_<case>.png and
# out/<case>_campbell.csv / _critical.csv (amcd campbell), sensitivity.csv and sensitivity.png
# (the worst loop's sensitivity peak every 50 rpm, amcd linearize, with the ISO zone limits),
# tradeoff.csv and tradeoff.png (peak GPPP against peak CRU over the set point, tuned PD and
# synchronous).
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
source "$here/../../scripts/experiment_env.sh"

out="$here/out"
mkdir -p "$out"
cd "$here"
cases=(listing_pd tuned_pd pd_notch pid zero_power synchronous modal_cross scheduled_pd)
titles="listing-PD tuned-PD PD+80Hz-notch PID zero-power PD+2/rev-synchronous modal+cross-feedback speed-scheduled-PD"  # the legend, in cases' order
for c in "${cases[@]}"; do
  "$amcd" simulate --config "$c.toml" --csv "$out/$c.csv" --report none
done
"$amcd" simulate --config zero_power.toml --spin-torque 0 --duration 60 --csv "$out/zero_power_rest.csv" --report none
cp "$out/zero_power_rest.csv" zero_power_rest.csv

# Peaks over the run and over the band around the 2X critical speed (564 rpm, docs/guide/linearize.md):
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
files = "${cases[*]}"
titles = "$titles"
set multiplot layout 2,1 title "g2 spin-up 0 → 1000 rpm, axial warp 0.005 in, dt 0.5 ms: eight axial controllers"
set grid
set key outside right top
set logscale y
set format y "%.0e"
set xlabel "spin speed (rpm)"
set ylabel "GPPP, station A gap peak-to-peak (in)"
plot for [i=1:words(files)] "out/".word(files,i).".csv" skip 4 using 2:7 with linespoints pt 7 ps 0.4 lw 1.5 title word(titles,i)
unset logscale y
set format y "%g"
set ylabel "CRU, peak supply current (A)"
plot for [i=1:words(files)] "out/".word(files,i).".csv" skip 4 using 2:10 with linespoints pt 7 ps 0.4 lw 1.5 title word(titles,i)
unset multiplot
GP
# The linear models with the controllers' own states: Campbell diagrams (0..1000 rpm) and the
# loops' sensitivity peaks (each loop broken at its command, the others closed) every 50 rpm,
# against the ISO 14839-3 zone limits (A/B 3, B/C 4, C/D 5).
for c in "${cases[@]}"; do
  "$amcd" campbell --config "$c.toml" --rpm-min 0 --rpm-max 1000 --rpm-step 10 --quiet \
    --csv "$out/${c}_campbell.csv" --critical-speeds "$out/${c}_critical.csv" --plot "campbell_$c.png"
  for rpm in $(seq 0 50 1000); do
    "$amcd" linearize --config "$c.toml" --rpm "$rpm" --json "$out/${c}_linear_$rpm.json" > /dev/null
  done
done
python3 - "$out" "${cases[@]}" <<'PY' > sensitivity.csv
import json, sys
out, cases = sys.argv[1], sys.argv[2:]
# The axial loops (the controllers differ there; the radial loops keep the listing's PD).
print("controller,rpm,axial_peak_sensitivity_sampled,worst_axial_loop_sampled,axial_peak_sensitivity_continuous,"
      "worst_axial_loop_continuous,radial_peak_sensitivity_sampled")
for c in cases:
    for rpm in range(0, 1001, 50):
        j = json.load(open(f"{out}/{c}_linear_{rpm}.json"))
        row = [c, str(rpm)]
        for model in ("sampled", "continuous"):
            loops = [l for l in j["sensitivity"][model] if l["loop"].startswith("axial")]
            worst = max(loops, key=lambda l: l["peak_sensitivity"])
            row += [f"{worst['peak_sensitivity']:.4f}", worst["loop"]]
        radial = max(l["peak_sensitivity"] for l in j["sensitivity"]["sampled"] if l["loop"].startswith("radial"))
        row.append(f"{radial:.4f}")
        print(",".join(row))
PY
gnuplot <<GP
set terminal pngcairo size 1000,560 font ",11"
set output "sensitivity.png"
set datafile separator ","
set termoption noenhanced
files = "${cases[*]}"
titles = "$titles"
set title "Worst axial loop's sensitivity peak max|S| (sampled model, dt 0.5 ms) against spin speed"
set grid
set key outside right top
set xlabel "spin speed (rpm)"
set ylabel "max |S| over the axial loops A, B, C (ratio)"
set yrange [1:5.5]
set arrow from graph 0, first 3 to graph 1, first 3 nohead dt 2 lc rgb "#2a9d2a"
set arrow from graph 0, first 4 to graph 1, first 4 nohead dt 2 lc rgb "#d08000"
set arrow from graph 0, first 5 to graph 1, first 5 nohead dt 2 lc rgb "#c00000"
set label "ISO A/B (3)" at graph 0.01, first 3 offset 0,0.5 tc rgb "#2a9d2a"
set label "B/C (4)" at graph 0.01, first 4 offset 0,0.5 tc rgb "#d08000"
set label "C/D (5)" at graph 0.01, first 5 offset 0,0.5 tc rgb "#c00000"
plot for [i=1:words(files)] "< grep '^".word(files,i).",' sensitivity.csv" using 2:3 with linespoints pt 7 ps 0.6 lw 1.5 title word(titles,i)
GP
# The trade-off of GPPP against supply current: the tuned PD and the synchronous compensation
# over the set point (the holding current falls as the set point nears the zero-power gap).
for c in tuned_pd synchronous; do
  for sp in 0.020 0.025 0.030 0.035 0.040 0.045; do
    "$amcd" simulate --config "$c.toml" --set-point "$sp" --csv "$out/${c}_sp$sp.csv" --report none
  done
done
python3 - "$out" <<'PY' > tradeoff.csv
import csv, sys
out = sys.argv[1]
print("controller,set_point_in,peak_gppp_in,peak_cru_A,band_peak_gppp_in,band_peak_cru_A")
for c in ("tuned_pd", "synchronous"):
    for sp in ("0.020", "0.025", "0.030", "0.035", "0.040", "0.045"):
        rows = [[float(x) for x in r] for r in csv.reader(l for l in open(f"{out}/{c}_sp{sp}.csv") if not l.startswith("#")) if r[0] != "TIME"][1:]
        band = [r for r in rows if 400.0 <= r[1] <= 750.0]
        print(f"{c},{sp},{max(r[6] for r in rows):.4e},{max(r[9] for r in rows):.3f},"
              f"{max(r[6] for r in band):.4e},{max(r[9] for r in band):.3f}")
PY
gnuplot <<GP
set terminal pngcairo size 900,560 font ",11"
set output "tradeoff.png"
set datafile separator ","
set termoption noenhanced
set title "Peak GPPP against peak supply current over the g2 spin-up, set point 0.020 to 0.045 in"
set grid
set key bottom right box opaque
set logscale y
set format y "%.0e"
set xlabel "peak CRU over the run (A)"
set ylabel "peak GPPP over the run (in)"
plot "< grep '^tuned_pd,' tradeoff.csv" using 4:3 with linespoints pt 7 lw 1.5 title "tuned PD (KAA 4945, KAR 120)", \
     "" using 4:3:(sprintf("%.3f", \$2)) with labels offset 0,1 font ",9" notitle, \
     "< grep '^synchronous,' tradeoff.csv" using 4:3 with linespoints pt 5 lw 1.5 title "PD + 2/rev synchronous", \
     "" using 4:3:(sprintf("%.3f", \$2)) with labels offset 0,-1 font ",9" notitle
GP
echo "run.sh: wrote summary.csv, zero_power_rest.csv, spinup.png, sensitivity.csv, sensitivity.png, campbell_*.png, tradeoff.csv, tradeoff.png in $here"
