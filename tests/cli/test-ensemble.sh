#!/bin/sh
# fracdamp ensemble through the built program: byte-identical files for any
# thread count, headers, bad input, divergence. One TAP line per case.
# usage: test-ensemble.sh FRACDAMP_PROGRAM SOURCE_DIR
set -u
bin=$1 src=$2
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
expect_usage "dt beyond RK4 stability" "--dt" $small --grid paper --dt 0.01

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

# Barriers: byte-identical passage, peaks and crossings files on 1 and 2
# threads; the headers; P_f at t-end equals the fraction of the samples
# whose own `fracdamp sample --sample-index I` output (every step) exceeds
# b; a barrier without a file, a file without a barrier, bad values.
rel="--samples 12 --t-end 20 --every 1 --grid compact --barrier 1.2 --barrier 0.9"
for th in 1 2; do
    # shellcheck disable=SC2086
    "$bin" ensemble $rel --threads $th --out "$tmp/rm$th.csv" --passage "$tmp/rp$th.csv" \
        --peaks "$tmp/rk$th.csv" --crossings "$tmp/rc$th.csv" || fail "barriers on $th thread(s)"
done
if cmp -s "$tmp/rp1.csv" "$tmp/rp2.csv" && cmp -s "$tmp/rk1.csv" "$tmp/rk2.csv" &&
    cmp -s "$tmp/rc1.csv" "$tmp/rc2.csv" &&
    [ "$(head -1 "$tmp/rp1.csv")" = "t,p_x_1.2,lo_x_1.2,hi_x_1.2,p_x_0.9,lo_x_0.9,hi_x_0.9" ] &&
    [ "$(head -1 "$tmp/rk1.csv")" = "quantity,level,cdf,gumbel_cdf" ] &&
    [ "$(head -1 "$tmp/rc1.csv")" = "quantity,barrier,rate,stderr,rice_rate" ] &&
    [ "$(wc -l <"$tmp/rk1.csv")" -eq 51 ] && [ "$(wc -l <"$tmp/rc1.csv")" -eq 3 ]; then
    pass "--barrier: passage, peaks and crossings byte-identical on 1 and 2 threads, headers"
else
    fail "--barrier files on 1 and 2 threads" "$(head -2 "$tmp/rp1.csv")" "$(cat "$tmp/rc1.csv")"
fi
hits=0
for i in 0 1 2 3 4 5 6 7 8 9 10 11; do
    h=$("$bin" sample --t-end 20 --grid compact --sample-index $i |
        awk -F, 'NR > 1 { a = $2 < 0 ? -$2 : $2; if (a >= 1.2) hit = 1 } END { print hit + 0 }')
    hits=$((hits + h))
done
pf=$(tail -1 "$tmp/rp1.csv" | cut -d, -f2)
awk -v p="$pf" -v h="$hits" 'BEGIN { exit !(p == h / 12) }' &&
    pass "P_f(t-end) = $pf: $hits of 12 samples' own 'sample --sample-index' output exceed 1.2" ||
    fail "P_f(t-end) against sample --sample-index" "P_f $pf, samples $hits / 12"
"$bin" ensemble --samples 3 --t-end 1 --model "$src/examples/building10.model" --psd kanai-tajimi:15.6,0.6 \
    --grid compact --barrier d1=0.001 --barrier f10=0.01 --passage "$tmp/mp.csv" --out "$tmp/mm.csv" &&
    [ "$(head -1 "$tmp/mp.csv")" = "t,p_d1_0.001,lo_d1_0.001,hi_d1_0.001,p_f10_0.01,lo_f10_0.01,hi_f10_0.01" ] &&
    pass "--model --barrier NAME=B: observed and DOF barriers" || fail "--model --barrier NAME=B"
expect_usage "a barrier without a file" "--barrier" $small --barrier 1
expect_usage "a passage file without a barrier" "--passage" $small --passage "$tmp/np.csv"
expect_usage "a peaks file without a barrier" "--peaks" $small --peaks "$tmp/nk.csv"
expect_usage "a crossings file without a barrier" "--crossings" $small --crossings "$tmp/nc.csv"
expect_usage "a zero barrier" "--barrier" $small --barrier 0 --passage "$tmp/np.csv"
expect_usage "a negative barrier" "--barrier" $small --barrier -1 --passage "$tmp/np.csv"
expect_usage "a barrier that is no number" "--barrier" $small --barrier 1x --passage "$tmp/np.csv"
expect_usage "a named barrier without a model" "--barrier" $small --barrier x=1 --passage "$tmp/np.csv"
expect_usage "--one-sided without a barrier" "--one-sided" $small --one-sided
expect_usage "one peak level" "--levels" $small --barrier 1 --peaks "$tmp/nk.csv" --levels 1
expect_usage "an unknown peak window" "--peak-window" $small --barrier 1 --peaks "$tmp/nk.csv" --peak-window all
expect_usage "an unknown barrier name" "--barrier" --samples 2 --t-end 1 --model "$src/examples/building10.model" \
    --barrier nope=1 --passage "$tmp/np.csv"
