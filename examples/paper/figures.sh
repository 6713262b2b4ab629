#!/usr/bin/env bash
# The 12 figures of the seed paper's section 3 (Figs. 3-14) from the CSV
# files of reproduce.sh: for each parameter set, a displacement and a
# velocity sample, the second moments over time, and the stationary pdfs
# with the Gaussian of the same variance; both methods overlaid.
# usage: figures.sh DATA_DIR OUT_DIR T_END SAMPLES GL_SAMPLES
set -euo pipefail
data=$1 out=$2 t_end=$3 n=$4 ngl=$5

plot() { # FILE TITLE XLABEL YLABEL PLOT-COMMAND
    gnuplot <<GP
set terminal png size 720,432 font "DejaVuSans,10" noenhanced
set output "$out/$1"
set datafile separator ","
set title "$2"
set xlabel "$3"
set ylabel "$4"
set grid
set key top right box opaque
set offsets 0, 0, graph 0.25, 0
$5
GP
}

declare -A alpha=([1]=0.3 [2]=0.6) eps=([1]=2 [2]=4) first=([1]=3 [2]=9)
for s in 1 2; do
    a=${alpha[$s]} e=${eps[$s]} f=${first[$s]}
    tag="e0 = $e, a = $a"
    num() { printf "fig%02d" $((f + $1)); }
    d="$data/set$s"
    lin() { awk -F, -v c="$1" 'NR == 2 { print $c }' "${d}_linearized.csv"; } # var x | var v
    plot "$(num 0)-displacement-sample.png" "Fig. $((f)): displacement sample ($tag)" "t [s]" "x(t)" \
        "plot [0:$t_end] '${d}_sample_gl.csv' skip 1 every 4 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'GL-Newmark', \
         '${d}_sample_maxwell.csv' skip 1 every 4 using 1:2 with lines lw 1 dt 2 lc rgb '#d62728' title 'Maxwell bank (paper grid)'"
    plot "$(num 1)-velocity-sample.png" "Fig. $((f + 1)): velocity sample ($tag)" "t [s]" "x'(t)" \
        "plot [0:$t_end] '${d}_sample_gl.csv' skip 1 every 4 using 1:3 with lines lw 2 lc rgb '#1f77b4' title 'GL-Newmark', \
         '${d}_sample_maxwell.csv' skip 1 every 4 using 1:3 with lines lw 1 dt 2 lc rgb '#d62728' title 'Maxwell bank (paper grid)'"
    # Second moment E[x^2] = mean^2 + var (N - 1) / N from the unbiased variance.
    plot "$(num 2)-displacement-second-moment.png" "Fig. $((f + 2)): displacement second moment ($tag)" \
        "t [s]" "E[x^2]" \
        "plot [0:$t_end] '${d}_moments_gl.csv' skip 1 every 4 using 1:(\$2**2 + \$3*($ngl - 1.0)/$ngl) with lines lw 2 lc rgb '#1f77b4' title 'GL-Newmark ($ngl samples)', \
         '${d}_moments_maxwell_sub.csv' skip 1 every 4 using 1:(\$2**2 + \$3*($ngl - 1.0)/$ngl) with lines lw 1 dt 2 lc rgb '#ff7f0e' title 'Maxwell bank, the same $ngl samples', \
         '${d}_moments_maxwell.csv' skip 1 every 4 using 1:(\$2**2 + \$3*($n - 1.0)/$n) with lines lw 1 lc rgb '#d62728' title 'Maxwell bank ($n samples)', \
         '${d}_transient_linear.csv' skip 1 every 4 using 1:2 with lines lw 1 lc rgb '#2ca02c' title 'linear (e0 = 0) from rest, Lyapunov', \
         '${d}_transient_linearized.csv' skip 1 using 1:2 with lines lw 1.5 lc rgb 'black' title 'statistical linearisation from rest', \
         $(lin 2) with lines lw 1 dt 3 lc rgb 'black' title 'statistical linearisation, stationary'"
    plot "$(num 3)-velocity-second-moment.png" "Fig. $((f + 3)): velocity second moment ($tag)" \
        "t [s]" "E[x'^2]" \
        "plot [0:$t_end] '${d}_moments_gl.csv' skip 1 every 4 using 1:(\$4**2 + \$5*($ngl - 1.0)/$ngl) with lines lw 2 lc rgb '#1f77b4' title 'GL-Newmark ($ngl samples)', \
         '${d}_moments_maxwell_sub.csv' skip 1 every 4 using 1:(\$4**2 + \$5*($ngl - 1.0)/$ngl) with lines lw 1 dt 2 lc rgb '#ff7f0e' title 'Maxwell bank, the same $ngl samples', \
         '${d}_moments_maxwell.csv' skip 1 every 4 using 1:(\$4**2 + \$5*($n - 1.0)/$n) with lines lw 1 lc rgb '#d62728' title 'Maxwell bank ($n samples)', \
         '${d}_transient_linear.csv' skip 1 every 4 using 1:3 with lines lw 1 lc rgb '#2ca02c' title 'linear (e0 = 0) from rest, Lyapunov', \
         '${d}_transient_linearized.csv' skip 1 using 1:3 with lines lw 1.5 lc rgb 'black' title 'statistical linearisation from rest', \
         $(lin 3) with lines lw 1 dt 3 lc rgb 'black' title 'statistical linearisation, stationary'"
    plot "$(num 4)-displacement-pdf.png" "Fig. $((f + 4)): displacement pdf, t >= t_end / 2 ($tag)" "x" "p(x)" \
        "plot '${d}_pdf_gl.csv' skip 1 using 1:2 with points pt 7 ps 0.6 lc rgb '#1f77b4' title 'GL-Newmark', \
         '${d}_pdf_maxwell.csv' skip 1 using 1:2 with lines lw 2 lc rgb '#d62728' title 'Maxwell bank', \
         '${d}_pdf_maxwell.csv' skip 1 using 1:3 with lines lw 1 dt 2 lc rgb 'black' title 'Gaussian, same variance'"
    plot "$(num 5)-velocity-pdf.png" "Fig. $((f + 5)): velocity pdf, t >= t_end / 2 ($tag)" "x'" "p(x')" \
        "plot '${d}_pdf_gl.csv' skip 1 using 4:5 with points pt 7 ps 0.6 lc rgb '#1f77b4' title 'GL-Newmark', \
         '${d}_pdf_maxwell.csv' skip 1 using 4:5 with lines lw 2 lc rgb '#d62728' title 'Maxwell bank', \
         '${d}_pdf_maxwell.csv' skip 1 using 4:6 with lines lw 1 dt 2 lc rgb 'black' title 'Gaussian, same variance'"
done
