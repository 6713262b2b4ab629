#!/bin/sh
# fracdamp rare through the built program (issue 28, item 3): headers,
# byte-identical files for 1 and 2 threads, every bad option exit 2 naming
# it with no file left, the --method subset | mc alias, plain Monte Carlo's
# failure count against fracdamp ensemble's passage, Pf = 1 and Pf = 0
# printed, a --model file's observed drift, the series row. Small runs
# (200 samples per level, 5 s of a 0.02 s step). One TAP line per case.
# usage: test-rare.sh FRACDAMP_PROGRAM SOURCE_DIR
set -u
bin=$1 src=$2
model=$src/tests/cli/three-storey.model
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
fail() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }
check() { # DESC CONDITION-EXIT-STATUS [DETAIL...]
    desc=$1 rc=$2
    shift 2
    if [ "$rc" -eq 0 ]; then pass "$desc"; else fail "$desc" "$@"; fi
}

small="--forcing white --dt 0.02 --t-end 5 --level-samples 200 --p0 0.1 --quiet"
files() { echo "--out $tmp/$1.out --trace $tmp/$1.trace --ccdf $tmp/$1.ccdf"; }
# Field F (1-based) of the row of quantity Q in an --out file.
field() { awk -F, -v q="$2" -v f="$3" 'NR > 1 && $1 == q { print $f; exit }' "$1"; }

"$bin" rare --help >"$tmp/help" 2>&1
rc=$?
[ $rc -eq 0 ] && grep -q -- '--level-samples' "$tmp/help" && grep -q -- '--method subset | mc' "$tmp/help" &&
    grep -q 'not yet' "$tmp/help"
check "rare --help: its options, the --method alias, no shards (not yet)" $?
"$bin" --help | grep -q '^  rare ' ; check "fracdamp --help lists rare" $?

# --- 1 and 2 threads: the same bytes, all three files; the headers.
# shellcheck disable=SC2086
"$bin" rare $small --barrier 1.8 --barrier 2.1 --series --seed 3 --threads 1 $(files t1) &&
    "$bin" rare $small --barrier 1.8 --barrier 2.1 --series --seed 3 --threads 2 $(files t2)
rc=$?
[ $rc -eq 0 ] && cmp -s "$tmp/t1.out" "$tmp/t2.out" && cmp -s "$tmp/t1.trace" "$tmp/t2.trace" &&
    cmp -s "$tmp/t1.ccdf" "$tmp/t2.ccdf"
check "--threads 1 and 2: --out, --trace, --ccdf byte-identical" $? "exit $rc"
for t in 1 2; do
    "$bin" rare --model "$model" --forcing spectral --M 50 --dt 0.02 --t-end 4 --level-samples 100 \
        --move mma --barrier d3=2.2 --seed 5 --quiet --threads $t $(files s$t) || echo "exit $?"
done >"$tmp/why" 2>&1
[ ! -s "$tmp/why" ] && cmp -s "$tmp/s1.out" "$tmp/s2.out" && cmp -s "$tmp/s1.trace" "$tmp/s2.trace" &&
    cmp -s "$tmp/s1.ccdf" "$tmp/s2.ccdf"
check "--model, spectral, --move mma: --threads 1 and 2 byte-identical" $? "$(cat "$tmp/why")"
[ "$(head -n 1 "$tmp/t1.out")" = "quantity,barrier,pf,cov,lo,hi,levels,samples" ]
check "--out header" $? "$(head -n 1 "$tmp/t1.out")"
[ "$(head -n 1 "$tmp/t1.trace")" = "quantity,barrier,level,threshold,p_level,cov_level,acceptance" ]
check "--trace header" $? "$(head -n 1 "$tmp/t1.trace")"
[ "$(head -n 1 "$tmp/t1.ccdf")" = "quantity,level,pf" ]
check "--ccdf header" $? "$(head -n 1 "$tmp/t1.ccdf")"
[ "$(cut -d, -f1,2 "$tmp/t1.out" | tr '\n' ' ')" = "quantity,barrier x,1.8 x,2.1 series,1 " ]
check "--out: a row per barrier, then the series (quantity series, barrier 1)" $? \
    "$(cut -d, -f1,2 "$tmp/t1.out" | tr '\n' ' ')"
