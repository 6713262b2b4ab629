#!/bin/sh
# The probability that each storey's drift of the 10-storey building of
# examples/building.sh exceeds 0.5 %, 1 % and 1.5 % of a 3 m storey height
# (15, 30, 45 mm) during the same earthquake (Kanai-Tajimi ground
# acceleration, Shinozuka-Sato envelope, S0 = 0.01, 30 s), with its
# fractional dampers (20 D^0.5 per storey) and without them (a 2 % viscous
# dashpot per storey instead): `fracdamp ensemble --barrier NAME=B
# --passage --peaks`. Prints P_f(30 s) per storey and level; with OUT_DIR
# and gnuplot, also draws P_f(t) of the first storey and its peak CDFs.
#
# usage: examples/reliability.sh BUILD_DIR [OUT_DIR [SAMPLES]]
#   BUILD_DIR  a meson build folder of this project (e.g. build/gcc)
#   OUT_DIR    where to write the CSV files and figures (default: temporary)
#   SAMPLES    samples per ensemble (default 200; docs/reliability.md
#              shows 10000)
set -eu
build=${1:?usage: reliability.sh BUILD_DIR [OUT_DIR [SAMPLES]]}
here=$(cd "$(dirname "$0")" && pwd)
fracdamp=$build/lib/fracdamp
samples=${3:-200}
if [ $# -ge 2 ]; then
    out=$2
    mkdir -p "$out"
else
    out=$(mktemp -d)
    trap 'rm -rf "$out"' EXIT
fi

# The frame without its dampers: each springpot becomes a dashpot of 2 %
# of critical damping for a storey (c = 0.04 sqrt(k m) = 1.26).
sed 's/^springpot \([a-z0-9]*\) \([a-z0-9]*\) c=20 alpha=0.5$/dashpot \1 \2 c=1.26/' \
    "$here/building10.model" >"$out/bare10.model"

barriers=""
for k in 1 2 3 4 5 6 7 8 9 10; do
    for b in 0.015 0.03 0.045; do
        barriers="$barriers --barrier d$k=$b"
    done
done
for frame in damped bare; do
    model=$here/building10.model
    [ $frame = bare ] && model=$out/bare10.model
    # shellcheck disable=SC2086
    "$fracdamp" ensemble --model "$model" --grid compact --dt 0.002 --t-end 30 \
        --psd kanai-tajimi:15.6,0.6 --envelope shinozuka-sato:0.13,0.5 --S0 0.01 --dw 0.2 \
        --M 500 --samples "$samples" --every 10 --t-stat 0 $barriers \
        --passage "$out/passage_$frame.csv" --peaks "$out/peaks_$frame.csv" \
        --out "$out/moments_$frame.csv"
done

# The last row of each passage file: p, lo, hi per barrier, storeys in
# order, levels 15, 30, 45 mm within a storey.
last() { tail -1 "$1" | tr ',' '\n' | awk 'NR > 1 && (NR - 2) % 3 == 0'; }
last "$out/passage_damped.csv" >"$out/pd.txt"
last "$out/passage_bare.csv" >"$out/pb.txt"
paste "$out/pd.txt" "$out/pb.txt" | awk -v n="$samples" '
    BEGIN { print "P(drift > 0.5 % / 1 % / 1.5 % of 3 m during the earthquake), " n " samples"
            print "storey   with fractional dampers    2 % viscous dashpots instead" }
    { d[NR] = $1; b[NR] = $2 }
    END { for (k = 1; k <= 10; ++k)
              printf "  %2d     %5.3f  %5.3f  %5.3f       %5.3f  %5.3f  %5.3f\n", k,
                     d[3 * k - 2], d[3 * k - 1], d[3 * k], b[3 * k - 2], b[3 * k - 1], b[3 * k] }'

if [ $# -ge 2 ] && command -v gnuplot >/dev/null 2>&1; then
    gnuplot <<GP
set terminal png size 720,432 font "DejaVuSans,10" noenhanced
set datafile separator ","
set grid
set key top left box opaque
set output "$out/passage_storey1.png"
set title "First storey: P(drift has exceeded the level by t), $samples samples"
set xlabel "t [s]"; set ylabel "P_f(t)"
plot "$out/passage_damped.csv" skip 1 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'dampers, 15 mm', \
     "" skip 1 using 1:5 with lines lw 2 lc rgb '#ff7f0e' title 'dampers, 30 mm', \
     "" skip 1 using 1:8 with lines lw 2 lc rgb '#2ca02c' title 'dampers, 45 mm', \
     "$out/passage_bare.csv" skip 1 using 1:2 with lines dt 2 lc rgb '#1f77b4' title '2 % dashpots, 15 mm', \
     "" skip 1 using 1:5 with lines dt 2 lc rgb '#ff7f0e' title '2 % dashpots, 30 mm', \
     "" skip 1 using 1:8 with lines dt 2 lc rgb '#2ca02c' title '2 % dashpots, 45 mm'
set output "$out/peaks_storey1.png"
set title "First storey: CDF of the peak drift over the earthquake"
set xlabel "peak drift [m]"; set ylabel "CDF"; set key bottom right
plot "< grep '^d1,' $out/peaks_damped.csv" using 2:3 with steps lw 2 lc rgb '#1f77b4' title 'dampers (empirical)', \
     "" using 2:4 with lines dt 2 lc rgb '#1f77b4' title 'dampers (Gumbel fit)', \
     "< grep '^d1,' $out/peaks_bare.csv" using 2:3 with steps lw 2 lc rgb '#d62728' title '2 % dashpots (empirical)', \
     "" using 2:4 with lines dt 2 lc rgb '#d62728' title '2 % dashpots (Gumbel fit)'
GP
fi
