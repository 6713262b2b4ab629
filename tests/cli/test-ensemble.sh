#!/bin/sh
# fracdamp ensemble through the built program: byte-identical files for any
# thread count, headers, bad input, divergence. One TAP line per case.
# usage: test-ensemble.sh FRACDAMP_PROGRAM
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
fail() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }

expect_usage() { # DESC OPTION ARGS...
    desc=$1 opt=$2
    shift 2
    rm -f "$tmp/m.csv" "$tmp/p.csv"
    "$bin" ensemble --out "$tmp/m.csv" --pdf "$tmp/p.csv" "$@" >/dev/null 2>"$tmp/stderr"
    rc=$?
    if [ $rc -ne 2 ]; then
        fail "$desc" "exit $rc, expected 2" "$(cat "$tmp/stderr")"
    elif [ "$(wc -l <"$tmp/stderr")" -ne 1 ] || ! grep -q -- "$opt" "$tmp/stderr"; then
        fail "$desc" "stderr should be one line naming $opt:" "$(cat "$tmp/stderr")"
    elif [ -e "$tmp/m.csv" ] || [ -e "$tmp/p.csv" ] || ls -A "$tmp" | grep -q '^\.fracdamp-'; then
        fail "$desc" "an output file was left behind"
    else
        pass "$desc"
    fi
}

small="--samples 6 --t-end 10 --every 25 --M 100"
"$bin" ensemble --help | grep -q -- '--samples' && pass "ensemble --help" || fail "ensemble --help"

for m in maxwell gl; do
    # shellcheck disable=SC2086
    "$bin" ensemble $small --method $m --threads 1 --out "$tmp/m1.csv" --pdf "$tmp/p1.csv" &&
        "$bin" ensemble $small --method $m --threads 2 --out "$tmp/m2.csv" --pdf "$tmp/p2.csv" &&
        "$bin" ensemble $small --method $m --threads 3 --out "$tmp/m3.csv" --pdf "$tmp/p3.csv"
    rc=$?
    if [ $rc -eq 0 ] && cmp -s "$tmp/m1.csv" "$tmp/m2.csv" && cmp -s "$tmp/p1.csv" "$tmp/p2.csv" &&
        cmp -s "$tmp/m1.csv" "$tmp/m3.csv" && cmp -s "$tmp/p1.csv" "$tmp/p3.csv"; then
        pass "$m: --threads 1, 2, 3 write byte-identical files"
    else
        fail "$m: --threads 1, 2, 3 write byte-identical files" "exit $rc"
    fi
done
[ "$(head -n 1 "$tmp/m1.csv")" = "t,mean_x,var_x,mean_v,var_v" ] && [ "$(wc -l <"$tmp/m1.csv")" -eq 202 ] &&
    pass "moments CSV header and one row every K steps" || fail "moments CSV header and one row every K steps"
[ "$(head -n 1 "$tmp/p1.csv")" = "x,pdf_x,gauss_x,v,pdf_v,gauss_v" ] && [ "$(wc -l <"$tmp/p1.csv")" -eq 101 ] &&
    pass "pdf CSV header and one row per bin" || fail "pdf CSV header and one row per bin"
# shellcheck disable=SC2086
"$bin" ensemble $small --bins 7 --t-stat 8 --pdf "$tmp/p7.csv" >"$tmp/stdout.csv" &&
    [ "$(wc -l <"$tmp/p7.csv")" -eq 8 ] && [ "$(wc -l <"$tmp/stdout.csv")" -eq 202 ] &&
    pass "--bins, --t-stat, moments to standard output" || fail "--bins, --t-stat, moments to standard output"
# shellcheck disable=SC2086
"$bin" ensemble $small --stats "$tmp/st.csv" --out "$tmp/st-m.csv" &&
    [ "$(head -n 1 "$tmp/st.csv")" = "mean_x,var_x,mean_v,var_v,samples,t_stat,t_end,outside_x,outside_v" ] &&
    [ "$(sed -n 2p "$tmp/st.csv" | cut -d, -f5-7)" = "6,5,10" ] &&
    pass "--stats: one row of pooled window statistics" || fail "--stats: one row of pooled window statistics"
expect_usage "stats directory missing" "--stats" $small --stats "$tmp/none/s.csv"
# shellcheck disable=SC2086
"$bin" ensemble $small --seed 9 --out "$tmp/s9.csv" && ! cmp -s "$tmp/s9.csv" "$tmp/m1.csv" &&
    pass "another seed gives other statistics" || fail "another seed gives other statistics"

expect_usage "samples = 0" "--samples" $small --samples 0
expect_usage "threads = 0" "--threads" $small --threads 0
expect_usage "threads not a number" "--threads" $small --threads two
expect_usage "threads = 2^64 - 1 (once taken as not given)" "--threads" $small --threads 18446744073709551615
expect_usage "threads beyond 2^64" "--threads" $small --threads 99999999999999999999
expect_usage "samples beyond 2^53 (would run for ever)" "--samples" $small --samples 18446744073709551615
expect_usage "bins = 0" "--bins" $small --bins 0
expect_usage "t-stat beyond t-end" "--t-stat" $small --t-stat 11
expect_usage "t-stat negative" "--t-stat" $small --t-stat -1
expect_usage "unknown option" "--frobnicate" $small --frobnicate 1
expect_usage "alpha out of range" "--alpha" $small --alpha 2
expect_usage "pdf directory missing" "--pdf" $small --pdf "$tmp/none/p.csv"
expect_usage "dt beyond RK4 stability" "--dt" $small --dt 0.01

# A modulated load through the ensemble: reproducible for any thread count,
# and once the trapezoid has ended (t = 30) the variance decays: at t = 60
# it is below 1e-3 of its peak (measured 1e-5: the free oscillator's decay).
env="--samples 8 --t-end 60 --every 500 --M 200 --grid compact --envelope trapezoid:5,20,30"
# shellcheck disable=SC2086
"$bin" ensemble $env --threads 1 --out "$tmp/e1.csv" --pdf "$tmp/ep1.csv" &&
    "$bin" ensemble $env --threads 2 --out "$tmp/e2.csv" --pdf "$tmp/ep2.csv" &&
    cmp -s "$tmp/e1.csv" "$tmp/e2.csv" && cmp -s "$tmp/ep1.csv" "$tmp/ep2.csv" &&
    awk -F, 'NR > 1 && $3 > peak { peak = $3 } $1 == 60 { last = $3 }
             END { exit !(peak > 0 && last < 1e-3 * peak) }' "$tmp/e1.csv" &&
    pass "--envelope through the ensemble: thread-independent, decays after the load" ||
    fail "--envelope through the ensemble: thread-independent, decays after the load"
expect_usage "bad envelope" "--envelope" $small --envelope trapezoid:1,2

echo keep >"$tmp/keep.csv"
"$bin" ensemble --samples 4 --t-end 60 --eps -1 --c 0.2 --S0 0.5 --dw 0.2 --M 40 --dt 0.005 \
    --out "$tmp/keep.csv" --pdf "$tmp/dpdf.csv" 2>"$tmp/stderr"
rc=$?
if [ $rc -eq 3 ] && [ "$(cat "$tmp/keep.csv")" = keep ] && [ ! -e "$tmp/dpdf.csv" ] &&
    grep -q 'sample [0-9]* diverged' "$tmp/stderr"; then
    pass "a diverging sample: exit 3, named, no files written"
else
    fail "a diverging sample: exit 3, named, no files written" "exit $rc" "$(cat "$tmp/stderr")"
fi

echo "1..$n"
[ $failed -eq 0 ]
