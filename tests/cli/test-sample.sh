#!/bin/sh
# fracdamp sample through the built program: its options, exit codes and CSV
# header are a public contract. Each case prints one TAP line.
# usage: test-sample.sh FRACDAMP_PROGRAM SOURCE_DIR
set -u
bin=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
fail() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }

# expect_usage DESC OPTION ARGS...: exit 2, one stderr line naming --OPTION, no file
# (ARGS come after the default --out, so a case may give its own).
expect_usage() {
    desc=$1 opt=$2
    shift 2
    rm -f "$tmp/out.csv"
    "$bin" sample --out "$tmp/out.csv" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    lines=$(wc -l <"$tmp/stderr")
    if [ $rc -ne 2 ]; then
        fail "$desc" "exit $rc, expected 2" "$(cat "$tmp/stderr")"
    elif [ "$lines" -ne 1 ] || ! grep -q -- "$opt" "$tmp/stderr"; then
        fail "$desc" "stderr should be one line naming $opt:" "$(cat "$tmp/stderr")"
    elif [ -e "$tmp/out.csv" ] || [ -n "$(ls -A "$tmp" | grep '^\.fracdamp-')" ]; then
        fail "$desc" "an output file was left behind"
    else
        pass "$desc"
    fi
}

h="--forcing harmonic --t-end 1"

# Help and version.
"$bin" --help >/dev/null && pass "--help exits 0" || fail "--help exits 0"
"$bin" --version | grep -q '^fracdamp [0-9]' && pass "--version prints the version" ||
    fail "--version prints the version"
"$bin" sample --help | grep -q -- '--alpha' && pass "sample --help lists options" ||
    fail "sample --help lists options"
"$bin" >/dev/null 2>&1
[ $? -eq 2 ] && pass "no command exits 2" || fail "no command exits 2"
"$bin" bogus >/dev/null 2>&1
[ $? -eq 2 ] && pass "unknown command exits 2" || fail "unknown command exits 2"

# Bad input: exit 2, one line naming the option, no output file.
expect_usage "unknown flag" "--bogus" $h --bogus 1
expect_usage "missing value" "--dt" $h --dt
expect_usage "not a number" "--dt" $h --dt abc
expect_usage "trailing junk" "--dt" $h --dt 0.01x
expect_usage "empty value" "--dt" $h --dt=
expect_usage "leading blank" "--dt" $h --dt " 0.01"
expect_usage "NaN" "--alpha" $h --alpha nan
expect_usage "infinity" "--eps" $h --eps inf
expect_usage "overflowing number" "--c" $h --c 1e400
expect_usage "alpha = 0" "--alpha" $h --alpha 0
expect_usage "alpha = 1" "--alpha" $h --alpha 1
expect_usage "alpha > 1" "--alpha" $h --alpha 1.5
expect_usage "dt = 0" "--dt" $h --dt 0
expect_usage "dt < 0" "--dt" $h --dt -0.1
expect_usage "t-end < 0" "--t-end" --forcing harmonic --t-end -1
expect_usage "every = 0" "--every" $h --every 0
expect_usage "every negative" "--every" $h --every -3
# A value only the library refuses: its detail (fd_last_error_message) is on the line.
expect_usage "a library refusal says which argument and why" \
    "^fracdamp sample: --grid: .*(fd_frac_create_maxwell_log: y\[2\] = 1e+200 gives rate inf" \
    $h --grid log:4:1:1e300
