# recovery.png and coverage.png from the files warp_fit.py writes (run from this directory).
set terminal pngcairo size 1400,560 font ",11"
set datafile commentschars "#"

# ------------------------------------------------------------------ recovery.png
set output "recovery.png"
set multiplot layout 1,2 title "amcd fit-warp: recovery of a known warp versus noise (seed 1)"
set logscale xy
set grid
set format y "10^{%L}"
set key top left font ",10"

set title "interval table, spin-up 300-700 rpm, truth axial warp 0.005 in; fit GPPP,GPRMS"
set xlabel "relative noise of the gap columns"
set ylabel "relative error |estimate - truth|/truth,  relative std dev"
set xrange [0.004:0.13]
set yrange [1e-6:1]
plot "out/recovery_interval_given_axial_warp.dat" using 1:2 with points pt 7 ps 1.6 lc rgb "#c00000" title "|error|, noise given (--noise-relative)", \
     "out/recovery_interval_floor_axial_warp.dat" using 1:2 with points pt 9 ps 1.6 lc rgb "#2060c0" title "|error|, given + 1e-6 in floor (--noise 1e-6)", \
     "out/recovery_interval_estimated_axial_warp.dat" using 1:2 with points pt 5 ps 1.3 lc rgb "#208020" title "|error|, noise estimated", \
     "out/recovery_interval_given_axial_warp.dat" using 1:3 with linespoints pt 6 lw 2 dt 1 lc rgb "#c00000" title "reported std dev, given", \
     "out/recovery_interval_floor_axial_warp.dat" using 1:3 with linespoints pt 8 lw 2 dt 2 lc rgb "#2060c0" title "reported std dev, given + floor", \
     "out/recovery_interval_estimated_axial_warp.dat" using 1:3 with linespoints pt 4 lw 2 dt 3 lc rgb "#208020" title "reported std dev, estimated", \
     2*x**2 with lines lw 1 dt 4 lc rgb "gray40" title "2 r^2: low bias of the old weights 1/(r|measured|), fixed in amcd"

set title "time history, 700 rpm, 1.5 s; truth axial 0.004 in, radial 0.0015 in; fit axial,radial,phase"
set xlabel "noise of the gap columns, in"
set xrange [1.5e-5:7e-4]
set yrange [1e-6:1]
set xtics ("2e-5" 2e-5, "5e-5" 5e-5, "1e-4" 1e-4, "2e-4" 2e-4, "5e-4" 5e-4)
plot "out/recovery_history_given_axial_warp.dat" using 1:2 with points pt 7 ps 1.6 lc rgb "#c00000" title "axial |error|, noise given", \
     "out/recovery_history_given_radial_warp.dat" using 1:2 with points pt 9 ps 1.6 lc rgb "#2060c0" title "radial |error|, noise given", \
     "out/recovery_history_estimated_axial_warp.dat" using 1:2 with points pt 6 ps 1.6 lc rgb "#c00000" title "axial |error|, noise estimated", \
     "out/recovery_history_estimated_radial_warp.dat" using 1:2 with points pt 8 ps 1.6 lc rgb "#2060c0" title "radial |error|, noise estimated", \
     "out/recovery_history_given_axial_warp.dat" using 1:3 with linespoints pt 7 ps 0.5 lw 2 lc rgb "#c00000" title "axial reported std dev", \
     "out/recovery_history_given_radial_warp.dat" using 1:3 with linespoints pt 7 ps 0.5 lw 2 lc rgb "#2060c0" title "radial reported std dev"
unset multiplot

# ------------------------------------------------------------------ coverage.png
load "out/plotvars.gp"
set terminal pngcairo size 1400,1000 font ",11"
set output "coverage.png"
unset logscale
set xtics auto
set format y "%g"
set multiplot layout 2,2 title "amcd fit-warp: z = (estimate - truth)/(reported std dev) over seeds; curve: standard normal density"
set xrange [-5:5]
set yrange [0:*]
set xlabel "z"
set ylabel "density"
set style fill solid 0.5 border -1
set key top right font ",10"
normal(x) = exp(-x*x/2)/sqrt(2*pi)
set arrow 1 from -2, graph 0 to -2, graph 1 nohead dt 2 lc rgb "gray30"
set arrow 2 from 2, graph 0 to 2, graph 1 nohead dt 2 lc rgb "gray30"

set title "interval, 2% relative noise, --noise-relative 0.02 given\n".t_interval_given_axial_warp
plot "out/z_hist_interval_given_axial_warp.dat" using 1:2 with boxes lc rgb "#c00000" title "axial warp", \
     normal(x) with lines lw 2 lc rgb "black" title "N(0,1)"

set title "interval, 2% relative noise, noise estimated from the residuals\n".t_interval_estimated_axial_warp
plot "out/z_hist_interval_estimated_axial_warp.dat" using 1:2 with boxes lc rgb "#208020" title "axial warp", \
     normal(x) with lines lw 2 lc rgb "black" title "N(0,1)"

set title "history, 1e-4 in noise given: axial ".t_history_given_axial_warp."\nradial ".t_history_given_radial_warp
plot "out/z_hist_history_given_axial_warp.dat" using 1:2 with boxes lc rgb "#c00000" fs transparent solid 0.4 title "axial warp", \
     "out/z_hist_history_given_radial_warp.dat" using 1:2 with boxes lc rgb "#2060c0" fs transparent solid 0.4 title "radial warp", \
     normal(x) with lines lw 2 lc rgb "black" title "N(0,1)"
set title "history, 1e-4 in noise, estimated: axial ".t_history_estimated_axial_warp."\nradial ".t_history_estimated_radial_warp
plot "out/z_hist_history_estimated_axial_warp.dat" using 1:2 with boxes lc rgb "#c00000" fs transparent solid 0.4 title "axial warp", \
     "out/z_hist_history_estimated_radial_warp.dat" using 1:2 with boxes lc rgb "#2060c0" fs transparent solid 0.4 title "radial warp", \
     normal(x) with lines lw 2 lc rgb "black" title "N(0,1)"
unset multiplot
