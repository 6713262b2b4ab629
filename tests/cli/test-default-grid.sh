#!/bin/sh
# The default --grid is the split compact bank (issue 27, item 1): without
# --grid, a linear run's harmonic steady state is within 1e-5 of the exact
# |H(W)| (the oscillator) and |X_i(W)| (a 2-DOF model file); the default is
# `--grid compact` bit for bit; --preset implies the paper grid; outside the
# compact bank's range the refusal names the way out. One TAP line per case.
# usage: test-default-grid.sh FRACDAMP_PROGRAM SOURCE_DIR
set -u
bin=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
fail() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }
within() { awk -v e="$1" -v tol="$2" 'BEGIN { exit !(e < tol && e > -tol) }'; }

# Tolerance 1e-5: the compact bank's kernel is within 1e-6 of t^-a/Gamma(1-a)
# on [dt, t-end] and the split step's error at dt = 0.002 is ~1e-8 (docs/
# accuracy.md), so the bank's steady state is within a few 1e-6 of the exact
# one (measured: 7e-8 .. 1.3e-6). The fractional transient decays as a power
# law (~t^-(1+a)): at t = 1500 it is ~1e-4 of the load, but it is smooth
# over a period, so the least-squares fit of cos/sin over the last 20
# periods (its projection on them) moves the amplitude by < 1e-8 (the fit
# over the last 2, 8 and 20 periods agrees to 2e-11). The paper grid, the
# pre-1.2 default, is 1e-3 .. 1e-1 off here.
T=1500
t0() { awk -v T="$T" -v W="$1" 'BEGIN { print T - 40 * atan2(0, -1) / W }'; }
for case in "0.3 0.7" "0.6 1.5" "0.5 3"; do
    set -- $case
    a=$1 W=$2
    "$bin" sample --method maxwell --alpha "$a" --eps 0 --forcing harmonic --omega "$W" \
        --t-end "$T" --every 5 --out "$tmp/h.csv"
    e=$(awk -F, -v W="$W" -v a="$a" -v T0="$(t0 "$W")" -f "$src/tests/cli/amplitude.awk" "$tmp/h.csv")
    within "$e" 1e-5 && pass "default grid: a = $a, W = $W amplitude within 1e-5 of |H| ($e)" ||
        fail "default grid: a = $a, W = $W amplitude within 1e-5 of |H|" "relative error $e"
done

# The default is --grid compact, bit for bit; the paper grid is another bank.
"$bin" sample --t-end 5 --out "$tmp/d.csv" && "$bin" sample --t-end 5 --grid compact --out "$tmp/c.csv" &&
    cmp -s "$tmp/d.csv" "$tmp/c.csv" && pass "no --grid is --grid compact, bit for bit" ||
    fail "no --grid is --grid compact, bit for bit"
"$bin" sample --t-end 5 --grid paper --out "$tmp/p.csv" && ! cmp -s "$tmp/d.csv" "$tmp/p.csv" &&
    pass "--grid paper is not the default" || fail "--grid paper is not the default"
# A preset is the paper: its grid too, unless --grid is given.
for p in paper1 paper2; do
    al=0.3
    [ $p = paper2 ] && al="0.6 --eps 4"
    # shellcheck disable=SC2086
    "$bin" sample --t-end 5 --alpha $al --grid paper --out "$tmp/p.csv"
    "$bin" sample --t-end 5 --preset $p --out "$tmp/q.csv" && cmp -s "$tmp/p.csv" "$tmp/q.csv" &&
        pass "--preset $p implies --grid paper" || fail "--preset $p implies --grid paper"
    # shellcheck disable=SC2086
    "$bin" sample --t-end 5 --alpha $al --out "$tmp/p.csv"
    "$bin" sample --t-end 5 --preset $p --grid compact --out "$tmp/q.csv" && cmp -s "$tmp/p.csv" "$tmp/q.csv" &&
        pass "--preset $p --grid compact is the compact bank" ||
        fail "--preset $p --grid compact is the compact bank"
done
"$bin" ensemble --samples 3 --t-end 2 --every 50 --out "$tmp/d.csv" &&
    "$bin" ensemble --samples 3 --t-end 2 --every 50 --grid compact --out "$tmp/c.csv" &&
    cmp -s "$tmp/d.csv" "$tmp/c.csv" && pass "ensemble: no --grid is --grid compact" ||
    fail "ensemble: no --grid is --grid compact"
"$bin" moments --eps 0 --operator bank --out "$tmp/d.csv" &&
    "$bin" moments --eps 0 --operator bank --grid compact --out "$tmp/c.csv" &&
    cmp -s "$tmp/d.csv" "$tmp/c.csv" && pass "moments --operator bank: no --grid is --grid compact" ||
    fail "moments --operator bank: no --grid is --grid compact"