expect_usage "a model barrier without a name" "--barrier" --samples 2 --t-end 1 --model "$src/examples/building10.model" \
    --barrier 1 --passage "$tmp/np.csv"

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

# --progress draws the bar (samples done, time left) into a file too;
# --quiet draws none; both together are exit 2.
"$bin" ensemble --preset paper1 --grid compact --samples 40 --t-end 10 --dt 0.01 --progress \
    --out "$tmp/prog.csv" 2>"$tmp/prog.err"
rc=$?
if [ $rc -eq 0 ] && tr '\r' '\n' <"$tmp/prog.err" | grep -q '^\[#*\] 100% 40/40 samples, ETA 0s'; then
    pass "--progress: the bar with the time left on a non-terminal stderr"
else
    fail "--progress: the bar with the time left on a non-terminal stderr" "exit $rc" "$(cat "$tmp/prog.err")"
fi
"$bin" ensemble --preset paper1 --grid compact --samples 40 --t-end 10 --dt 0.01 --quiet \
    --out "$tmp/quiet.csv" 2>"$tmp/quiet.err"
rc=$?
[ $rc -eq 0 ] && [ ! -s "$tmp/quiet.err" ] && cmp -s "$tmp/prog.csv" "$tmp/quiet.csv" &&
    pass "--quiet: no bar, the same file" || fail "--quiet: no bar, the same file" "exit $rc"
"$bin" ensemble --progress --quiet --out "$tmp/both.csv" 2>"$tmp/both.err"
rc=$?
[ $rc -eq 2 ] && grep -q -- '--quiet' "$tmp/both.err" && [ ! -e "$tmp/both.csv" ] &&
    pass "--progress with --quiet: exit 2" || fail "--progress with --quiet: exit 2" "exit $rc"

# Issue 26, finding 8 and item 4: no file with inf or nan, and exit 0, ever.
# A refusal is one line naming what, and no file is left (all under nf/).
expect_none() { # DESC STATUS PATTERN ARGS...
    desc=$1 want=$2 pattern=$3
    shift 3
    rm -rf "$tmp/nf" && mkdir "$tmp/nf"
    "$bin" ensemble --quiet "$@" >/dev/null 2>"$tmp/stderr"
    rc=$?
    if [ $rc -ne "$want" ]; then
        fail "$desc" "exit $rc, expected $want" "$(cat "$tmp/stderr")" \
            "$(grep -il 'nan\|inf' "$tmp"/nf/* 2>/dev/null)"
    elif [ "$(wc -l <"$tmp/stderr")" -ne 1 ] || ! grep -q -- "$pattern" "$tmp/stderr"; then
        fail "$desc" "stderr should be one line matching '$pattern':" "$(cat "$tmp/stderr")"
    elif [ -n "$(ls -A "$tmp/nf")" ]; then
        fail "$desc" "files left behind: $(ls -A "$tmp/nf")"
    else
        pass "$desc"
    fi
}
# 1000 steps, --every 1001: the only row is t = 0, before the window [1, 2].
few="--samples 4 --t-end 2 --every 1001"
expect_none "finding 8: --peaks with no output row in the window: exit 2 naming --every" 2 \
    "--every: .*no output row in the window" --barrier 0.001 --peaks "$tmp/nf/k.csv" --every 100001 \
    --samples 4 --out "$tmp/nf/o.csv"
# shellcheck disable=SC2086
expect_none "no output row in the window, --stats: exit 2 naming --every" 2 "--every: .*--stats" $few \
    --stats "$tmp/nf/s.csv" --out "$tmp/nf/o.csv"
# shellcheck disable=SC2086
expect_none "no output row in the window, --pdf: exit 2 naming --every" 2 "--every: .*--pdf" $few \
    --pdf "$tmp/nf/p.csv" --out "$tmp/nf/o.csv"
# shellcheck disable=SC2086
expect_none "no output row in the window, --crossings: exit 2 naming --every" 2 \
    "--every: .*--crossings" $few --barrier 1 --crossings "$tmp/nf/c.csv" --out "$tmp/nf/o.csv"
# shellcheck disable=SC2086
expect_none "no output row in the window, a model's --stats: exit 2 naming --every" 2 \
    "--every: .*--stats" $few --model "$src/tests/cli/three-storey.model" --stats "$tmp/nf/s.csv" \
    --out "$tmp/nf/o.csv"
