#!/bin/sh
# Tutorial 6 at the command line: a synthetic accelerogram written to a file
# and read back by `fracdamp sample --forcing file:`, and a rough road by
# `fracdamp ensemble --psd iso8608:`. The C side is examples/ground_motion.c.
#
# usage: examples/excitations.sh BUILD_DIR [OUT_DIR]
#   BUILD_DIR  a meson build folder of this project (e.g. build/gcc)
#   OUT_DIR    where to write rec.csv, drift.csv, road.csv (default: a
#              temporary folder, removed at the end)
set -eu
build=${1:?usage: excitations.sh BUILD_DIR [OUT_DIR]}
fracdamp=$build/lib/fracdamp
if [ $# -ge 2 ]; then
    out=$2
    mkdir -p "$out"
else
    out=$(mktemp -d)
    trap 'rm -rf "$out"' EXIT
fi

# 1. The record: 30 s at 100 Hz of envelope-modulated Kanai-Tajimi ground
#    acceleration, in g, as CSV "t,f" (a '#' comment line first).
"$build/examples/ground_motion" --record "$out/rec.csv" >/dev/null

# 2. The frame of the tutorial under it: --scale 9.81 turns g into m/s^2 and
#    --base makes the load -a_g (the equation is written in the drift x).
#    The record must cover [0, t-end]; it is interpolated linearly.
"$fracdamp" sample --forcing "file:$out/rec.csv" --base --scale 9.81 \
    --alpha 0.5 --c 0.6 --omega0 6.283185307179586 --eps 400 \
    --grid compact --dt 0.002 --t-end 30 --out "$out/drift.csv"
awk -F, 'NR > 1 { a = $2 < 0 ? -$2 : $2; if (a > peak) { peak = a; at = $1 } }
         END { printf "earthquake: peak drift %.4f m at t = %.2f s\n", peak, at }' "$out/drift.csv"

# 3. A motorcycle suspension (1.5 Hz, a = 0.5) on an ISO 8608 class C road
#    at 20 m/s, in the relative coordinate: the load is the road's vertical
#    acceleration under the wheel. 8 samples; statistics over one load
#    period 2 pi / dw = 62.83 s after 20 s of transient.
"$fracdamp" ensemble --psd iso8608:C,20 --alpha 0.5 --c 2.6 --omega0 9.42477796076938 --eps 0 \
    --grid compact --dw 0.1 --M 600 --samples 8 --t-stat 20 --t-end 82.83185307179586 \
    --every 5 --out "$out/road.csv" --stats "$out/road-stats.csv"
awk -F, 'NR == 2 { printf "road: RMS suspension travel %.3f mm over %d samples\n", 1e3 * sqrt($2), $5 }' \
    "$out/road-stats.csv"
