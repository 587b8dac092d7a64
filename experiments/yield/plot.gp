# yield.png: listing vs tuned axial gains under the Monte Carlo tolerances (run.sh calls it from this folder).
# Data written by yield.py into out/: hist_gprms.dat, hist_cru.dat, cru_pinned.gp, bars.dat, by_dt.dat.
load "out/cru_pinned.gp"
set terminal pngcairo size 1500,1100 font ",11"
set output "yield.png"
set multiplot layout 2,2 title "AMCD spin-up 0-1000 rpm, Monte Carlo tolerances (mass, bias current, axial warp, dt 0.5-1.5 ms): listing vs tuned axial gains" noenhanced
set style fill transparent solid 0.5 noborder
set grid ytics
set key top right

set title "largest interval GPRMS (AB2: 1000 cases each; RK4 x4: first 100 draws)"
set xlabel "GPRMS (mil = 0.001 in), log scale"
set ylabel "% of the study's cases per bin (0.02 decade)"
set logscale x
set xrange [1:100]
set yrange [0:*]
plot "out/hist_gprms.dat" using (10**$3):4:(10**$1):(10**$2):(0):4 with boxxyerror lc rgb "#1f77b4" title "listing KAA 5965, KAR 20.2 (AB2)", \
     "" using (10**$3):5:(10**$1):(10**$2):(0):5 with boxxyerror lc rgb "#d62728" title "tuned KAA 4945.1, KAR 120 (AB2)", \
     "" using (10**$1):6 with steps lw 2 lc rgb "#08306b" title "listing, RK4 x4", \
     "" using (10**$1):7 with steps lw 2 lc rgb "#2ca02c" title "tuned, RK4 x4"
unset logscale x
set xrange [*:*]

set title "largest interval supply current CRU (CRLIM = 30 A)"
set xlabel "CRU (A)"
set ylabel "% of the study's cases per bin (0.25 A)"
set yrange [0:25]
set arrow 1 from 30,graph 0 to 30,graph 1 nohead dt 3 lc rgb "black"
set label 1 sprintf("tuned AB2: %.1f %% of cases\nreach CRLIM = 30 A (off scale)", pinned_tuned) at 29.8,graph 0.72 right
plot "out/hist_cru.dat" using 3:4:1:2:(0):4 with boxxyerror lc rgb "#1f77b4" title "listing (AB2)", \
     "" using 3:5:1:2:(0):5 with boxxyerror lc rgb "#d62728" title "tuned (AB2)", \
     "" using 1:6 with steps lw 2 lc rgb "#08306b" title "listing, RK4 x4", \
     "" using 1:7 with steps lw 2 lc rgb "#2ca02c" title "tuned, RK4 x4"
unset arrow 1
unset label 1

set title "yields (% of cases)"
set xlabel ""
set ylabel "%"
set yrange [0:125]
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set key top center horizontal maxrows 2
set xtics scale 0 font ",10"
plot "out/bars.dat" using 2:xtic(1) lc rgb "#1f77b4" title "listing AB2 (1000)", \
     "" using 3 lc rgb "#d62728" title "tuned AB2 (1000)", \
     "" using 4 lc rgb "#9ecae1" title "listing RK4 x4 (100)", \
     "" using 5 lc rgb "#ff9896" title "tuned RK4 x4 (100)"
set style data lines
set xtics scale 1 font ",11"

set title "yield 'all' versus the sample period dt (0.1 ms bins)"
set xlabel "dt (ms)"
set ylabel "% of the bin's cases"
set yrange [-5:105]
set xrange [0.5:1.5]
set key default
set key at graph 0.97, graph 0.75 right top vertical box opaque
plot "out/by_dt.dat" using 1:(100*$2) with linespoints lw 3 pt 7 ps 1.4 lc rgb "#1f77b4" title "listing AB2, all", \
     "" using 1:(100*$4) with linespoints lw 1 pt 4 ps 1.8 lc rgb "#08306b" title "listing RK4 x4, all", \
     "" using 1:(100*$5) with linespoints lw 1 dt 2 pt 6 ps 2.2 lc rgb "#2ca02c" title "tuned RK4 x4, all", \
     "" using 1:(100*$3) with linespoints lw 3 pt 7 ps 1.4 lc rgb "#d62728" title "tuned AB2, all", \
     "" using 1:(100*$7) with linespoints lw 1 dt 2 pt 2 ps 2 lc rgb "black" title "tuned AB2, AB2 simulation model stable"
unset multiplot
