#!/bin/sh
# fracdamp-mpi (issue 18): for (ranks, threads) = (1, 1), (2, 1), (3, 2) and
# (4, 1), oversubscribed on this machine, the moments, pdf, stats and peaks
# files are byte-identical to `fracdamp ensemble --threads 2`, for the
# oscillator and for a structure (--model); a diverged sample exits 3 and a
# bad option 2, with no output file. One TAP line per case.
# usage: test-mpi.sh FRACDAMP FRACDAMP_MPI MPIRUN SOURCE_ROOT
set -u
abs() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }
bin=$(abs "$1") mpi=$(abs "$2") mpirun=$3 src=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
fail() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }
cd "$tmp" || exit 1
run_mpi() { # RANKS COMMAND...: the job's exit status (its chatter to err)
    r=$1
    shift
    timeout 300 "$mpirun" --allow-run-as-root --oversubscribe -np "$r" "$mpi" "$@" >mpi.out 2>err
}

sdof="--preset paper1 --grid compact --samples 700 --t-end 20 --dt 0.01 --every 10 --barrier 0.5"
model="--model $src/tests/cli/three-storey.model --samples 200 --t-end 5 --dt 0.005 --every 10 --S0 0.05 --barrier d2=0.2"
outs() { echo "--out $1.csv --pdf $1.pdf --stats $1.stats --peaks $1.peaks"; }
same() { for f in csv pdf stats peaks; do cmp -s "$1.$f" "$2.$f" || return 1; done; }

for kind in sdof model; do
    eval "opts=\$$kind"
    # shellcheck disable=SC2086
    "$bin" ensemble $opts --threads 2 $(outs one_$kind) 2>err || fail "$kind: fracdamp ensemble" "$(cat err)"
    for rt in "1 1" "2 1" "3 2" "4 1"; do
        set -- $rt
        rm -f mpi_$kind.*
        # shellcheck disable=SC2086
        if run_mpi "$1" ensemble $opts --threads "$2" $(outs mpi_$kind) && same one_$kind mpi_$kind; then
            pass "$kind: $1 rank(s) x $2 thread(s) give the bytes of fracdamp ensemble --threads 2"
        else
            fail "$kind: $1 rank(s) x $2 thread(s) give the bytes of fracdamp ensemble --threads 2" "$(cat err)"
        fi
    done
done

diverge="--preset paper1 --grid compact --samples 300 --t-end 20 --dt 0.01 --every 10 --eps -1 --S0 0.3 --bound 100"
# shellcheck disable=SC2086
"$bin" ensemble $diverge --threads 2 --out d1.csv 2>err1
# shellcheck disable=SC2086
run_mpi 3 ensemble $diverge --threads 1 --out d3.csv
rc=$?
first=$(grep -o 'sample [0-9]* diverged' err1)
if [ $rc -eq 3 ] && [ ! -e d3.csv ] && [ -n "$first" ] && grep -q "$first" err; then
    pass "a diverged sample: exit 3, the same first sample ($first), no output"
else
    fail "a diverged sample: exit 3, the same first sample, no output" "exit $rc" "$(cat err)"
fi
run_mpi 2 ensemble --samples 0 --out x.csv
rc=$?
[ $rc -eq 2 ] && [ ! -e x.csv ] && grep -q -- '--samples' err && pass "a bad option: exit 2, named, no output" ||
    fail "a bad option: exit 2, named, no output" "exit $rc" "$(cat err)"
# Every rank finds the same fault; rank 0 alone says it (issue 26's pass: one
# line per rank, interleaved), and --help is printed once.
run_mpi 3 ensemble --samples 0 --out same.csv
rc=$?
[ $rc -eq 2 ] && [ "$(grep -o 'fracdamp ensemble:' err | wc -l)" -eq 1 ] && pass "a refusal is one line from 3 ranks" ||
    fail "a refusal is one line from 3 ranks" "exit $rc" "$(cat err)"
run_mpi 3 ensemble --help
[ "$(grep -c '^usage: fracdamp ensemble' mpi.out)" -eq 1 ] && pass "--help is printed once by 3 ranks" ||
    fail "--help is printed once by 3 ranks" "$(head -3 mpi.out)"
run_mpi 2 ensemble --preset paper1 --samples 10 --partial x.part --shard 1/2
rc=$?
[ $rc -eq 2 ] && [ ! -e x.part ] && pass "--partial is fracdamp's, not fracdamp-mpi's: exit 2" ||
    fail "--partial is fracdamp's, not fracdamp-mpi's: exit 2" "exit $rc" "$(cat err)"

# A rank killed (SIGKILL) in the middle: the job fails, nothing written.
long="--preset paper1 --grid compact --samples 4000 --t-end 40 --dt 0.01 --every 10 --seed 424242"
# shellcheck disable=SC2086
timeout 300 "$mpirun" --allow-run-as-root --oversubscribe -np 2 "$mpi" ensemble $long --threads 1 \
    --out killed.csv >mpi.out 2>err &
job=$!
victim=""
waited=0
while [ -z "$victim" ] && [ $waited -lt 200 ]; do
    sleep 0.05
    victim=$(pgrep -f "^$mpi ensemble .*--seed 424242" | tail -n 1)
    waited=$((waited + 1))
done
sleep 0.3
[ -n "$victim" ] && kill -9 "$victim"
wait $job
rc=$?
if [ -n "$victim" ] && [ $rc -ne 0 ] && [ ! -e killed.csv ] && ! ls -A | grep -q '^\.fracdamp-'; then
    pass "a rank killed with SIGKILL: the job exits $rc, no output, no temporary file"
else
    fail "a rank killed with SIGKILL: non-zero exit, no output" "victim '$victim', exit $rc" "$(ls -A)"
fi

echo "1..$n"
[ $failed -eq 0 ]
