# gnuplot script of docs/accuracy-dt.png, from table 2 of the golden output
# of examples/accuracy_study.c: gnuplot docs/accuracy-dt.gp
set terminal png size 760,560 font "DejaVuSans,10" noenhanced
set output "docs/accuracy-dt.png"
set title "x'' + D^a x + x = cos(1.2 t) from rest: max |x - x_exact| / rms over [0, 50]"
set xlabel "dt"
set ylabel "error"
set logscale xy
set format y "1e%T"
set grid
set key below maxrows 3 font ",9"
set xrange [0.00045:0.0022]
set yrange [1e-10:2e-4]
# One curve: the rows of table 2 for alpha a, bank b and tolerance t as (dt, error).
curve(a, b, t) = sprintf("< awk '/^# 2[.]/{on=1; next} /^# 3[.]/{on=0} on && !/^#/ && $1 == %s && $3 == \"%s\" && $4 == \"%s\" { print 0.002, $6; print 0.001, $7; print 0.0005, $9 }' examples/golden/accuracy_study.out", a, b, t)
plot for [a in "0.3 0.5 0.6"] curve(a, "compact-tail", "1e-08") with linespoints pt 7 dt 2 title "compact-tail 1e-8, a = ".a, \
     for [a in "0.3 0.5 0.6"] curve(a, "split", "1e-08") with linespoints pt 5 title "split 1e-8, a = ".a, \
     for [a in "0.3 0.5 0.6"] curve(a, "split", "1e-10") with linespoints pt 9 title "split 1e-10, a = ".a
