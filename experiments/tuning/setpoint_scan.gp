# Set-point scan (setpoint_scan.csv, one `amcd simulate` per common set point): mean supply
# current CRBAR, largest CRU and driver saturation versus the set point, for the golden g3 case
# (axial warp 0.01 in) and the default case (0.005 in). Run by run.sh in this directory, which
# passes term, zsp (zero-power set point), sp01, sp005 (the tuned set points of studies b and c).
if (!exists("term")) term = "pngcairo"
if (term eq "pngcairo") {
    set terminal pngcairo size 1000,800 enhanced font "Sans,11"
} else {
    set terminal png size 1000,800 enhanced
}
set output "setpoint_scan.png"
set datafile separator ","
file = "setpoint_scan.csv"
# columns: 1 axial_warp_in, 2 set_point_in, 3 exit_status, 4 x30_in, 5 gprms, 6 gppp,
# 7 saturation_pct, 8 crbar_a, 9 cru_a
w01(c)  = strcol(1) eq "0.01"  ? column(c) : NaN
w005(c) = strcol(1) eq "0.005" ? column(c) : NaN
sat01(c) = (strcol(1) eq "0.01" && column(7) > 0) ? column(c) : NaN
set grid
set xrange [0.018:0.054]
set format x "%.3f"
set multiplot layout 2,1 title "Common set point SPA = SPB = SPC: scan with amcd simulate (listing gains, spin-up 0 -> 1000 rpm)"
set arrow 1 from first zsp, graph 0 to first zsp, graph 1 nohead dt 2 lw 2 lc rgb "black"
set arrow 2 from first sp01, graph 0 to first sp01, graph 1 nohead dt 3 lw 2 lc rgb "#d62728"
set arrow 3 from first sp005, graph 0 to first sp005, graph 1 nohead dt 3 lw 2 lc rgb "#1f77b4"
set label 1 sprintf("zero-power gap %.4f in", zsp) at first zsp, graph 0.97 right offset -0.5,0 font ",9"
set key bottom left box opaque font ",10"
set yrange [0:31]
set ylabel "current (A)"
plot file skip 1 using 2:(w01(8))  with linespoints pt 7 ps 0.8 lw 2 lc rgb "#d62728" title "CRBAR, warp 0.01 in", \
     ""   skip 1 using 2:(w01(9))  with linespoints pt 6 ps 0.8 lw 1 dt 4 lc rgb "#d62728" title "CRU, warp 0.01 in", \
     ""   skip 1 using 2:(w005(8)) with linespoints pt 7 ps 0.8 lw 2 lc rgb "#1f77b4" title "CRBAR, warp 0.005 in", \
     ""   skip 1 using 2:(w005(9)) with linespoints pt 6 ps 0.8 lw 1 dt 4 lc rgb "#1f77b4" title "CRU, warp 0.005 in", \
     ""   skip 1 using 2:(sat01(8)) with points pt 2 ps 1.6 lw 2 lc rgb "black" title "driver saturates (warp 0.01 in)", \
     NaN with lines dt 3 lw 2 lc rgb "#d62728" title sprintf("tuned (b) %.5f in", sp01), \
     NaN with lines dt 3 lw 2 lc rgb "#1f77b4" title sprintf("tuned (c) %.5f in", sp005)
unset label 1
set xlabel "common set point (in)"
set ylabel "station A driver at its limit (% of samples, mean)"
set key top right box opaque font ",10"
set autoscale y
plot file skip 1 using 2:(w01(7))  with linespoints pt 7 ps 0.8 lw 2 lc rgb "#d62728" title "warp 0.01 in", \
     ""   skip 1 using 2:(w005(7)) with linespoints pt 7 ps 0.8 lw 2 lc rgb "#1f77b4" title "warp 0.005 in"
unset multiplot
