# Stability boundary (rpm) versus sample period: the real sampled-data loop versus the
# listing's simulation (AB2 integration at the controller period). Run by run.sh, in this
# directory; `gnuplot plot.gp` also works (term defaults to pngcairo).
if (!exists("term")) term = "pngcairo"
if (term eq "pngcairo") {
    set terminal pngcairo size 1000,650 enhanced font "Sans,11"
} else {
    set terminal png size 1000,650 enhanced
}
set output "boundaries.png"

set datafile separator ","
set key top right box opaque
set grid xtics ytics mytics
set logscale y
set xrange [0.4:2.6]
set yrange [400:9000]
set xtics 0.25
set ytics (500, 700, 1000, 1500, 2000, 3000, 4000, 6000)
set format x "%.2f"
set xlabel "controller sample period = integration step dt (ms)"
set ylabel "stability boundary (rev/min, log scale)"
set title "AMCD rim: first unstable spin rate versus sample period (Campbell sweep 0..6000 rpm by 10)\n{/*0.9 continuous model (ideal analog PD): stable over the whole sweep at every dt, not plotted}"

# the listing's operating range
set arrow 1 from graph 0, first 1000 to graph 1, first 1000 nohead dt 2 lw 2 lc rgb "gray40" front
set label 1 "listing's operating range (1000 rpm)" at 0.45, 1060 left tc rgb "gray30"

# golden case g4: dt 0.002 s, the listing's integration loses stability near 1015 rpm
set object 1 circle at first 2.0, first 1015 size char 1.2 fs empty border lc rgb "black" lw 2 front
set label 2 "golden g4: dt 2 ms, boundary 1015 rpm" at 1.94, 880 right front

plot "boundaries.csv" skip 1 using ($1*1000):3 with linespoints lw 2 pt 7 ps 1.3 lc rgb "#1f77b4" \
         title "sampled (real sampled-data loop, ZOH plant + PD)", \
     ""               skip 1 using ($1*1000):(strcol(3) eq "" ? 6000 : NaN) with points pt 9 ps 2 lc rgb "#1f77b4" \
         title "sampled: stable to the sweep end (6000 rpm)", \
     ""               skip 1 using ($1*1000):4 with linespoints lw 2 pt 5 ps 1.3 lc rgb "#d62728" \
         title "simulation (listing's AB2 integration at dt)"
