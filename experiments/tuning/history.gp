# Evaluation history of study (a), `amcd tune --tune kaa,kar --objective gprms`, from
# out/gains_history.csv. Run by run.sh in this directory, which passes term, tkaa, tkar (tuned
# gains), bgprms, tgprms (baseline and tuned largest GPRMS).
if (!exists("term")) term = "pngcairo"
if (term eq "pngcairo") {
    set terminal pngcairo size 1400,620 enhanced font "Sans,11"
} else {
    set terminal png size 1400,620 enhanced
}
set output "history.png"
set datafile separator ","
set datafile commentschars "#"
file = "out/gains_history.csv"
# columns: 1 evaluation, 3 stage, 4 kaa, 5 kar, 11 feasible, 14 gprms (empty: rejected by the
# linear checks before the nonlinear run)
feas(c)  = strcol(11) eq "1" ? column(c) : NaN
infe(c)  = (strcol(11) eq "0" && strcol(14) ne "") ? column(c) : NaN
rej(c)   = (strcol(14) eq "") ? column(c) : NaN
ymark = 1.15e-3

set multiplot layout 1,2 title "amcd tune, study (a): KAA, KAR for the least GPRMS, spin-up 0 -> 1000 rpm (dt 0.5 ms, axial warp 0.005 in); direct-l (global) + bobyqa (local)"

# --- left: objective versus evaluation index
set key top right box opaque font ",10"
set grid
set logscale y
set yrange [1e-3:2e-2]
set ytics (0.001, 0.002, 0.003, 0.005, 0.0075, 0.01, 0.02)
set format y "%.4f"
set xlabel "evaluation"
set ylabel "objective: largest GPRMS (in, log scale)"
set arrow 1 from graph 0, first bgprms to graph 1, first bgprms nohead dt 2 lw 1.5 lc rgb "gray30"
set label 1 sprintf("listing's gains %.2e in", bgprms) at graph 0.02, first bgprms*1.07 left tc rgb "gray30"
set arrow 2 from graph 0, first tgprms to graph 1, first tgprms nohead dt 3 lw 1.5 lc rgb "#2ca02c"
set label 2 sprintf("tuned %.2e in", tgprms) at graph 0.02, first tgprms*0.92 left tc rgb "#2ca02c"
set label 3 "rejected by the linear checks (no nonlinear run)" at graph 0.98, first ymark*1.12 right font ",9" tc rgb "gray40"
plot file skip 1 using 1:(strcol(3) eq "global" ? feas(14) : NaN) with points pt 7 ps 0.9 lc rgb "#1f77b4" title "feasible, global stage", \
     ""   skip 1 using 1:(strcol(3) eq "local" ? feas(14) : NaN)  with points pt 7 ps 0.9 lc rgb "#ff7f0e" title "feasible, local stage", \
     ""   skip 1 using 1:(infe(14)) with points pt 2 ps 1.3 lw 2 lc rgb "#d62728" title "infeasible (CRU >= CRLIM, touchdown, ...)", \
     ""   skip 1 using 1:(rej(1) * 0 + ymark) with points pt 8 ps 1.1 lc rgb "gray40" title "rejected (sensitivity peak outside zone A)"
unset arrow 1; unset arrow 2; unset label 1; unset label 2; unset label 3

# --- right: KAA versus KAR coloured by the objective
unset logscale y
set autoscale y
set yrange [0:130]
set ytics auto
set format y "%g"
set xrange [1500:20500]
set xlabel "KAA (A/ft)"
set ylabel "KAR (A*s/ft)"
set logscale cb
set cbrange [2e-3:1.2e-2]
set cblabel "largest GPRMS (in)"
set format cb "%.4f"
set cbtics (0.002, 0.003, 0.004, 0.005, 0.0075, 0.01)
set palette defined (0 "#2c105c", 1 "#3b528b", 2 "#21918c", 3 "#5ec962", 4 "#fde725")
set key bottom right box opaque font ",10"
set arrow 3 from graph 0, first 120 to graph 1, first 120 nohead dt 2 lw 1.5 lc rgb "black"
set label 4 "upper bound KAR = 120" at graph 0.02, first 124 left font ",9"
plot file skip 1 using 4:5:(feas(14)) with points pt 7 ps 1.3 lc palette title "feasible (colour: GPRMS)", \
     ""   skip 1 using 4:(infe(5)) with points pt 2 ps 1.3 lw 2 lc rgb "#d62728" title "infeasible", \
     ""   skip 1 using 4:(rej(5)) with points pt 8 ps 1.1 lc rgb "gray40" title "rejected by linear checks", \
     "+" using (5965):(20.2) every ::0::0 with points pt 3 ps 3 lw 2 lc rgb "black" title "listing (5965, 20.2)", \
     "+" using (tkaa):(tkar) every ::0::0 with points pt 6 ps 3 lw 3 lc rgb "#d62728" title sprintf("tuned (%.0f, %.1f)", tkaa, tkar)
unset multiplot
