# gnuplot -e "input='run.csv'; output='run.png'" plot_intervals.gp
# GPPP, GPRMS (in) and CRBAR, CRU (A) versus RPM from an `amcd simulate --csv` file.
set terminal pngcairo size 1000,800 font ",10"
set output output
set datafile separator ','
set datafile commentschars '#'
set key top left
set grid
set multiplot layout 2,1 title "amcd simulate: station A gap and supply current per print interval"
set ylabel "gap (in)"
plot input every ::2 using 2:7 with lines lw 2 title "GPPP (peak to peak)", \
     input every ::2 using 2:4 with lines lw 2 title "GPRMS"
set xlabel "RPM (rev/min)"
set ylabel "current (A)"
plot input every ::2 using 2:8 with lines lw 2 title "CRBAR (mean)", \
     input every ::2 using 2:10 with lines lw 1 title "CRU (max)"
unset multiplot