expect_usage "every fractional" "--every" $h --every 1.5
expect_usage "M = 0" "--M" $h --M 0
expect_usage "omega0 < 0" "--omega0" $h --omega0 -1
expect_usage "c < 0" "--c" $h --c -1
expect_usage "unknown method" "--method" $h --method euler
expect_usage "unknown grid" "--grid" $h --grid fine
expect_usage "malformed log grid" "--grid" $h --grid log:1
expect_usage "malformed compact grid" "--grid" $h --grid compact:abc
expect_usage "compact tolerance out of range" "--grid" $h --grid compact:2
expect_usage "compact-tail tolerance out of range" "--grid" $h --grid compact-tail:1e-11
expect_usage "malformed compact-tail grid" "--grid" $h --grid compact-tail:
expect_usage "unknown compact variant" "--grid" $h --grid compact-tails
expect_usage "compact bank for a tiny a" "--alpha" $h --grid compact --alpha 0.01
expect_usage "unknown forcing" "--forcing" --forcing sawtooth
expect_usage "spectral M = 0" "--M" --t-end 1 --M 0
expect_usage "spectral dw = 0" "--dw" --t-end 1 --dw 0
expect_usage "S0 < 0" "--S0" --t-end 1 --forcing white --S0 -1
expect_usage "unknown PSD" "--psd" --t-end 1 --psd pink
expect_usage "malformed Kanai-Tajimi" "--psd" --t-end 1 --psd kanai-tajimi:15
expect_usage "Kanai-Tajimi with junk" "--psd" --t-end 1 --psd kanai-tajimi:15,0.6x
expect_usage "Clough-Penzien with a negative damping" "--psd" --t-end 1 --psd clough-penzien:15,0.6,1.5,-1
expect_usage "a PSD with a harmonic load" "--psd" $h --psd kanai-tajimi:15,0.6
expect_usage "ISO 8608 class beyond H" "--psd" --t-end 1 --psd iso8608:J,20
expect_usage "ISO 8608 without a speed" "--psd" --t-end 1 --psd iso8608:C
expect_usage "ISO 8608 at a negative speed" "--psd" --t-end 1 --psd iso8608:C,-5
expect_usage "ISO 8608 with a zero G_d(n0)" "--psd" --t-end 1 --psd iso8608:0,20
expect_usage "ISO 8608 with an S0" "--S0" --t-end 1 --psd iso8608:C,20 --S0 2
expect_usage "unknown envelope" "--envelope" --t-end 1 --envelope boxcar:1,2
expect_usage "Shinozuka-Sato with b1 >= b2" "--envelope" --t-end 1 --envelope shinozuka-sato:0.5,0.2
expect_usage "Shinozuka-Sato with junk" "--envelope" --t-end 1 --envelope shinozuka-sato:0.1,0.5,
expect_usage "trapezoid out of order" "--envelope" --t-end 1 --envelope trapezoid:3,2,5
expect_usage "trapezoid with NaN" "--envelope" --t-end 1 --envelope trapezoid:1,2,nan
expect_usage "unknown preset" "--preset" $h --preset paper3
expect_usage "seed not a number" "--seed" $h --seed x
expect_usage "seed beyond 64 bits" "--seed" $h --seed 18446744073709551616
expect_usage "step count overflows" "--t-end" --forcing harmonic --t-end 1e300
expect_usage "GL step count needs absurd memory" "--t-end" --forcing harmonic --method gl --t-end 1e5 --dt 1e-4
expect_usage "dt beyond RK4 stability" "--dt" $h --grid paper --dt 0.01
expect_usage "newton with RK4" "--newton" $h --newton 3
expect_usage "output directory missing" "--out" $h --out "$tmp/no/such/dir/x.csv"
expect_usage "empty output name" "--out" $h --out ""
expect_usage "absurd harmonic count" "--M" --t-end 1 --M 10000000
expect_usage "count beyond 64 bits" "--every" $h --every 99999999999999999999
# The hostile pass (issue 12): one number syntax everywhere, and every
# domain error of a constructor named by the option that fed it.
expect_usage "hex float" "--alpha" $h --alpha 0x0.8p0
expect_usage "subnormal where a positive number is required" "--alpha" $h --alpha 1e-320
expect_usage "blanks inside a spec" "--psd" --t-end 1 --psd "kanai-tajimi: 1, 0.5"
expect_usage "hex inside a spec" "--envelope" --t-end 1 --envelope trapezoid:0x1,2,3
expect_usage "blank inside a grid spec" "--grid" $h --grid "log:48:1e-4: 30"
expect_usage "hex compact tolerance" "--grid" $h --grid compact:0x1p-20
expect_usage "grid checked with GL too" "--grid" $h --method gl --grid fine
expect_usage "Kanai-Tajimi undamped at a harmonic" "--psd" --t-end 1 --psd kanai-tajimi:1,0
expect_usage "Clough-Penzien undamped at a harmonic" "--psd" --t-end 1 --psd clough-penzien:2,0.5,1,0
expect_usage "M dw overflows" "--dw" --t-end 1 --dw 1e303 --M 1000000
expect_usage "ISO 8608 density overflows" "--psd" --t-end 1 --psd iso8608:1e300,1e300
expect_usage "white amplitude sqrt(4 S0 dw) overflows" "--S0" --t-end 1 --S0 1e308 --dw 1e10 --M 1
expect_usage "a value that is an option" "--out" $h --out --help
expect_usage "white noise deviation overflows" "--S0" --t-end 1 --forcing white --S0 1e300 --dt 1e-10

