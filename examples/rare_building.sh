#!/bin/sh
# The engineer's question of docs/rare-events.md: what is the probability
# that the first-storey drift of a 4-storey building with fractional
# dampers (examples/building4.model) exceeds 1 % of its 3 m height (0.03)
# within the 20 s of a design earthquake (a Kanai-Tajimi ground
# acceleration, S0 = 0.002, under a Shinozuka-Sato envelope)?
#
#  1. `fracdamp rare` (subset simulation) with the dampers and with 2 %
#     viscous dashpots instead, down to the barrier, with the CCDF of the
#     peak drift and its approximate 95 % band from the levels' c.o.v.;
#  2. the check a reachable barrier allows: subset simulation against
#     plain Monte Carlo (`--estimator mc`) at 0.015;
#  3. the three estimates a new user reaches for first, from one ensemble
#     of 2000 samples: its count at 0.03, a Gumbel fit of its peaks, and
#     Poisson up-crossings at Rice's rate.
# The spectral load has Gaussian amplitudes (--amplitudes gaussian): the
# random-phase sum of 500 cosines is bounded, its far tail too thin.
# With OUT_DIR and gnuplot, also draws the CCDFs (rare-ccdf.png).
#
# usage: examples/rare_building.sh BUILD_DIR [OUT_DIR [N [MC]]]
#   N   samples per level (default 1000)
#   MC  samples of the plain Monte Carlo and the ensemble (default 2000)
set -eu
build=${1:?usage: rare_building.sh BUILD_DIR [OUT_DIR [N [MC]]]}
here=$(cd "$(dirname "$0")" && pwd)
fracdamp=$build/lib/fracdamp
n=${3:-1000}
mc=${4:-2000}
if [ $# -ge 2 ]; then
    out=$2
    mkdir -p "$out"
else
    out=$(mktemp -d)
    trap 'rm -rf "$out"' EXIT
fi

# The frame without its dampers: a 2 % dashpot per storey (c = 0.04 sqrt(k m)).
sed 's/^springpot \([a-z0-9]*\) \([a-z0-9]*\) c=20 alpha=0.5$/dashpot \1 \2 c=1.26/' \
    "$here/building4.model" >"$out/bare4.model"

load="--dt 0.005 --t-end 20 --every 2 --psd kanai-tajimi:15.6,0.6 --S0 0.002 --dw 0.2 --M 500
      --envelope shinozuka-sato:0.13,0.5 --amplitudes gaussian --seed 11"

# The bare frame also to 0.05, for its CCDF down to the same depth
# (--ccdf keeps a quantity's highest barrier's estimate).
deep_damped=0.03 deep_bare=0.045
for frame in damped bare; do
    model=$here/building4.model deep=$deep_damped
    [ $frame = bare ] && model=$out/bare4.model deep=$deep_bare
    also=""
    [ "$deep" != 0.03 ] && also="--barrier d1=$deep"
    # shellcheck disable=SC2086
    "$fracdamp" rare --model "$model" $load --level-samples "$n" --barrier d1=0.03 $also \
        --out "$out/rare_$frame.csv" --trace "$out/trace_$frame.csv" \
        --ccdf "$out/ccdf_$frame.csv" --quiet
done

# 2. Subset simulation against plain Monte Carlo where both can count.
# shellcheck disable=SC2086
"$fracdamp" rare --model "$here/building4.model" $load --level-samples "$n" \
    --barrier d1=0.015 --out "$out/check_subset.csv" --quiet
# shellcheck disable=SC2086
"$fracdamp" rare --model "$here/building4.model" $load --estimator mc --samples "$mc" \
    --barrier d1=0.015 --out "$out/check_mc.csv" --quiet

# 3. One ensemble: passage, peaks over the whole record, up-crossings.
# shellcheck disable=SC2086
"$fracdamp" ensemble --model "$here/building4.model" $load --samples "$mc" --t-stat 0 \
    --barrier d1=0.03 --peak-window run --passage "$out/passage.csv" \
    --peaks "$out/peaks.csv" --crossings "$out/crossings.csv" --out "$out/moments.csv" \
    --quiet 2>"$out/ensemble.err"

row() { tail -1 "$1"; }
echo "P(first-storey drift >= 0.03 within 20 s)"
sed -n 2p "$out/rare_damped.csv" | awk -F, '{ printf "  subset simulation, fractional dampers: %.2e  c.o.v. %.2f  95 %% [%.2e, %.2e]  %d levels, %d samples\n", $3, $4, $5, $6, $7, $8 }'
sed -n 2p "$out/rare_bare.csv" | awk -F, '{ printf "  subset simulation, 2 %% dashpots:       %.2e  c.o.v. %.2f  95 %% [%.2e, %.2e]  %d levels, %d samples\n", $3, $4, $5, $6, $7, $8 }'
tail -1 "$out/rare_bare.csv" | awk -F, '{ printf "  (2 %% dashpots, drift >= %s: %.2e  c.o.v. %.2f)\n", $2, $3, $4 }'
echo "Check at 0.015 (fractional dampers)"
row "$out/check_subset.csv" | awk -F, '{ printf "  subset simulation:  %.2e  c.o.v. %.2f  (%d samples)\n", $3, $4, $8 }'
row "$out/check_mc.csv" | awk -F, '{ printf "  plain Monte Carlo:  %.2e  c.o.v. %.2f  95 %% [%.2e, %.2e]  (%d samples)\n", $3, $4, $5, $6, $8 }'
echo "What one ensemble of $mc samples suggests at 0.03 (fractional dampers)"
row "$out/passage.csv" | awk -F, -v n="$mc" '{ printf "  plain count:        %d of %d (95 %% upper bound %.1e)\n", $2 * n + 0.5, n, $4 }'
# Gumbel: -ln(-ln G(x)) = (x - loc) / scale from two rows of the fit.
grep '^d1,' "$out/peaks.csv" | awk -F, '
    $4 > 0.01 && $4 < 0.99 { x[++k] = $2; z[k] = -log(-log($4)) }
    END { s = (x[k] - x[1]) / (z[k] - z[1]); loc = x[1] - s * z[1]
          printf "  Gumbel fit of the peaks: %.1e\n", 1 - exp(-exp(-(0.03 - loc) / s)) }'
# Poisson: both barriers +-b, each at Rice's rate from the window's variances.
awk -F, 'NR == 2 { printf "  Poisson at Rice rate:    %.1e\n", 1 - exp(-2 * $5 * 20) }' \
    "$out/crossings.csv"

# The CCDF and its band: at each level's threshold the product of the
# level probabilities, and exp(+-1.96 sqrt(ln(1 + cov^2))) with cov^2 the
# sum of the levels' cov^2 so far.
for frame in damped bare; do
    deep=$deep_damped
    [ $frame = bare ] && deep=$deep_bare
    awk -F, -v b="$deep" 'NR > 1 && $2 == b { p = ($3 == 0 ? $5 : p * $5); c2 = ($3 == 0 ? 0 : c2) + $6 * $6
                      s = sqrt(log(1 + c2)); printf "%.17g,%.17g,%.17g,%.17g\n", $4, p, p * exp(-1.96 * s), p * exp(1.96 * s) }' \
        "$out/trace_$frame.csv" >"$out/band_$frame.csv"