# The peaks over the whole run need no window; only --out needs no row.
# shellcheck disable=SC2086
"$bin" ensemble --quiet $few --barrier 0.001 --peaks "$tmp/kr.csv" --peak-window run --passage "$tmp/pr.csv" \
    --out "$tmp/or.csv" 2>"$tmp/stderr"
rc=$?
[ $rc -eq 0 ] && ! grep -qi 'nan\|inf' "$tmp/kr.csv" "$tmp/pr.csv" "$tmp/or.csv" &&
    pass "no row in the window, --peak-window run and --passage: exit 0, finite" ||
    fail "no row in the window, --peak-window run and --passage: exit 0, finite" "exit $rc" "$(cat "$tmp/stderr")"
# A window of one row (t-stat = t-end): every file finite.
"$bin" ensemble --quiet --samples 4 --t-end 2 --every 100 --t-stat 2 --barrier 0.001 --peaks "$tmp/k1.csv" \
    --passage "$tmp/p1w.csv" --crossings "$tmp/c1.csv" --stats "$tmp/s1.csv" --pdf "$tmp/d1.csv" \
    --out "$tmp/o1.csv" 2>"$tmp/stderr"
rc=$?
[ $rc -eq 0 ] && ! grep -qi 'nan\|inf' "$tmp/k1.csv" "$tmp/p1w.csv" "$tmp/c1.csv" "$tmp/s1.csv" "$tmp/d1.csv" \
    "$tmp/o1.csv" && pass "a window of one row: exit 0, every file finite" ||
    fail "a window of one row: exit 0, every file finite" "exit $rc" "$(cat "$tmp/stderr")"
# |x| ~ 1e153 under --bound 1e308: the pooled window variance overflows.
huge="--S0 1e305 --bound 1e308 --samples 64 --t-end 5 --eps 0"
# shellcheck disable=SC2086
expect_none "an overflowing variance, --stats: exit 1 naming --stats and var_x" 1 "--stats: var_x .*not finite" \
    $huge --stats "$tmp/nf/s.csv" --out "$tmp/nf/o.csv"
# shellcheck disable=SC2086
expect_none "an overflowing variance, --crossings' Rice rate: exit 1 naming --crossings" 1 \
    "--crossings: .*not finite" $huge --barrier 1 --crossings "$tmp/nf/c.csv" --out "$tmp/nf/o.csv"
printf 'dof a mass=1\nload a scale=1\nspring a ground k=1\ndashpot a ground c=0.5\nobserve d a ground\n' \
    >"$tmp/one.model"
# shellcheck disable=SC2086
expect_none "an overflowing variance, a model's --stats: exit 1 naming DOF a" 1 \
    "--stats: var_x of 'a' is not finite" --S0 1e305 --bound 1e308 --samples 64 --t-end 5 \
    --model "$tmp/one.model" --stats "$tmp/nf/s.csv" --out "$tmp/nf/o.csv"

# Issue 27: --crossings over a window that is not stationary (an envelope
# that varies in it) warns in one line on stderr, exit 0, the files written;
# inside a trapezoid's hold, or without an envelope, it says nothing.
cross="--samples 4 --t-end 10 --every 10 --grid compact --barrier 1"
for case in "shinozuka-sato:0.13,0.5 5 1" "trapezoid:2,12,14 1 1" "trapezoid:2,12,14 5 0" "trapezoid:2,8,12 5 1" "none 5 0"; do
    set -- $case
    rm -f "$tmp/cw.csv" "$tmp/cwo.csv"
    # shellcheck disable=SC2086
    "$bin" ensemble $cross --envelope "$1" --t-stat "$2" --out "$tmp/cwo.csv" --crossings "$tmp/cw.csv" \
        --quiet 2>"$tmp/cw.err"
    rc=$?
    lines=$(wc -l <"$tmp/cw.err")
    if [ $rc -eq 0 ] && [ -s "$tmp/cw.csv" ] && [ -s "$tmp/cwo.csv" ] && [ "$lines" -eq "$3" ] &&
        { [ "$3" -eq 0 ] || grep -q -- "warning: --crossings: the window \[$2, 10\] is not stationary" "$tmp/cw.err"; }; then
        pass "--crossings --envelope $1 --t-stat $2: $3 warning line(s), exit 0, files written"
    else
        fail "--crossings --envelope $1 --t-stat $2: $3 warning line(s)" "exit $rc" "$(cat "$tmp/cw.err")"
    fi
done

echo "1..$n"
[ $failed -eq 0 ]
