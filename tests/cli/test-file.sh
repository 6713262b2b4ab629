#!/bin/sh
# --forcing file:PATH and --psd file:PATH through the built program: a
# record end to end with --base and --scale, a tabulated spectrum, and every
# malformed file its own case (exit 2, one line naming the option and the
# line number, no output file).
# usage: test-file.sh FRACDAMP_PROGRAM
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
fail() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }

# A record of cos(0.7 t) every 0.01 s with comments and blank lines.
awk 'BEGIN { print "# recorded: nowhere"; print ""; print "t,f";
             for (i = 0; i <= 20000; i++) printf "%.2f,%.10f\n", i * 0.01, cos(0.7 * i * 0.01) }' >"$tmp/rec.csv"

run() { "$bin" sample --eps 0 --t-end 150 --every 100 "$@"; }
run --forcing "file:$tmp/rec.csv" --out "$tmp/file.csv" &&
    run --forcing harmonic --omega 0.7 --out "$tmp/harm.csv"
# Linear interpolation at 0.01 s of cos(0.7 t): error <= h^2 W^2 / 8 = 6e-6.
gap=$(paste -d, "$tmp/file.csv" "$tmp/harm.csv" | awk -F, 'NR > 1 { d = $2 - $5; if (d < 0) d = -d; if (d > m) m = d } END { print m + 0 }')
awk -v g="$gap" 'BEGIN { exit !(g < 2e-5) }' && pass "a record drives the model like the load it samples ($gap)" ||
    fail "a record drives the model like the load it samples" "max difference $gap"
run --forcing "file:$tmp/rec.csv" --base --scale 9.81 --out "$tmp/base.csv"
gap=$(paste -d, "$tmp/file.csv" "$tmp/base.csv" | awk -F, 'NR > 1 { d = -9.81 * $2 - $5; if (d < 0) d = -d; if (d > m) m = d } END { print m + 0 }')
awk -v g="$gap" 'BEGIN { exit !(g < 1e-12) }' && pass "--base --scale 9.81 makes the load -9.81 a_g" ||
    fail "--base --scale 9.81 makes the load -9.81 a_g" "max difference $gap"

# bad_file DESC LINE-PATTERN CONTENT-COMMAND: the file, then the checks.
bad_file() {
    desc=$1 pattern=$2
    shift 2
    "$@" >"$tmp/bad.csv"
    rm -f "$tmp/out.csv"
    "$bin" sample --forcing "file:$tmp/bad.csv" --t-end 1 --out "$tmp/out.csv" >/dev/null 2>"$tmp/err"
    rc=$?
    if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- '--forcing' "$tmp/err" &&
        grep -qE -- "$pattern" "$tmp/err" && [ ! -e "$tmp/out.csv" ]; then
        pass "$desc"
    else
        fail "$desc" "exit $rc" "$(cat "$tmp/err")"
    fi
}
bad_file "non-numeric value, line named" "bad.csv:3:" printf 't,f\n0,1\n0.5,abc\n2,1\n'
bad_file "trailing junk in a number" "bad.csv:2:" printf 't,f\n0,1x\n2,1\n'
bad_file "t not increasing" "bad.csv:4:.*increasing" printf 't,f\n0,1\n1,2\n1,3\n2,1\n'
bad_file "t decreasing" "bad.csv:3:.*increasing" printf 't,f\n0,1\n-1,2\n2,1\n'
bad_file "NaN value" "bad.csv:3:" printf 't,f\n0,1\n1,nan\n2,1\n'
bad_file "infinite time" "bad.csv:3:" printf 't,f\n0,1\ninf,1\n'
bad_file "empty file" "empty" printf ''
bad_file "only comments" "empty" printf '# nothing\n\n'
bad_file "header only" "fewer than two" printf 't,f\n'
bad_file "missing header" "bad.csv:1:.*header" printf '0,1\n2,1\n'
bad_file "wrong header" "bad.csv:1:.*header" printf 'time,force\n0,1\n2,1\n'
bad_file "missing column" "bad.csv:3:.*two columns" printf 't,f\n0,1\n1\n2,1\n'
bad_file "extra column" "bad.csv:2:.*two columns" printf 't,f\n0,1,2\n2,1\n'
bad_file "empty field" "bad.csv:2:" printf 't,f\n0,\n2,1\n'
bad_file "record starts after 0" "covers" printf 't,f\n0.5,1\n2,1\n'
bad_file "record ends before t-end" "covers" printf 't,f\n0,1\n0.5,1\n'
bad_file "a long line of garbage" "bad.csv:2:.*too long" sh -c 'printf "t,f\n"; head -c 100000 /dev/zero | tr "\0" "x"'
bad_file "binary garbage" "bad.csv:1:" head -c 200000 /dev/urandom
bad_file "a NUL byte on the last line (once accepted)" "bad.csv:3:.*NUL" printf 't,f\n0,1\n1,1\000garbage'
bad_file "a NUL byte on a middle line" "bad.csv:2:.*NUL" printf 't,f\n0,1\000\n1,1\n'
bad_file "hex float in a file" "bad.csv:2:.*decimal" printf 't,f\n0,0x1p0\n2,1\n'
bad_file "blank inside a number" "bad.csv:2:.*decimal" printf 't,f\n0,1 000\n2,1\n'
bad_file "subnormal in a file" "bad.csv:3:.*normal" printf 't,f\n0,1\n1,1e-310\n2,1\n'
mkdir "$tmp/adir"
"$bin" sample --forcing "file:$tmp/adir" --t-end 1 --out "$tmp/out.csv" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- '--forcing.*is a directory' "$tmp/err" && [ ! -e "$tmp/out.csv" ] &&
    pass "a directory as --forcing file: says so (once 'read error')" ||
    fail "a directory as --forcing file: says so" "$(cat "$tmp/err")"