done

if [ $# -ge 2 ] && command -v gnuplot >/dev/null 2>&1; then
    gnuplot <<GP
set terminal png size 720,480 font "DejaVuSans,10" noenhanced
set datafile separator ","
set output "$out/rare-ccdf.png"
set logscale y
set format y "1e%T"
set grid
set key bottom left box opaque
set title "First-storey drift: P(peak over 20 s > d), subset simulation, N = $n per level"
set xlabel "peak drift d [m]"; set ylabel "P(peak > d)"
set yrange [1e-8:1]
set xrange [0:0.05]
set arrow from 0.03, graph 0 to 0.03, graph 1 nohead dt 3
plot "< grep '^d1,' $out/ccdf_damped.csv" using 2:3 with lines lw 2 lc rgb '#1f77b4' title 'fractional dampers', \
     "$out/band_damped.csv" using 1:2:3:4 with yerrorbars lc rgb '#1f77b4' pt 7 ps 0.6 title 'levels, approx. 95 % band', \
     "< grep '^d1,' $out/ccdf_bare.csv" using 2:3 with lines lw 2 lc rgb '#d62728' title '2 % dashpots', \
     "$out/band_bare.csv" using 1:2:3:4 with yerrorbars lc rgb '#d62728' pt 7 ps 0.6 notitle
GP
fi
