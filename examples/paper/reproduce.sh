#!/usr/bin/env bash
# Reproduce the seed paper's numerical study end to end (its section 3,
# Figs. 3-14): the fractionally damped Duffing oscillator under the spectral
# white-noise load of eq. (29), by the Maxwell bank with RK4 on the paper's
# grid and by the GL-Newmark reference on the same samples, plus a control
# run at e0 = 0 against the exact linear variances. Every Maxwell run names
# its grid (--grid paper | compact): the default is compact since 1.2.
#
# usage: examples/paper/reproduce.sh [--samples N] [--gl-samples N]
#            [--threads N] [--out DIR]
#   --samples N     Maxwell-bank samples per parameter set (default 1000), with
#                   the paper's grid and with the compact bank of ours
#   --gl-samples N  GL-Newmark samples per set (default: as many as --samples;
#                   a GL sample costs ~0.015-0.02 s, as one on the paper
#                   grid, docs/performance.md; the first N samples have the
#                   same phases as the Maxwell ones, and the report compares
#                   the two methods on exactly those)
#   --threads N     worker threads (default: all cores; results do not depend on it)
#   --out DIR       output folder (default paper-output)
# Testing knobs: --t-end T (default 200), --fracdamp PROGRAM (use a built
# program instead of building one).
#
# On a fresh Debian 12 machine as root it installs what is missing (build
# tools, gnuplot-nox) and builds the library in release mode first.
set -euo pipefail

samples=1000 gl_samples="" threads="" out=paper-output t_end=200 fracdamp=""
die() { echo "reproduce.sh: $*" >&2; exit 2; }
need_count() { [[ $2 =~ ^[1-9][0-9]*$ ]] || die "$1: expected a whole number >= 1, got '$2'"; }
while [ $# -gt 0 ]; do
    [ $# -ge 2 ] || die "$1: needs a value"
    case $1 in
    --samples) need_count "$1" "$2"; samples=$2 ;;
    --gl-samples) need_count "$1" "$2"; gl_samples=$2 ;;
    --threads) need_count "$1" "$2"; threads=$2 ;;
    --out) out=$2 ;;
    --t-end) [[ $2 =~ ^[0-9]+([.][0-9]+)?$ ]] || die "$1: expected a number, got '$2'"; t_end=$2 ;;
    --fracdamp) fracdamp=$2 ;;
    *) die "unknown option '$1'" ;;
    esac
    shift 2
done
[ -n "$gl_samples" ] && [ "$gl_samples" -le "$samples" ] || gl_samples=$samples

root=$(cd "$(dirname "$0")/../.." && pwd)
if [ -z "$fracdamp" ]; then
    sh "$root/.ci/ensure-packages.sh" meson ninja-build pkg-config gcc libc6-dev gnuplot-nox \
        liblapacke-dev libblas-dev
    if [ -d "$root/build/release" ]; then
        meson setup --reconfigure "$root/build/release" --buildtype=release -Dtests=false >/dev/null
    else
        meson setup "$root/build/release" --buildtype=release -Dtests=false >/dev/null
    fi
    ninja -C "$root/build/release" >/dev/null
    fracdamp="$root/build/release/lib/fracdamp"
else
    sh "$root/.ci/ensure-packages.sh" gnuplot-nox
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
data="$out/data"
mkdir -p "$data"
# Moments that a run must write but nobody reads go here, never to a device.
unused="$data/unused-moments.csv"
thread_opt=()
[ -n "$threads" ] && thread_opt=(--threads "$threads")
nthreads=${threads:-$(nproc)}

# The paper's settings (section 3).
common=(--omega0 1 --c 1 --S0 0.15915494309189535 --dw 0.05 --M 500 --dt 0.002
        --t-end "$t_end" --seed 1 --forcing spectral)
every=10 # rows every 0.02 s
period=$(awk 'BEGIN { printf "%.10f", 2 * atan2(0, -1) / 0.05 }')
log() { echo "[$(date +%H:%M:%S)] $*" >&2; }

# run_timed NAME CMD...: run, record wall seconds in $data/NAME.time.
run_timed() {
    local name=$1
    shift
    local t0 t1
    t0=$(date +%s.%N)
    "$@"
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f\n", b - a }' >"$data/$name.time"
}

