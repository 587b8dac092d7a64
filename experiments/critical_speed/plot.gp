# Three stacked panels vs RPM: GPPP, GPRMS, CRBAR; AB2 vs RK4.
# CSV: '#' comment lines, a header line, then rows (first data row TIME=0 is skipped).
# Columns: 1 TIME, 2 RPM, 4 GPRMS, 7 GPPP, 8 CRBAR.
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
    set terminal pngcairo size 1000,900 enhanced font "Sans,11"
} else {
    set terminal png size 1000,900
}
set output "critical_speed.png"
set datafile separator ","
set datafile commentschars "#"

# The '#' comment lines and the non-numeric header line are ignored by gnuplot;
# the TIME = 0 row is dropped by the filter below (NaN points are not drawn).
t0(y) = (column(1) > 0 ? y : NaN)

set multiplot layout 3,1 title "AMCD rim spin-up 0 to 1000 rpm, dt 0.0005 s, axial warp 0.005 in: AB2 vs RK4" font ",13"
set grid
set key top right box opaque
set lmargin 12
set rmargin 4
set xrange [0:1050]

set ylabel "GPPP, station A gap peak-to-peak (in)"
set format x ""
plot "ab2.csv" using 2:(t0(column(7))) with linespoints lw 2 pt 7 ps 0.5 title "AB2 (listing)", \
     "rk4.csv" using 2:(t0(column(7))) with lines lw 2 dt 2 title "RK4"

set ylabel "GPRMS, gap RMS (in)"
plot "ab2.csv" using 2:(t0(column(4))) with linespoints lw 2 pt 7 ps 0.5 title "AB2 (listing)", \
     "rk4.csv" using 2:(t0(column(4))) with lines lw 2 dt 2 title "RK4"

set ylabel "CRBAR, mean supply current (A)"
set format x "%g"
set xlabel "RPM, rim spin rate (rev/min)"
plot "ab2.csv" using 2:(t0(column(8))) with linespoints lw 2 pt 7 ps 0.5 title "AB2 (listing)", \
     "rk4.csv" using 2:(t0(column(8))) with lines lw 2 dt 2 title "RK4"

unset multiplot
unset output