# Levels from 0, as many as --out says; level 0 without an acceptance,
# the later ones with one; the last threshold is the barrier (1 x B).
awk -F, 'NR == FNR { if (FNR > 1) want[$1 "," $2] = $7; next }
    FNR == 1 { next }
    { key = $1 "," $2; if ($3 != seen[key] + 0) bad = bad " level " key "," $3
      if (($3 == 0) != ($7 == "")) bad = bad " acceptance " key "," $3
      seen[key] = $3 + 1; last[key] = $4 }
    END { for (k in want) { if (seen[k] != want[k]) bad = bad " count " k
          split(k, q, ","); if (last[k] + 0 != q[2] + 0) bad = bad " threshold " k "=" last[k] }
          if (bad != "") { print bad; exit 1 } }' "$tmp/t1.out" "$tmp/t1.trace" >"$tmp/why"
check "--trace: levels 0 .. m-1, acceptance empty at level 0 only, last threshold = B" $? "$(cat "$tmp/why")"
# One CCDF per quantity (its highest barrier's), then the series': levels
# increasing, pf not increasing, in (0, 1].
awk -F, 'FNR > 1 { if ($1 == q && ($2 < y || $3 > p)) bad = 1
    if ($1 != q) { if (seen[$1]++) bad = 1; blocks = blocks $1 " " }
    if (!($3 > 0 && $3 <= 1)) bad = 1; q = $1; y = $2; p = $3 }
    END { if (blocks != "x series ") bad = 1; exit bad }' "$tmp/t1.ccdf"
check "--ccdf: one CCDF of x and the series', levels up, pf down" $?
# The series fails when any barrier is passed: its Pf is at least each
# one's, up to the estimates' scatter (three c.o.v.s of either).
awk -F, 'NR > 1 { pf[$1 $2] = $3; cov[$1 $2] = $4 }
    END { s = pf["series1"]; for (k in pf) { c = cov[k] > cov["series1"] ? cov[k] : cov["series1"]
          if (s * (1 + 3 * c) < pf[k]) exit 1 } }' "$tmp/t1.out"
check "--series: Pf >= each barrier's Pf (up to 3 c.o.v.)" $? "$(cat "$tmp/t1.out")"
# A structure: the three-storey model's observed drift d2 and DOF a.
# shellcheck disable=SC2086
"$bin" rare $small --model "$model" --barrier d2=0.9 --barrier a=1.2 --series --seed 2 \
    --out "$tmp/m.out" 2>"$tmp/stderr"
rc=$?
[ $rc -eq 0 ] && [ "$(cut -d, -f1,2 "$tmp/m.out" | tr '\n' ' ')" = "quantity,barrier d2,0.9 a,1.2 series,1 " ]
check "--model: an observed drift and a DOF by name, and their series" $? "exit $rc" \
    "$(cat "$tmp/m.out" "$tmp/stderr")"
awk -F, 'NR > 1 { pf[$1] = $3; cov[$1] = $4 }
    END { for (k in pf) if (pf["series"] * (1 + 3 * (cov[k] + cov["series"])) < pf[k]) exit 1 }' \
    "$tmp/m.out"
check "--model --series: Pf >= each barrier's Pf (up to 3 c.o.v.)" $? "$(cat "$tmp/m.out")"

# --- Plain Monte Carlo counts the failures of fracdamp ensemble's samples
# (sample i is the load reseeded to (seed, i) in both): the same count as
# the passage file's last row, whatever the barrier, one-sided or not.
mc_against_ensemble() { # DESC RARE-AND-ENSEMBLE-OPTIONS...
    desc=$1
    shift
    "$bin" rare --estimator mc --samples 300 --seed 7 --quiet "$@" --out "$tmp/mc.out" &&
        "$bin" ensemble --samples 300 --seed 7 --quiet "$@" --passage "$tmp/mc.passage" \
            --out /dev/null
    rc=$?
    ours=$(awk -F, 'NR == 2 { printf "%.0f", $3 * 300 }' "$tmp/mc.out")
    theirs=$(tail -n 1 "$tmp/mc.passage" | awk -F, '{ printf "%.0f", $2 * 300 }')
    [ $rc -eq 0 ] && [ -n "$ours" ] && [ "$ours" = "$theirs" ] && [ "$ours" -gt 0 ] &&
        [ "$ours" -lt 300 ]
    check "$desc: rare --estimator mc fails $ours of 300, ensemble's passage $theirs" $? "exit $rc"
}
mc_against_ensemble "white noise, |x| >= 1.3" --forcing white --dt 0.02 --t-end 5 --barrier 1.3
mc_against_ensemble "spectral, x >= 1.2 one-sided" --forcing spectral --M 100 --dt 0.02 \
    --t-end 5 --barrier 1.2 --one-sided
mc_against_ensemble "spectral, Gaussian amplitudes, |x| >= 1.2" --forcing spectral \
    --amplitudes gaussian --M 100 --dt 0.02 --t-end 5 --barrier 1.2
mc_against_ensemble "--model, drift d2 >= 0.9" --model "$model" --forcing white --dt 0.02 \
    --t-end 5 --barrier d2=0.9