# Divergence: exit 3, no file, and an existing file is left untouched.
echo keep >"$tmp/keep.csv"
"$bin" sample --forcing harmonic --eps -1 --amp 5 --omega 0.5 --t-end 100 --out "$tmp/keep.csv" \
    2>"$tmp/stderr"
rc=$?
if [ $rc -eq 3 ] && [ "$(cat "$tmp/keep.csv")" = keep ] && grep -q diverged "$tmp/stderr" &&
    [ -z "$(ls -A "$tmp" | grep '^\.fracdamp-')" ]; then
    pass "divergence exits 3 and leaves the old file"
else
    fail "divergence exits 3 and leaves the old file" "exit $rc" "$(cat "$tmp/stderr")"
fi

# Success: header, row count, first row, stdout by default, --opt=value.
"$bin" sample --forcing=harmonic --t-end 1 --every 50 --out "$tmp/ok.csv"
rc=$?
rows=$(wc -l <"$tmp/ok.csv")
if [ $rc -eq 0 ] && [ "$(head -n 1 "$tmp/ok.csv")" = "t,x,v" ] && [ "$rows" -eq 12 ] &&
    [ "$(sed -n 2p "$tmp/ok.csv")" = "0,0,0" ]; then
    pass "CSV header t,x,v and one row every K steps from t = 0"
else
    fail "CSV header t,x,v and one row every K steps from t = 0" "exit $rc, $rows lines"
fi
"$bin" sample --forcing harmonic --t-end 1 --every 50 >"$tmp/stdout.csv"
cmp -s "$tmp/stdout.csv" "$tmp/ok.csv" && pass "standard output by default" ||
    fail "standard output by default"
"$bin" sample --preset paper2 --forcing harmonic --t-end 1 --every 50 >"$tmp/p2.csv"
"$bin" sample --alpha 0.6 --eps 4 --grid paper --forcing harmonic --t-end 1 --every 50 >"$tmp/p2b.csv"
cmp -s "$tmp/p2.csv" "$tmp/p2b.csv" && ! cmp -s "$tmp/p2.csv" "$tmp/ok.csv" &&
    pass "preset paper2 is a = 0.6, eps = 4" || fail "preset paper2 is a = 0.6, eps = 4"
"$bin" sample --preset paper2 --alpha 0.3 --eps 2 --grid compact --forcing harmonic --t-end 1 --every 50 \
    >"$tmp/p1.csv" # a preset implies --grid paper, a --grid given overrides it too
cmp -s "$tmp/p1.csv" "$tmp/ok.csv" && pass "explicit options override the preset" ||
    fail "explicit options override the preset"

# Random loads: the default spectral load and white noise are reproducible
# by seed and differ between seeds.
for forcing in spectral white; do
    "$bin" sample --forcing $forcing --t-end 2 --seed 5 --out "$tmp/r1.csv" &&
        "$bin" sample --forcing $forcing --t-end 2 --seed 5 --out "$tmp/r2.csv" &&
        "$bin" sample --forcing $forcing --t-end 2 --seed 6 --out "$tmp/r3.csv"
    rc=$?
    if [ $rc -eq 0 ] && cmp -s "$tmp/r1.csv" "$tmp/r2.csv" && ! cmp -s "$tmp/r1.csv" "$tmp/r3.csv"; then
        pass "--forcing $forcing: same seed same file, other seed other file"
    else
        fail "--forcing $forcing: same seed same file, other seed other file" "exit $rc"
    fi