# Fields may be padded with blanks or tabs and lines may end in CRLF: the
# numbers themselves follow the one strict syntax.
printf 't,f\r\n0 ,\t1\r\n 2, 1 \r\n' >"$tmp/padded.csv"
printf 't,f\n0,1\n2,1\n' >"$tmp/tight.csv"
"$bin" sample --forcing "file:$tmp/padded.csv" --t-end 1 --every 50 --out "$tmp/padded-out.csv" &&
    "$bin" sample --forcing "file:$tmp/tight.csv" --t-end 1 --every 50 --out "$tmp/tight-out.csv" &&
    cmp -s "$tmp/padded-out.csv" "$tmp/tight-out.csv" && pass "padded fields and CRLF line ends are read" ||
    fail "padded fields and CRLF line ends are read"

"$bin" sample --forcing "file:$tmp/none.csv" --t-end 1 --out "$tmp/out.csv" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- '--forcing' "$tmp/err" && [ ! -e "$tmp/out.csv" ] &&
    pass "missing file" || fail "missing file" "$(cat "$tmp/err")"
"$bin" sample --forcing harmonic --base --t-end 1 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- '--base' "$tmp/err" && pass "--base without a file" || fail "--base without a file"
"$bin" sample --forcing "file:$tmp/rec.csv" --scale 0 --t-end 1 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- '--scale' "$tmp/err" && pass "--scale 0" || fail "--scale 0"
"$bin" sample --forcing "file:$tmp/rec.csv" --base=1 --t-end 1 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- '--base' "$tmp/err" && pass "--base takes no value" || fail "--base takes no value"

# --psd file:PATH. S = 2 S0 tabulated exactly at the harmonics w_k = k dw
# (the table returns its nodes' values exactly) is the paper's white noise:
# the same bits as the default load.
awk 'BEGIN { print "# one-sided PSD"; print "w,S";
             for (k = 1; k <= 500; ++k) printf "%.17g,%.17g\n", k * 0.05, 1 / 3.14159265358979323846 }' >"$tmp/flat.csv"
"$bin" sample --t-end 2 --out "$tmp/white.csv" && "$bin" sample --t-end 2 --psd "file:$tmp/flat.csv" --out "$tmp/flat-out.csv" &&
    cmp -s "$tmp/white.csv" "$tmp/flat-out.csv" && pass "--psd file: with S = 2 S0 is the paper's load, bit for bit" ||
    fail "--psd file: with S = 2 S0 is the paper's load, bit for bit"
# A coarse table is interpolated linearly between its rows.
printf 'w,S
0,0.2
30,0.5
' >"$tmp/ramp.csv"
"$bin" sample --t-end 2 --psd "file:$tmp/ramp.csv" --out "$tmp/ramp-out.csv" && ! cmp -s "$tmp/ramp-out.csv" "$tmp/white.csv" &&
    pass "--psd file: a two-row ramp" || fail "--psd file: a two-row ramp"

bad_psd() { # DESC PATTERN CONTENT-COMMAND
    desc=$1 pattern=$2
    shift 2
    "$@" >"$tmp/badpsd.csv"
    rm -f "$tmp/out.csv"
    "$bin" sample --psd "file:$tmp/badpsd.csv" --t-end 1 --out "$tmp/out.csv" >/dev/null 2>"$tmp/err"
    rc=$?
    if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- '--psd' "$tmp/err" &&
        grep -qE -- "$pattern" "$tmp/err" && [ ! -e "$tmp/out.csv" ]; then
        pass "$desc"
    else
        fail "$desc" "exit $rc" "$(cat "$tmp/err")"
    fi
}
bad_psd "PSD: negative S, line named" "badpsd.csv:3:.*negative" printf 'w,S
0,1
5,-1
30,1
'
bad_psd "PSD: w not increasing" "badpsd.csv:4:.*increasing" printf 'w,S
0,1
5,1
5,1
30,1
'
bad_psd "PSD: wrong header" "badpsd.csv:1:.*w,S" printf 't,f
0,1
30,1
'
bad_psd "PSD: NaN" "badpsd.csv:2:" printf 'w,S
0,nan
30,1
'
bad_psd "PSD: does not reach M dw" "covers" printf 'w,S
0,1
10,1
'
bad_psd "PSD: starts above dw" "covers" printf 'w,S
1,1
30,1
'
bad_psd "PSD: binary garbage" "badpsd.csv:1:" head -c 100000 /dev/urandom
bad_psd "PSD: rows 0.9,1e308 interpolate to an infinite amplitude (lines named)" "badpsd.csv:2-3:" printf 'w,S
0,1
0.9,1e308
30,1
'
"$bin" sample --psd "file:$tmp/adir" --t-end 1 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- '--psd.*is a directory' "$tmp/err" && pass "PSD file: a directory" ||
    fail "PSD file: a directory" "$(cat "$tmp/err")"
"$bin" sample --psd "file:$tmp/flat.csv" --S0 1 --t-end 1 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- '--S0' "$tmp/err" && pass "PSD file with --S0" || fail "PSD file with --S0" "$(cat "$tmp/err")"
"$bin" sample --psd "file:$tmp/none.csv" --t-end 1 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- '--psd' "$tmp/err" && pass "PSD file missing" || fail "PSD file missing" "$(cat "$tmp/err")"
"$bin" sample --psd "file:$tmp/flat.csv" --forcing harmonic --t-end 1 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- '--psd' "$tmp/err" && pass "PSD file with a harmonic load" || fail "PSD file with a harmonic load"

echo "1..$n"
[ $failed -eq 0 ]