# --- --method subset | mc: the estimator's other name.
# shellcheck disable=SC2086
"$bin" rare $small --barrier 1.8 --seed 3 --method subset --out "$tmp/alias.out" &&
    "$bin" rare $small --barrier 1.8 --seed 3 --out "$tmp/default.out" &&
    cmp -s "$tmp/alias.out" "$tmp/default.out"
check "--method subset: the default estimator, the same bytes" $?
"$bin" rare --forcing white --dt 0.02 --t-end 5 --barrier 1.3 --samples 300 --method mc --quiet \
    --out "$tmp/alias.out" &&
    "$bin" rare --forcing white --dt 0.02 --t-end 5 --barrier 1.3 --samples 300 --estimator mc \
        --quiet --out "$tmp/mc.out" && cmp -s "$tmp/alias.out" "$tmp/mc.out"
check "--method mc = --estimator mc, the same bytes" $?
"$bin" rare --forcing white --dt 0.02 --t-end 5 --barrier 1.3 --samples 100 --method gl \
    --estimator mc --quiet --out "$tmp/gl.out"
rc=$?
[ $rc -eq 0 ] && [ "$(field "$tmp/gl.out" x 8)" = 100 ]
check "--method gl --estimator mc: the GL integrator, plain Monte Carlo" $? "exit $rc"

# --- Pf = 1 and no failure at all are results, not errors.
# shellcheck disable=SC2086
"$bin" rare $small --barrier 1e-6 --out "$tmp/one.out"
rc=$?
[ $rc -eq 0 ] && [ "$(cut -d, -f3,4,7 "$tmp/one.out" | sed -n 2p)" = "1,0,1" ]
check "a tiny barrier: Pf = 1, c.o.v. 0, one level" $? "exit $rc" "$(cat "$tmp/one.out")"
"$bin" rare --forcing white --dt 0.02 --t-end 5 --barrier 100 --estimator mc --samples 50 \
    --quiet --out "$tmp/zero.out"
rc=$?
row=$(sed -n 2p "$tmp/zero.out")
# Wilson's 95 % upper end for 0 of 50: z^2 / (n + z^2) = 0.0713.
[ $rc -eq 0 ] && echo "$row" | awk -F, '{ exit !($3 == 0 && $4 == "" && $5 == 0 &&
    $6 > 0.07 && $6 < 0.072 && $8 == 50) }'
check "plain Monte Carlo without a failure: Pf 0, c.o.v. empty, the bound" $? "exit $rc" "$row"
# shellcheck disable=SC2086
"$bin" rare $small --barrier 100 --max-levels 2 --out "$tmp/zero.out"
rc=$?
row=$(sed -n 2p "$tmp/zero.out")
[ $rc -eq 0 ] && echo "$row" | awk -F, '{ exit !($3 == 0 && $4 == "" && $6 > 0 && $7 == 2) }'
check "subset simulation without a failure in --max-levels: Pf 0 and its bound" $? "exit $rc" "$row"

# --- Progress on stderr with --progress; nothing without.
# shellcheck disable=SC2086
"$bin" rare ${small% --quiet} --barrier 1.8 --progress --out "$tmp/p.out" 2>"$tmp/stderr" &&
    grep -q 'evaluations, x 1.8' "$tmp/stderr" && grep -q '100%' "$tmp/stderr"
check "--progress: a bar per estimate, closed at 100 %" $? "$(tr '\r' '\n' <"$tmp/stderr" | tail -n 2)"
# shellcheck disable=SC2086
"$bin" rare $small --barrier 1.8 >"$tmp/stdout.csv" 2>"$tmp/stderr" && [ ! -s "$tmp/stderr" ] &&
    [ "$(wc -l <"$tmp/stdout.csv")" -eq 2 ]
check "no --out: standard output; not a terminal: no bar" $?

# --- A diverged sample: exit 3, no file.
# shellcheck disable=SC2086
"$bin" rare $small --barrier 1 --bound 0.5 $(files dv) 2>"$tmp/stderr"
rc=$?
[ $rc -eq 3 ] && [ ! -e "$tmp/dv.out" ] && [ ! -e "$tmp/dv.trace" ] && grep -q -- '--bound' "$tmp/stderr"
check "a sample past --bound: exit 3 naming --bound, no file" $? "exit $rc" "$(cat "$tmp/stderr")"

