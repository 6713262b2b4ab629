#!/bin/sh
# A 10-storey building with a fractional damper in every storey, under an
# earthquake: Kanai-Tajimi ground acceleration (ground filter 15.6 rad/s,
# damping 0.6) modulated by a Shinozuka-Sato envelope (0.13, 0.5: peak at
# 3.6 s), 100 samples of 30 s through `fracdamp ensemble --model`. It prints
# each storey's largest drift standard deviation over time and when it
# occurs - the nonstationary statistics a design check starts from - and the
# roof's.
#
# usage: examples/building.sh BUILD_DIR [OUT_DIR]
#   BUILD_DIR  a meson build folder of this project (e.g. build/gcc)
#   OUT_DIR    where to write the CSV files (default: a temporary folder)
set -eu
build=${1:?usage: building.sh BUILD_DIR [OUT_DIR]}
here=$(cd "$(dirname "$0")" && pwd)
fracdamp=$build/lib/fracdamp
if [ $# -ge 2 ]; then
    out=$2
    mkdir -p "$out"
else
    out=$(mktemp -d)
    trap 'rm -rf "$out"' EXIT
fi

# S0 = 0.01 gives a ground acceleration of about 1 m/s^2 RMS at the peak of
# the envelope. Compact banks (one per damper, 1e-6) stepped by ETD-RK4.
"$fracdamp" ensemble --model "$here/building10.model" --grid compact --dt 0.002 --t-end 30 \
    --psd kanai-tajimi:15.6,0.6 --envelope shinozuka-sato:0.13,0.5 --S0 0.01 --dw 0.2 --M 500 \
    --samples 100 --every 10 --out "$out/moments.csv" --stats "$out/stats.csv"

# moments.csv: t, then 4 columns per floor (mean_x, var_x, mean_v, var_v),
# then 2 per drift (mean_x, var_x): floor 10's var_x is column 39, drift
# k's column 41 + 2 k.
awk -F, 'NR == 1 { next }
         { for (k = 1; k <= 10; ++k) { s = sqrt($(41 + 2 * k)); if (s > peak[k]) { peak[k] = s; at[k] = $1 } }
           r = sqrt($(3 + 4 * 9)); if (r > roof) { roof = r; roof_at = $1 } }
         END { print "storey  largest drift std (mm)  at t (s)"
               for (k = 1; k <= 10; ++k) printf "  %2d        %7.2f            %5.2f\n", k, 1e3 * peak[k], at[k]
               printf "roof displacement std: largest %.1f mm at t = %.2f s\n", 1e3 * roof, roof_at }' \
    "$out/moments.csv"