done
"$bin" sample --t-end 2 --psd kanai-tajimi:15.6,0.6 --out "$tmp/kt.csv" &&
    "$bin" sample --t-end 2 --psd clough-penzien:15.6,0.6,1.5,0.6 --out "$tmp/cp.csv" &&
    ! cmp -s "$tmp/kt.csv" "$tmp/cp.csv" && ! cmp -s "$tmp/kt.csv" "$tmp/r1.csv" &&
    pass "--psd kanai-tajimi and clough-penzien loads" || fail "--psd kanai-tajimi and clough-penzien loads"
"$bin" sample --t-end 2 --psd iso8608:C,20 --out "$tmp/road.csv" &&
    "$bin" sample --t-end 2 --psd iso8608:256e-6,20 --out "$tmp/road2.csv" &&
    "$bin" sample --t-end 2 --psd iso8608:D,20 --out "$tmp/road3.csv" &&
    cmp -s "$tmp/road.csv" "$tmp/road2.csv" && ! cmp -s "$tmp/road.csv" "$tmp/road3.csv" &&
    pass "--psd iso8608: class C is G_d(n0) = 256e-6" || fail "--psd iso8608: class C is G_d(n0) = 256e-6"
# An envelope that is 1 over the whole run changes no bit (g w = w), for
# spectral and white noise alike; a real one changes the response.
"$bin" sample --t-end 2 --envelope trapezoid:0,5,6 --out "$tmp/env1.csv" &&
    "$bin" sample --t-end 2 --envelope shinozuka-sato:0.1,0.5 --out "$tmp/env2.csv" &&
    "$bin" sample --t-end 2 --seed 5 --forcing white --envelope trapezoid:0,2,3 --out "$tmp/env3.csv" &&
    "$bin" sample --t-end 2 --out "$tmp/plain.csv" &&
    cmp -s "$tmp/env1.csv" "$tmp/plain.csv" && cmp -s "$tmp/env3.csv" "$tmp/r1.csv" &&
    ! cmp -s "$tmp/env2.csv" "$tmp/plain.csv" &&
    pass "--envelope: g = 1 is bit-identical, Shinozuka-Sato differs" ||
    fail "--envelope: g = 1 is bit-identical, Shinozuka-Sato differs"
"$bin" sample --method gl --t-end 2 --out "$tmp/gl.csv" && [ "$(wc -l <"$tmp/gl.csv")" -eq 1002 ] &&
    pass "GL-Newmark under the default spectral load" || fail "GL-Newmark under the default spectral load"

# --grid compact is the split bank, compact-tail the 1.1.0 one: the same
# states, different numbers. Halving dt moves the split response by 2.7e-8
# (the two fits differ within their 1e-8; the time error is ~1e-9) and the
# tailed one by 2.8e-6 (order 1 - a; docs/accuracy.md). Bounds 1e-7, 1e-6.
for g in compact compact-tail; do
    "$bin" sample --grid $g:1e-8 --forcing harmonic --eps 0 --dt 0.002 --t-end 20 --every 10 --out "$tmp/$g-1.csv" &&
        "$bin" sample --grid $g:1e-8 --forcing harmonic --eps 0 --dt 0.001 --t-end 20 --every 20 --out "$tmp/$g-2.csv" ||
        fail "--grid $g:1e-8 runs"