# --- Every bad value: exit 2, one line naming the option, no file left.
expect_usage() { # DESC OPTION ARGS...
    desc=$1 opt=$2
    shift 2
    rm -f "$tmp/u.out" "$tmp/u.trace" "$tmp/u.ccdf"
    "$bin" rare --forcing white --dt 0.02 --t-end 1 --quiet $(files u) "$@" >/dev/null 2>"$tmp/stderr"
    rc=$?
    if [ $rc -ne 2 ]; then
        fail "$desc" "exit $rc, expected 2" "$(cat "$tmp/stderr")"
    elif [ "$(wc -l <"$tmp/stderr")" -ne 1 ] || ! grep -q -- "--$opt" "$tmp/stderr"; then
        fail "$desc" "stderr should be one line naming --$opt:" "$(cat "$tmp/stderr")"
    elif [ -e "$tmp/u.out" ] || [ -e "$tmp/u.trace" ] || [ -e "$tmp/u.ccdf" ] ||
        ls -A "$tmp" | grep -q '^\.fracdamp-'; then
        fail "$desc" "an output file was left behind"
    else
        pass "$desc"
    fi
}
b="--barrier 1"
expect_usage "no --barrier" barrier
expect_usage "--barrier 0" barrier --barrier 0
expect_usage "--barrier -1" barrier --barrier -1
expect_usage "--barrier 1e400 (not finite)" barrier --barrier 1e400
expect_usage "--barrier inf" barrier --barrier inf
expect_usage "--barrier x=1 for the oscillator" barrier --barrier x=1
expect_usage "--barrier of a quantity the model has not" barrier --model "$model" --barrier storey9=1
expect_usage "--barrier NAME=0 of a model" barrier --model "$model" --barrier d2=0
expect_usage "--p0 0" p0 $b --p0 0
expect_usage "--p0 0.6" p0 $b --p0 0.6
expect_usage "--p0 0.3 (1/p0 not whole)" p0 $b --p0 0.3
expect_usage "--p0 0.1 --level-samples 205 (p0 N not whole)" p0 $b --p0 0.1 --level-samples 205
expect_usage "--p0 nan" p0 $b --p0 nan
expect_usage "--level-samples 50 (< 10 / p0)" level-samples $b --level-samples 50
expect_usage "--level-samples 0" level-samples $b --level-samples 0
expect_usage "--level-samples 18 --p0 0.5 (< 10 / p0)" level-samples $b --level-samples 18 --p0 0.5
expect_usage "--max-levels 0" max-levels $b --max-levels 0
expect_usage "--max-levels 1001" max-levels $b --max-levels 1001
expect_usage "--move xyz" move $b --move xyz
expect_usage "--estimator xyz" estimator $b --estimator xyz
expect_usage "--samples with subset simulation" samples $b --samples 100
expect_usage "--samples 0 with mc" samples $b --estimator mc --samples 0
expect_usage "--p0 with mc" p0 $b --estimator mc --p0 0.2
expect_usage "--level-samples with --method mc" level-samples $b --method mc --level-samples 100
expect_usage "--move with mc" move $b --estimator mc --move mma
expect_usage "--method xyz" method $b --method xyz
expect_usage "--method mc --estimator mc" estimator $b --method mc --estimator mc
expect_usage "--method subset --method gl (given twice)" method $b --method subset --method gl
expect_usage "--forcing harmonic (not random)" forcing $b --forcing harmonic
expect_usage "--forcing file: (not random)" forcing $b --forcing "file:$model"
expect_usage "--threads 0" threads $b --threads 0
expect_usage "--progress --quiet" quiet $b --progress
expect_usage "--newton with rare" newton $b --method gl --newton 2
expect_usage "--t-end 0" t-end $b --t-end 0
"$bin" rare $small $b --out "$tmp/same.csv" --trace "$tmp/same.csv" 2>"$tmp/stderr"
rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <"$tmp/stderr")" -eq 1 ] && grep -q -- '--trace' "$tmp/stderr" &&
    [ ! -e "$tmp/same.csv" ]
check "--trace and --out one file: exit 2 naming them, no file" $? "exit $rc" "$(cat "$tmp/stderr")"
expect_usage "--ccdf in a missing directory" ccdf $b --ccdf "$tmp/none/c.csv"
expect_usage "--shard (not yet)" shard $b --shard 1/2
# --move is any case; aCS and acs the same estimator.
# shellcheck disable=SC2086
"$bin" rare $small --barrier 1.8 --move acs --out "$tmp/acs.out" &&
    "$bin" rare $small --barrier 1.8 --move aCS --out "$tmp/aCS.out" && cmp -s "$tmp/acs.out" "$tmp/aCS.out" &&
    "$bin" rare $small --barrier 1.8 --move MMA --out "$tmp/mma.out"
check "--move acs = aCS, MMA accepted" $?

echo "1..$n"
[ $failed -eq 0 ]
