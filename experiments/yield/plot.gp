# yield.png: listing vs tuned axial gains under the Monte Carlo tolerances (run.sh calls it from this folder).
# Data written by yield.py into out/: hist_gprms.dat, hist_cru.dat, bars.dat, by_dt.dat.
set terminal pngcairo size 1500,1050 font ",11"
set output "yield.png"
set multiplot layout 2,2 title "AMCD spin-up 0-1000 rpm, Monte Carlo tolerances (mass, bias current, warp, dt 0.5-1.5 ms): listing vs tuned axial gains"
set style fill transparent solid 0.45 noborder
set grid ytics
set key top right

set title "largest interval GPRMS (AB2, 1000 cases each)"
set xlabel "GPRMS (mil = 0.001 in), log scale"
set ylabel "% of cases per bin (bin 0.05 decade)"
set logscale x
set xrange [1:100]
plot "out/hist_gprms.dat" using (10**$3):4:(10**$1):(10**$2) with boxxyerror lc rgb "#1f77b4" title "listing KAA 5965, KAR 20.2", \
     "" using (10**$3):5:(10**$1):(10**$2) with boxxyerror lc rgb "#d62728" title "tuned KAA 4945.1, KAR 120", \
     "" using (10**$3):7 with steps lw 2 dt 2 lc rgb "#2ca02c" title "tuned, RK4 x4 check (100 cases)"
unset logscale x
set xrange [*:*]

set title "largest interval supply current CRU (AB2, 1000 cases each; CRLIM = 30 A)"
set xlabel "CRU (A)"
set ylabel "% of cases per bin (0.25 A)"
set arrow 1 from 30,graph 0 to 30,graph 1 nohead dt 3 lc rgb "black"
plot "out/hist_cru.dat" using 3:4:1:2:(0):4 with boxxyerror lc rgb "#1f77b4" title "listing", \
     "" using 3:5:1:2:(0):5 with boxxyerror lc rgb "#d62728" title "tuned", \
     "" using 3:7 with steps lw 2 dt 2 lc rgb "#2ca02c" title "tuned, RK4 x4 check (100 cases)"
unset arrow 1

set title "yields (% of cases)"
set xlabel ""
set ylabel "%"
set yrange [0:110]
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set key top center horizontal
set xtics scale 0
plot "out/bars.dat" using 2:xtic(1) lc rgb "#1f77b4" title "listing AB2", \
     "" using 3 lc rgb "#d62728" title "tuned AB2", \
     "" using 4 lc rgb "#9ecae1" title "listing RK4 x4 (100)", \
     "" using 5 lc rgb "#ff9896" title "tuned RK4 x4 (100)"
set style data lines
set xtics scale 1

set title "yield 'all' versus the sample period dt (0.1 ms bins)"
set xlabel "dt (ms)"
set ylabel "% of cases in the bin"
set yrange [-5:105]
set xrange [0.5:1.5]
set key bottom left vertical
plot "out/by_dt.dat" using 1:(100*$2) with linespoints lw 2 pt 7 lc rgb "#1f77b4" title "listing AB2, all", \
     "" using 1:(100*$3) with linespoints lw 2 pt 7 lc rgb "#d62728" title "tuned AB2, all", \
     "" using 1:(100*$7) with linespoints lw 1 dt 2 pt 6 lc rgb "#d62728" title "tuned AB2, simulation stable", \
     "" using 1:(100*$4) with linespoints lw 1 pt 4 lc rgb "#9ecae1" title "listing RK4 x4, all", \
     "" using 1:(100*$5) with linespoints lw 1 pt 4 lc rgb "#ff9896" title "tuned RK4 x4, all"
unset multiplot