# The exact stationary moments use no bank: the compact bank's limits
# (alpha >= 0.02, t-end > dt) do not refuse them, as in 1.1.
"$bin" moments --eps 0 --alpha 0.01 --out "$tmp/e.csv" 2>"$tmp/err" &&
    "$bin" moments --eps 0 --alpha 0.01 --grid paper --out "$tmp/p.csv" &&
    cmp -s "$tmp/e.csv" "$tmp/p.csv" && "$bin" moments --eps 0 --t-end 0.001 --out "$tmp/t.csv" &&
    pass "moments (exact operator): no bank's limits refuse alpha 0.01 or t-end 0.001" ||
    fail "moments (exact operator): no bank's limits refuse alpha 0.01 or t-end 0.001" "$(cat "$tmp/err")"

# A 2-DOF model file, two orders: each DOF's amplitude against |X_i(W)|,
# X = Z(W)^-1 p, Z = -W^2 M + K + sum c (iW)^a B (docs/structures.md).
cat >"$tmp/two.model" <<'EOF'
dof a mass=1
dof b mass=0.5
load b scale=1
spring a ground k=2
spring b a k=1
springpot a ground c=0.4 alpha=0.5
springpot b a c=0.3 alpha=0.3
EOF
for W in 0.8 1.9; do
    "$bin" sample --model "$tmp/two.model" --forcing harmonic --omega "$W" --t-end "$T" --every 5 \
        --out "$tmp/m.csv"
    ref=$(python3 -c "
W = $W
s1, s2 = 0.4 * (1j * W) ** 0.5, 0.3 * (1j * W) ** 0.3
# Z = [[-W^2 + 2 + s1 + 1 + s2, -(1 + s2)], [-(1 + s2), -0.5 W^2 + 1 + s2]], p = (0, 1)
z11, z12, z22 = -W * W + 3 + s1 + s2, -(1 + s2), -0.5 * W * W + 1 + s2
det = z11 * z22 - z12 * z12
print('%.17g %.17g' % (abs(-z12 / det), abs(z11 / det)))")
    for col in 2 3; do
        ref_i=$(echo "$ref" | cut -d' ' -f$((col - 1)))
        e=$(awk -F, -v W="$W" -v k="$col" -v R="$ref_i" -v T0="$(t0 "$W")" '
            NR > 1 && $1 >= T0 {
                co = cos(W * $1); si = sin(W * $1)
                sxc += $k * co; sxs += $k * si; scc += co * co; sss += si * si; scs += co * si
            }
            END {
                det = scc * sss - scs * scs
                A = (sxc * sss - sxs * scs) / det; B = (sxs * scc - sxc * scs) / det
                printf "%.6e\n", sqrt(A * A + B * B) / R - 1
            }' "$tmp/m.csv")
        dof=$(head -1 "$tmp/m.csv" | cut -d, -f"$col")
        within "$e" 1e-5 && pass "default grid: 2-DOF model $dof at W = $W within 1e-5 of |X| ($e)" ||
            fail "default grid: 2-DOF model $dof at W = $W within 1e-5 of |X|" "relative error $e"
    done
done

# Outside the compact bank's range: exit 2, one line naming the option, the
# default and the way out; the way out works.
refused() { # DESC OPTION ARGS...
    desc=$1 opt=$2
    shift 2
    "$bin" "$@" --out "$tmp/x.csv" >/dev/null 2>"$tmp/err"
    rc=$?
    if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "--$opt:" "$tmp/err" &&
        grep -q -- "the default --grid" "$tmp/err" && grep -q -- "--grid paper | log or --method gl" "$tmp/err" &&
        [ ! -e "$tmp/x.csv" ]; then
        pass "$desc"
    else
        fail "$desc" "exit $rc" "$(cat "$tmp/err")"
    fi
}
refused "alpha 0.01 without --grid: refused naming --alpha and the way out" alpha sample --alpha 0.01 --t-end 1
refused "alpha 0.99 without --grid: refused (ensemble)" alpha ensemble --alpha 0.99 --t-end 1 --samples 2
refused "t-end <= dt without --grid: refused naming --grid" grid sample --t-end 0.002
printf 'dof a mass=1\nload a scale=1\nspring a ground k=1\nspringpot a ground c=1 alpha=0.01\n' >"$tmp/low.model"
"$bin" sample --model "$tmp/low.model" --t-end 1 --out "$tmp/x.csv" 2>"$tmp/err"
[ $? -eq 2 ] && grep -q -- "the default" "$tmp/err" && grep -q -- "--grid paper | log or --method gl" "$tmp/err" &&
    pass "a model's alpha 0.01 without --grid: refused naming the way out" ||
    fail "a model's alpha 0.01 without --grid: refused naming the way out" "$(cat "$tmp/err")"
for way in "--grid paper" "--grid log" "--method gl"; do
    # shellcheck disable=SC2086
    "$bin" sample --alpha 0.01 --t-end 1 $way --out "$tmp/x.csv" 2>"$tmp/err" &&
        pass "alpha 0.01 with $way runs" || fail "alpha 0.01 with $way runs" "$(cat "$tmp/err")"
done

# --help says it.
"$bin" sample --help | grep -q -- "--grid compact --dt" && "$bin" sample --help | grep -q "Changed in 1.2" &&
    pass "sample --help: the default --grid compact, changed in 1.2" ||
    fail "sample --help: the default --grid compact, changed in 1.2"

echo "1..$n"
[ "$failed" -eq 0 ]
