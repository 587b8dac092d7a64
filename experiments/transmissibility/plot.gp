# Run from this directory (run.sh does): gnuplot plot.gp
set terminal pngcairo size 1100,950 enhanced font "Sans,11"
set output "transmissibility.png"
set datafile separator ","
set key autotitle columnhead
set multiplot layout 2,1 title "AMCD rim: axial 2/rev warp (WAL = 0.005 in) to station-A gap, dt = 0.0005 s"

set grid
set xrange [0:1000]
set xlabel "spin rate (rev/min)"
set ylabel "GPPP, station A peak-to-peak gap (mil)"
set key top left box opaque
plot "out/transmissibility.csv" using 1:($8*1000) with lines lw 2 lc rgb "#1f77b4" title "linear, sampled (ZOH + listing PD)", \
     "out/transmissibility.csv" using 1:($9*1000) with lines lw 2 dt 2 lc rgb "#2ca02c" title "linear, continuous (analog PD)", \
     "out/spinup.csv" using 3:($4*1000) with lines lw 1.5 lc rgb "#7f7f7f" title "listing spin-up (AB2), GPPP per 10 s interval", \
     "comparison.csv" using 1:($4*1000) with points pt 7 ps 1.2 lc rgb "#d62728" title "nonlinear, constant speed, RK4 x4", \
     "comparison.csv" using 1:($5*1000) with points pt 5 ps 1.0 lc rgb "#ff7f0e" title "nonlinear, constant speed, AB2 (listing)"

set ylabel "|G_{AA}| / WAL (gap amplitude / warp amplitude)"
set key top right box opaque
plot "out/transmissibility.csv" using 1:2 with lines lw 2 lc rgb "#1f77b4" title "sampled", \
     "out/transmissibility.csv" using 1:5 with lines lw 2 dt 2 lc rgb "#2ca02c" title "continuous"
unset multiplot
