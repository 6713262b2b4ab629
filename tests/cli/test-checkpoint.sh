#!/bin/sh
# fracdamp ensemble --checkpoint FILE [--checkpoint-every S] [--resume]
# (issue 18): a run killed with SIGKILL at several points after its first
# checkpoints and resumed writes the bytes of an uninterrupted run; SIGTERM
# writes a final checkpoint and exits 143 without output; a checkpoint of
# another run, a damaged one, or a name that is not a regular file exit 2.
# One TAP line per case.
# usage: test-checkpoint.sh FRACDAMP_PROGRAM
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
fail() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }
cd "$tmp" || exit 1

# 1000 samples: 16 blocks of 64, so 16 chunks.
run="--preset paper1 --grid compact --samples 1000 --t-end 40 --dt 0.01 --every 10 --barrier 0.5"
outs() { echo "--out $1.csv --pdf $1.pdf --peaks $1.peaks"; }
same() { for f in csv pdf peaks; do cmp -s "$1.$f" "$2.$f" || return 1; done; }
done_chunks() { [ -f "$1" ] && od -An -t u8 -j 16 -N 8 "$1" | tr -d ' ' || echo 0; }

# shellcheck disable=SC2086
"$bin" ensemble $run --threads 2 $(outs whole) 2>err || fail "the uninterrupted run" "$(cat err)"

# Wait (at most 20 s) for a background run's first progress update in FILE:
# it comes from inside the run, where a signal means "checkpoint and stop",
# whereas a fixed sleep was outlasted by a slow start (sanitizers, a loaded
# host) and the signal came before the run could save anything.
wait_progress() { # FILE
    w=0
    while [ ! -s "$1" ] && [ $w -lt 400 ]; do
        sleep 0.05
        w=$((w + 1))
    done
}

# --- SIGKILL at three points, each after a checkpoint, then resume --------
killed=0
for target in 2 6 11; do
    # shellcheck disable=SC2086
    "$bin" ensemble $run --threads 1 --checkpoint ck --resume $(outs resumed) 2>err &
    pid=$!
    waited=0
    while [ "$(done_chunks ck)" -lt $target ] && kill -0 $pid 2>/dev/null && [ $waited -lt 600 ]; do
        sleep 0.05
        waited=$((waited + 1))
    done
    if kill -9 $pid 2>/dev/null; then
        killed=$((killed + 1))
    fi
    wait $pid 2>/dev/null
done
at_kill=$(done_chunks ck)
# shellcheck disable=SC2086
"$bin" ensemble $run --threads 2 --checkpoint ck --resume $(outs resumed) 2>err
rc=$?
if [ $rc -eq 0 ] && [ $killed -ge 2 ] && same whole resumed && [ ! -e ck ]; then
    pass "killed $killed times (SIGKILL, the last with $at_kill of 16 chunks saved) and resumed: the bytes of the uninterrupted run; the checkpoint removed"
else
    fail "SIGKILL and resume" "exit $rc, $killed kills" "$(cat err)"
fi
ls -A | grep -q '^\.fracdamp-' && fail "no temporary file left" "$(ls -A)" || pass "no temporary file left"

# --- SIGTERM: a final checkpoint, exit 143, no output ----------------------
rm -f term.csv term.pdf term.peaks
# shellcheck disable=SC2086
"$bin" ensemble $run --threads 1 --checkpoint ck2 --checkpoint-every 1000 --progress \
    $(outs term) 2>err &
pid=$!
wait_progress err
kill -TERM $pid
wait $pid
rc=$?
saved=$(done_chunks ck2)
# stderr: the progress bar's \r-separated updates, then one line.
tr '\r' '\n' <err | grep -v '^\[' | grep . >err.lines
if [ $rc -eq 143 ] && [ -f ck2 ] && [ ! -e term.csv ] && [ "$(wc -l <err.lines)" -eq 1 ] &&
    grep -q "interrupted by SIGTERM; 'ck2' holds $saved of 16 chunks" err.lines; then
    pass "SIGTERM writes a final checkpoint ($saved of 16 chunks), exits 143, no output"
else
    fail "SIGTERM writes a final checkpoint, exits 143, no output" "exit $rc" "$(cat err)"
fi
cp ck2 ck2.early
# shellcheck disable=SC2086
"$bin" ensemble $run --threads 2 --checkpoint ck2 --resume $(outs term) 2>err &&
    same whole term && pass "resumed after SIGTERM: the same bytes" ||
    fail "resumed after SIGTERM: the same bytes" "$(cat err)"

# --- Refusals -------------------------------------------------------------
refused() { # DESC PATTERN ARGS...
    desc=$1 pattern=$2
    shift 2
    "$bin" ensemble "$@" 2>err
    rc=$?
    if [ $rc -eq 2 ] && [ "$(wc -l <err)" -eq 1 ] && grep -q -- "$pattern" err; then
        pass "$desc"
    else
        fail "$desc" "exit $rc" "$(cat err)"
    fi
}
plain="--preset paper1 --grid compact --samples 1000 --t-end 40 --dt 0.01 --every 10"
# shellcheck disable=SC2086
"$bin" ensemble $plain --threads 1 --checkpoint ck3 --checkpoint-every 1000 --progress \
    --out x.csv 2>progress.txt &
pid=$!
wait_progress progress.txt
kill -HUP $pid # (a background job of a script ignores SIGINT)
wait $pid
# shellcheck disable=SC2086
refused "a checkpoint of another run (--seed 5) is refused: exit 2" "another run" \
    $plain --seed 5 --checkpoint ck3 --resume --out y.csv
# The SIGTERM checkpoint may hold no chunk yet: its run is still known.
# shellcheck disable=SC2086
refused "a checkpoint of another run, saved before any chunk, is refused" "another run" \
    $run --seed 5 --checkpoint ck2.early --resume --out y.csv --peaks y.peaks
printf 'FDCKPT01' >ck.old
dd if=ck2.early of=ck.old bs=8 skip=1 seek=1 2>/dev/null
# shellcheck disable=SC2086
refused "an older fracdamp's checkpoint (format 01) is refused, saying so" "older fracdamp" \
    $run --checkpoint ck.old --resume --out y.csv --peaks y.peaks
cp ck3 ck4
printf 'XXXXXXXX' | dd of=ck4 bs=1 seek=40 conv=notrunc 2>/dev/null
# shellcheck disable=SC2086
refused "a damaged checkpoint is refused: exit 2" "damaged" $plain --checkpoint ck4 --resume --out y.csv
mkfifo fifo
# shellcheck disable=SC2086
refused "a FIFO as the checkpoint is refused: exit 2, the FIFO kept" "not a regular file" \
    $run --checkpoint fifo --out y.csv
[ -p fifo ] || fail "the FIFO is still a FIFO"
[ -f ck3 ] || fail "SIGHUP left a checkpoint to resume from"
# shellcheck disable=SC2086
refused "--resume without --checkpoint: exit 2" "--resume" $run --resume --out y.csv
# shellcheck disable=SC2086
refused "--checkpoint-every -1: exit 2" "--checkpoint-every" $run --checkpoint ck5 --checkpoint-every -1 --out y.csv
# shellcheck disable=SC2086
refused "--checkpoint with --shard: exit 2" "--checkpoint" $run --checkpoint ck5 --shard 1/2 --partial p
[ ! -e y.csv ] && pass "no output from a refused run" || fail "no output from a refused run"

echo "1..$n"
[ $failed -eq 0 ]