sets=(1 2)
declare -A alpha=([1]=0.3 [2]=0.6) eps=([1]=2 [2]=4)
total0=$(date +%s.%N)
for s in "${sets[@]}"; do
    a=${alpha[$s]} e=${eps[$s]}
    p=(--alpha "$a" --eps "$e" "${common[@]}")
    log "set $s (a = $a, e0 = $e): one sample with each method"
    run_timed "set${s}_sample_maxwell" "$fracdamp" sample "${p[@]}" --grid paper --every "$every" --out "$data/set${s}_sample_maxwell.csv"
    run_timed "set${s}_sample_gl" "$fracdamp" sample "${p[@]}" --method gl --every "$every" --out "$data/set${s}_sample_gl.csv"
    log "set $s: Maxwell bank, paper grid, $samples samples"
    run_timed "set${s}_maxwell" "$fracdamp" ensemble "${p[@]}" --grid paper --samples "$samples" "${thread_opt[@]}" \
        --every "$every" --out "$data/set${s}_moments_maxwell.csv" --pdf "$data/set${s}_pdf_maxwell.csv" \
        --stats "$data/set${s}_stats_maxwell.csv"
    if [ "$gl_samples" -eq "$samples" ]; then # the GL samples are all of them
        cp "$data/set${s}_moments_maxwell.csv" "$data/set${s}_moments_maxwell_sub.csv"
        cp "$data/set${s}_stats_maxwell.csv" "$data/set${s}_stats_maxwell_sub.csv"
    else
        log "set $s: Maxwell bank on the GL samples ($gl_samples)"
        "$fracdamp" ensemble "${p[@]}" --grid paper --samples "$gl_samples" "${thread_opt[@]}" \
            --every "$every" --out "$data/set${s}_moments_maxwell_sub.csv" --stats "$data/set${s}_stats_maxwell_sub.csv"
    fi
    log "set $s: compact Maxwell bank (tol 1e-6), $samples samples"
    run_timed "set${s}_compact" "$fracdamp" ensemble "${p[@]}" --grid compact --samples "$samples" "${thread_opt[@]}" \
        --every "$every" --out "$data/set${s}_moments_compact.csv" --pdf "$data/set${s}_pdf_compact.csv" \
        --stats "$data/set${s}_stats_compact.csv"
    if [ "$gl_samples" -eq "$samples" ]; then
        cp "$data/set${s}_stats_compact.csv" "$data/set${s}_stats_compact_sub.csv"
    else
        "$fracdamp" ensemble "${p[@]}" --grid compact --samples "$gl_samples" "${thread_opt[@]}" --every "$every" \
            --out "$unused" --stats "$data/set${s}_stats_compact_sub.csv"
    fi
    log "set $s: GL-Newmark, $gl_samples samples"
    run_timed "set${s}_gl" "$fracdamp" ensemble "${p[@]}" --method gl --samples "$gl_samples" "${thread_opt[@]}" \
        --every "$every" --out "$data/set${s}_moments_gl.csv" --pdf "$data/set${s}_pdf_gl.csv" \
        --stats "$data/set${s}_stats_gl.csv"

    # Control: e0 = 0 against sum_k 2 S0 dw |H(w_k)|^2. The window is one
    # full period of the load, over which the random-phase cross terms
    # vanish for every sample: 4 samples measure the method, not the draw.
    t_stat=$(awk -v T="$t_end" -v P="$period" 'BEGIN { s = T - P; printf "%.10f", (s > 0 ? s : T / 2) }')
    log "set $s: control run at e0 = 0"
    for m in maxwell gl compact; do
        how=(--method "$m")
        [ $m = maxwell ] && how=(--method maxwell --grid paper)
        [ $m = compact ] && how=(--method maxwell --grid compact)
        "$fracdamp" ensemble --alpha "$a" --eps 0 "${common[@]}" "${how[@]}" --samples 4 "${thread_opt[@]}" \
            --every 5 --t-stat "$t_stat" --out "$unused" --stats "$data/set${s}_control_$m.csv"
    done
    # Without sampling (docs/moments.md): the stationary moments by
    # statistical linearisation over the load's own harmonics, and the
    # linear (e0 = 0) covariance from rest by the Lyapunov equation of the
    # compact bank's model under the white noise the harmonics sample.
    log "set $s: moments without sampling"
    run_timed "set${s}_linearized" "$fracdamp" moments --alpha "$a" --eps "$e" "${common[@]}" \
        --linearize --out "$data/set${s}_linearized.csv"
    "$fracdamp" moments --alpha "$a" --eps 0 "${common[@]}" --grid compact --transient \
        --every "$every" --out "$data/set${s}_transient_linear.csv"
    # Linearised from rest, k_eq following E[x^2](t): rows every 0.1 s (the
    # covariance step; halving it moves var x by 5e-4 at t = 5).
    "$fracdamp" moments --alpha "$a" --eps "$e" "${common[@]}" --grid compact --transient \
        --linearize --every 50 --out "$data/set${s}_transient_linearized.csv"
    awk -v a="$a" 'BEGIN {
        pi = atan2(0, -1); S0 = 1 / (2 * pi); dw = 0.05
        for (k = 1; k <= 500; k++) {
            w = k * dw; m = w ^ a; re = 1 - w * w + m * cos(a * pi / 2); im = m * sin(a * pi / 2)
            h2 = 1 / (re * re + im * im); vx += 2 * S0 * dw * h2; vv += 2 * S0 * dw * w * w * h2
        }
        printf "var_x,var_v\n%.17g,%.17g\n", vx, vv
    }' >"$data/set${s}_control_exact.csv"
done
rm -f "$unused"
total1=$(date +%s.%N)
awk -v a="$total0" -v b="$total1" 'BEGIN { printf "%.1f\n", b - a }' >"$data/total.time"

log "figures"
bash "$root/examples/paper/figures.sh" "$data" "$out" "$t_end" "$samples" "$gl_samples"
log "report"
bash "$root/examples/paper/report.sh" "$data" "$out" "$samples" "$gl_samples" "$nthreads" "$t_end" >"$out/report.md"
log "done: $out/report.md and $(ls "$out"/*.png | wc -l) figures"
