#!/bin/sh
# --amplitudes random-phase | gaussian (issue 28, item 1): the spectral
# load's amplitudes on every command that takes the load options. The
# default is today's bytes; gaussian is another load of the same PSD (so
# moments do not change), deterministic and thread-independent; a bad value
# or a load that is not spectral is exit 2 naming --amplitudes. One TAP
# line per case.
# usage: test-amplitudes.sh FRACDAMP_PROGRAM SOURCE_DIR
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
fail() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }
same() { cmp -s "$2" "$3" && pass "$1" || fail "$1" "$2 and $3 differ"; }

s="--t-end 2 --M 100 --dt 0.005"
e="--t-end 2 --M 100 --dt 0.005 --samples 24"
for cmd in sample ensemble moments; do
    "$bin" $cmd --help | grep -q -- '--amplitudes' && pass "$cmd --help lists --amplitudes" ||
        fail "$cmd --help lists --amplitudes"
done

# The default is random-phase, byte for byte.
"$bin" sample $s --out "$tmp/s0.csv" &&
    "$bin" sample $s --amplitudes random-phase --out "$tmp/s1.csv" &&
    "$bin" sample $s --amplitudes gaussian --out "$tmp/g1.csv" &&
    "$bin" sample $s --amplitudes=gaussian --out "$tmp/g2.csv" ||
    fail "sample runs" "exit $?"
same "sample: --amplitudes random-phase is the default's bytes" "$tmp/s0.csv" "$tmp/s1.csv"
same "sample: --amplitudes gaussian is deterministic" "$tmp/g1.csv" "$tmp/g2.csv"
cmp -s "$tmp/s0.csv" "$tmp/g1.csv" && fail "sample: gaussian is another load" ||
    pass "sample: gaussian is another load"
"$bin" sample $s --psd kanai-tajimi:15,0.6 --envelope trapezoid:0.5,1,2 --amplitudes gaussian \
    --out "$tmp/g3.csv" && [ "$(wc -l < "$tmp/g3.csv")" -eq 402 ] &&
    pass "sample: gaussian with --psd kanai-tajimi and --envelope" ||
    fail "sample: gaussian with --psd kanai-tajimi and --envelope"

# Ensembles: one thread or two, the same bytes; the partial's tag holds it.
"$bin" ensemble $e --threads 1 --amplitudes gaussian --out "$tmp/e1.csv" &&
    "$bin" ensemble $e --threads 2 --amplitudes gaussian --out "$tmp/e2.csv" &&
    "$bin" ensemble $e --threads 1 --out "$tmp/e0.csv" || fail "ensemble runs" "exit $?"
same "ensemble: gaussian, 1 and 2 threads byte-identical" "$tmp/e1.csv" "$tmp/e2.csv"
cmp -s "$tmp/e0.csv" "$tmp/e1.csv" && fail "ensemble: gaussian is another load" ||
    pass "ensemble: gaussian is another load"
"$bin" ensemble $e --amplitudes gaussian --shard 1/2 --partial "$tmp/p1" &&
    "$bin" ensemble $e --amplitudes gaussian --shard 2/2 --partial "$tmp/p2" &&
    "$bin" ensemble $e --shard 2/2 --partial "$tmp/q2" && "$bin" merge "$tmp/p1" "$tmp/p2" \
    --out "$tmp/m.csv" || fail "shards run" "exit $?"
same "ensemble: gaussian shards merge to the whole run" "$tmp/m.csv" "$tmp/e1.csv"
"$bin" merge "$tmp/p1" "$tmp/q2" --out "$tmp/m2.csv" 2>/dev/null
[ $? -eq 2 ] && pass "merge: shards with and without --amplitudes gaussian do not mix" ||
    fail "merge: shards with and without --amplitudes gaussian do not mix"

# Moments: the PSD is the same, so are the bytes.
for psd in white kanai-tajimi:15,0.6; do
    "$bin" moments --eps 0 --M 200 --psd $psd --out "$tmp/o0.csv" &&
        "$bin" moments --eps 0 --M 200 --psd $psd --amplitudes gaussian --out "$tmp/o1.csv" ||
        fail "moments runs" "exit $?"
    same "moments --psd $psd: --amplitudes gaussian changes nothing" "$tmp/o0.csv" "$tmp/o1.csv"
done

# Bad values: exit 2, one line naming --amplitudes, no output.
printf 't,f\n0,0\n3,1\n' > "$tmp/rec.csv"
bad() {
    desc=$1
    shift
    rm -f "$tmp/bad.csv"
    "$bin" "$@" --out "$tmp/bad.csv" > "$tmp/stdout" 2> "$tmp/stderr"
    rc=$?
    if [ $rc -eq 2 ] && [ "$(wc -l < "$tmp/stderr")" -eq 1 ] &&
        grep -q -- '--amplitudes' "$tmp/stderr" && [ ! -e "$tmp/bad.csv" ]; then
        pass "$desc"
    else
        fail "$desc" "exit $rc" "$(cat "$tmp/stderr")"
    fi
}
for cmd in sample ensemble moments; do
    bad "$cmd --amplitudes uniform: exit 2" $cmd --t-end 1 --amplitudes uniform
    bad "$cmd --amplitudes '': exit 2" $cmd --t-end 1 --amplitudes ''
    bad "$cmd --forcing white --amplitudes gaussian: exit 2" $cmd --t-end 1 --forcing white \
        --amplitudes gaussian
done
bad "sample --forcing harmonic --amplitudes random-phase: exit 2" sample --t-end 1 \
    --forcing harmonic --amplitudes random-phase
bad "ensemble --forcing file: --amplitudes gaussian: exit 2" ensemble --t-end 1 \
    --forcing "file:$tmp/rec.csv" --amplitudes gaussian

echo "1..$n"
[ "$failed" -eq 0 ]
