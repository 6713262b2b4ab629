# gnuplot script of docs/accuracy-states.png, from the golden output of
# examples/accuracy_study.c: gnuplot docs/accuracy-states.gp
set terminal png size 760,560 font "DejaVuSans,10" noenhanced
set output "docs/accuracy-states.png"
set title "Maxwell banks for D^a: error versus number of states (dt = 0.002, T = 200 s)"
set xlabel "states"
set ylabel "max relative error"
set logscale xy
set format y "1e%T"
set grid
set key below maxrows 5 font ",9"
set xrange [6:500]
set yrange [1e-11:3]
f = "examples/golden/accuracy_study.out"
plot f using ($1==0.3 && strcol(2) eq "compact" ? $4 : 1/0):5 with linespoints pt 7 lc rgb '#1f77b4' title "compact / split, a = 0.3: kernel on [dt, T]", \
     f using ($1==0.6 && strcol(2) eq "compact" ? $4 : 1/0):5 with linespoints pt 5 lc rgb '#d62728' title "compact / split, a = 0.6: kernel on [dt, T]", \
     f using ($1==0.3 && strcol(2) eq "compact" ? $4 : 1/0):6 with linespoints pt 6 dt 2 lc rgb '#1f77b4' title "compact-tail, a = 0.3: G(w), w in [0.05, 25]", \
     f using ($1==0.6 && strcol(2) eq "compact" ? $4 : 1/0):6 with linespoints pt 4 dt 2 lc rgb '#d62728' title "compact-tail, a = 0.6: G(w), w in [0.05, 25]", \
     f using ($1==0.3 && strcol(2) eq "compact" ? $4 : 1/0):7 with linespoints pt 2 dt 3 lc rgb '#1f77b4' title "split, a = 0.3: G(w)", \
     f using ($1==0.6 && strcol(2) eq "compact" ? $4 : 1/0):7 with linespoints pt 3 dt 3 lc rgb '#d62728' title "split, a = 0.6: G(w)", \
     f using (strcol(2) eq "paper" ? $4 : 1/0):5 with points pt 9 ps 1.5 lc rgb 'black' title "paper grid: kernel (a = 0.3, 0.6)", \
     f using (strcol(2) eq "paper" ? $4 : 1/0):6 with points pt 8 ps 1.5 lc rgb 'black' title "paper grid: G(w)", \
     f using (strcol(2) eq "log48" ? $4 : 1/0):5 with points pt 13 ps 1.5 lc rgb '#2ca02c' title "log-spaced 48 + tails: kernel", \
     f using (strcol(2) eq "log48" ? $4 : 1/0):6 with points pt 12 ps 1.5 lc rgb '#2ca02c' title "log-spaced 48 + tails: G(w)"