done
d_split=$(paste -d, "$tmp/compact-1.csv" "$tmp/compact-2.csv" | awk -F, 'NR > 1 { d = $2 - $5; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }')
d_tail=$(paste -d, "$tmp/compact-tail-1.csv" "$tmp/compact-tail-2.csv" | awk -F, 'NR > 1 { d = $2 - $5; if (d < 0) d = -d; if (d > m) m = d } END { printf "%.3g", m }')
awk -v s="$d_split" -v t="$d_tail" 'BEGIN { exit !(s < 1e-7 && t > 1e-6) }' &&
    pass "--grid compact converges in dt (change $d_split), compact-tail barely ($d_tail)" ||
    fail "--grid compact converges in dt, compact-tail barely" "split $d_split, tail $d_tail"

# Steady state against |H(W)| (e0 = 0), both methods: the issue's check
# (GL, W = 0.7, t-end 150, dt = 0.002) and more a and W at dt = 0.005.
# Measured errors: GL <= 9e-4, log grid <= 2e-4 at dt = 0.002.
amp() { # W a FILE
    awk -F, -v W="$1" -v a="$2" -v T0="$(awk -v W="$1" 'BEGIN { print 150 - 8 * atan2(0, -1) / W }')" \
        -f "$src/tests/cli/amplitude.awk" "$3"
}
within() { awk -v e="$1" -v tol="$2" 'BEGIN { exit !(e < tol && e > -tol) }'; }
"$bin" sample --method gl --eps 0 --forcing harmonic --omega 0.7 --t-end 150 --out "$tmp/h.csv"
e=$(amp 0.7 0.3 "$tmp/h.csv")
within "$e" 0.005 && pass "GL amplitude at W = 0.7 within 0.5 % of |H| ($e)" ||
    fail "GL amplitude at W = 0.7 within 0.5 % of |H|" "relative error $e"
for a in 0.3 0.6; do
    for W in 0.5 1.5 3; do
        for m in gl "maxwell --grid log" "maxwell --grid compact" "maxwell --grid compact-tail"; do
            # shellcheck disable=SC2086
            "$bin" sample --method $m --alpha $a --eps 0 --forcing harmonic --omega $W \
                --dt 0.005 --t-end 150 --every 2 --out "$tmp/h.csv"
            e=$(amp $W $a "$tmp/h.csv")
            within "$e" 0.005 && pass "$m amplitude a = $a, W = $W within 0.5 % ($e)" ||
                fail "$m amplitude a = $a, W = $W within 0.5 %" "relative error $e"
        done
    done
done

# fracdamp bench prints its figures (their values are the machine's) and
# refuses bad settings like every subcommand.
"$bin" bench --reps 1 --t-end 2 --samples 2 >"$tmp/bench.txt" 2>&1 &&
    grep -q '^(a) Maxwell paper grid' "$tmp/bench.txt" && grep -q '^(b)/(a) ' "$tmp/bench.txt" &&
    grep -q '^(c) noise alone' "$tmp/bench.txt" && grep -q '^ensemble, 2 paper-grid samples' "$tmp/bench.txt" &&
    grep -q '^ensemble, 2 compact (split) samples.*per core$' "$tmp/bench.txt" &&
    grep -q '^ensemble, 2 GL-Newmark samples.*per core$' "$tmp/bench.txt" &&
    grep -q '^GL-Newmark at t_end 2 / 4 / 8 s: ' "$tmp/bench.txt" &&
    pass "bench prints (a), (b), (c), (b)/(a), GL's growth and the ensemble rates" ||
    fail "bench prints (a), (b), (c), (b)/(a), GL's growth and the ensemble rates" "$(cat "$tmp/bench.txt")"
for bad in "--reps 0" "--dt 0.01" "--t-end -1" "--M 0" "--samples 0" "--frobnicate 1"; do
    # shellcheck disable=SC2086
    "$bin" bench $bad >/dev/null 2>"$tmp/stderr"
    rc=$?
    opt=${bad%% *}
    [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/stderr")" -eq 1 ] && grep -q -- "$opt" "$tmp/stderr" &&
        pass "bench $bad: exit 2 naming $opt" || fail "bench $bad: exit 2 naming $opt" "exit $rc" "$(cat "$tmp/stderr")"
done

echo "1..$n"
[ $failed -eq 0 ]
