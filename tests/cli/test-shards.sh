#!/bin/sh
# fracdamp ensemble --shard I/N --partial FILE and fracdamp merge (issue 18):
# 1 of 1, 2 of 2 and 5 of 5 shards merged give the bytes of one run, for the
# oscillator and for a structure (--model), whatever the shards' threads
# and the order of the partials; a merge refuses, with exit 2 and the file
# named, a missing, repeated, damaged, truncated or foreign partial and
# leaves no output. One TAP line per case.
# usage: test-shards.sh FRACDAMP_PROGRAM SOURCE_ROOT
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
fail() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }
check() { desc=$1; shift; if "$@"; then pass "$desc"; else fail "$desc" "$(cat "$tmp/err" 2>/dev/null)"; fi; }
cd "$tmp" || exit 1

sdof="--preset paper1 --grid compact --samples 300 --t-end 20 --dt 0.01 --every 10 --barrier 0.5"
model="--model $src/tests/cli/three-storey.model --samples 140 --t-end 5 --dt 0.005 --every 10 --S0 0.05 --barrier d2=0.2"
# What a merge needs besides the partials: the model file the shards read.
input_sdof=""
input_model="--model $src/tests/cli/three-storey.model"
outs() { echo "--out $1.csv --pdf $1.pdf --stats $1.stats --peaks $1.peaks --passage $1.pass --crossings $1.cross"; }
same() { for f in csv pdf stats peaks pass cross; do cmp -s "$1.$f" "$2.$f" || return 1; done; }

for kind in sdof model; do
    eval "opts=\$$kind inputs=\$input_$kind"
    # shellcheck disable=SC2086
    "$bin" ensemble $opts --threads 2 $(outs whole_$kind) 2>"$tmp/err" ||
        fail "$kind: the whole run" "$(cat "$tmp/err")"
    for N in 1 2 5; do
        i=1 ok=1 parts=""
        while [ $i -le $N ]; do
            # shellcheck disable=SC2086
            "$bin" ensemble $opts --threads $((1 + i % 2)) --shard $i/$N \
                --partial "${kind}_${N}_$i.part" 2>"$tmp/err" || ok=0
            parts="${kind}_${N}_$i.part $parts" # reversed: the order does not matter
            i=$((i + 1))
        done
        # shellcheck disable=SC2086
        if [ $ok -eq 1 ] && "$bin" merge $(outs merged_${kind}_$N) $inputs $parts 2>"$tmp/err" &&
            same "whole_$kind" "merged_${kind}_$N"; then
            pass "$kind: $N of $N shards merged give the bytes of one run"
        else
            fail "$kind: $N of $N shards merged give the bytes of one run" "$(cat "$tmp/err")"
        fi
    done
done

# --- More shards than blocks: empty shards are valid and merge (issue 26) --
# 37 samples are one block, 130 three: 3 and 10 shards leave some empty
# (shard 1 of 10 among them), with barriers and without.
plain_outs() { echo "--out $1.csv --pdf $1.pdf --stats $1.stats"; }
plain_same() { for f in csv pdf stats; do cmp -s "$1.$f" "$2.$f" || return 1; done; }
# The issue's own case, the defaults' short tag, too: the old size check
# refused an empty partial only when its tag was short.
for spec in "37:--preset paper1 --grid compact --t-end 30 --dt 0.01 --every 20" \
    "130:--preset paper1 --grid compact --t-end 5 --dt 0.01 --every 10" "130d:--t-end 5"; do
    S=${spec%%:*} extra=${spec#*:}
    for with in barrier plain; do
        base="--samples ${S%d} $extra"
        o=plain_outs cmp_=plain_same
        [ $with = barrier ] && base="$base --barrier 0.5" o=outs cmp_=same
        # shellcheck disable=SC2086
        "$bin" ensemble $base $($o whole_$S$with) 2>"$tmp/err" ||
            fail "$S samples ($with): the whole run" "$(cat "$tmp/err")"
        for N in 1 3 10; do
            i=1 ok=1 parts=""
            while [ $i -le $N ]; do
                # shellcheck disable=SC2086
                "$bin" ensemble $base --shard $i/$N --partial "e${S}${with}_${N}_$i.part" 2>"$tmp/err" || ok=0
                parts="$parts e${S}${with}_${N}_$i.part"
                i=$((i + 1))
            done
            d="$S samples ($with): $N of $N shards (empty ones included) merge to the bytes of one run"
            # shellcheck disable=SC2086
            if [ $ok -eq 1 ] && "$bin" merge $($o merged_e${S}${with}_$N) $parts 2>"$tmp/err" &&
                $cmp_ "whole_$S$with" "merged_e${S}${with}_$N"; then
                pass "$d"
            else
                fail "$d" "$(cat "$tmp/err")"
            fi
        done
    done
done

# --- Refusals: exit 2, one line naming the file, no output ---------------
refuse() { # DESC PATTERN PARTIAL...
    desc=$1 pattern=$2
    shift 2
    rm -f refused.csv
    "$bin" merge --out refused.csv "$@" 2>"$tmp/err"
    rc=$?
    if [ $rc -eq 2 ] && [ ! -e refused.csv ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
        grep -q -- "$pattern" "$tmp/err"; then
        pass "$desc"
    else
        fail "$desc" "exit $rc" "$(cat "$tmp/err")"
    fi
}
refuse "a missing shard (2 of 5 left out): exit 2, blocks missing" "blocks missing" \
    sdof_5_1.part sdof_5_3.part sdof_5_4.part sdof_5_5.part
refuse "a repeated shard: exit 2, the file named" "sdof_5_3.part" \
    sdof_5_1.part sdof_5_2.part sdof_5_3.part sdof_5_3.part sdof_5_4.part sdof_5_5.part
cp sdof_5_2.part damaged.part
printf 'X' | dd of=damaged.part bs=1 seek=600 conv=notrunc 2>/dev/null
refuse "a damaged partial (one byte changed): exit 2, the file named" "damaged.part: not a fracdamp partial" \
    sdof_5_1.part damaged.part sdof_5_3.part sdof_5_4.part sdof_5_5.part
head -c 1000 sdof_5_4.part >short.part
refuse "a truncated partial: exit 2, the file named" "short.part" \
    sdof_5_1.part sdof_5_2.part sdof_5_3.part short.part sdof_5_5.part
# shellcheck disable=SC2086
"$bin" ensemble $sdof --seed 9 --shard 2/5 --partial other_seed.part 2>"$tmp/err"
refuse "a shard of another run (--seed 9): exit 2, the file named" "other_seed.part: from another run" \
    sdof_5_1.part other_seed.part sdof_5_3.part sdof_5_4.part sdof_5_5.part
# shellcheck disable=SC2086
"$bin" ensemble $sdof --shard 2/3 --partial other_split.part 2>"$tmp/err"
# 2/3 holds blocks 1 and 2 of the 5; 3/5 holds block 2 again. (A shard of
# another split holding exactly the blocks of the one it replaces merges.)
refuse "a shard of another split overlapping (2/3 among fifths): exit 2" "other_split.part\|sdof_5_3.part" \
    sdof_5_1.part other_split.part sdof_5_3.part sdof_5_4.part sdof_5_5.part
refuse "a model's shard among the oscillator's: exit 2, the file named" "model_2_2.part" \
    sdof_2_1.part model_2_2.part
cp whole_sdof.csv text.part
refuse "a CSV file given as a partial: exit 2, the file named" "text.part" text.part sdof_1_1.part
refuse "an unreadable partial: exit 2, the file named" "nowhere.part: cannot read" nowhere.part

# --- The options of a shard run ----------------------------------------
bad_option() { # DESC OPTION ARGS...
    desc=$1 opt=$2
    shift 2
    "$bin" ensemble $sdof "$@" 2>"$tmp/err"
    rc=$?
    if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "--$opt" "$tmp/err"; then
        pass "$desc"
    else
        fail "$desc" "exit $rc" "$(cat "$tmp/err")"
    fi
}
bad_option "--shard without --partial: exit 2" shard --shard 1/2
bad_option "--partial without --shard: exit 2" partial --partial x.part
bad_option "--shard 0/2: exit 2" shard --shard 0/2 --partial x.part
bad_option "--shard 3/2: exit 2" shard --shard 3/2 --partial x.part
bad_option "--shard 1/2x: exit 2" shard --shard 1/2x --partial x.part
bad_option "--shard with --pdf: exit 2 (merge writes it)" pdf --shard 1/2 --partial x.part --pdf x.pdf
[ ! -e x.part ] && pass "no partial is left by a refused shard run" || fail "no partial is left by a refused shard run"

# --- Many partials: every header first, then one partial at a time -------
# (issue 26: merge read every file whole before checking any - 2000 copies
# of 600 kB took 1.2 GB). 300 copies of one partial, as distinct files, are
# refused from their headers, a copy named; 100 genuine shards (90 of them
# empty) merge to the whole run's bytes. The peak memory is printed, not
# checked (docs/distributed.md has the measurements).
mkdir many
i=1
while [ $i -le 300 ]; do cp sdof_5_3.part "many/c$i.part"; i=$((i + 1)); done
refuse "300 copies of one partial: exit 2, a copy named" "many/c[0-9]*\.part: from another run, or it repeats" \
    many/c*.part
small="--preset paper1 --grid compact --samples 640 --t-end 1 --dt 0.01 --every 10 --barrier 0.5"
# shellcheck disable=SC2086
"$bin" ensemble $small --out whole_small.csv --peaks whole_small.peaks 2>"$tmp/err" ||
    fail "640 samples: the whole run" "$(cat "$tmp/err")"
i=1 ok=1
while [ $i -le 100 ]; do
    # shellcheck disable=SC2086
    "$bin" ensemble $small --shard $i/100 --partial "many/s$i.part" 2>"$tmp/err" || ok=0
    i=$((i + 1))
done
rss=""
if [ -x /usr/bin/time ]; then
    /usr/bin/time -f "%M" -o "$tmp/rss" "$bin" merge --out merged_small.csv --peaks merged_small.peaks \
        many/s*.part 2>"$tmp/err"
    rc=$?
    rss=$(tail -n 1 "$tmp/rss")
else
    "$bin" merge --out merged_small.csv --peaks merged_small.peaks many/s*.part 2>"$tmp/err"
    rc=$?
fi
if [ $ok -eq 1 ] && [ $rc -eq 0 ] && cmp -s whole_small.csv merged_small.csv &&
    cmp -s whole_small.peaks merged_small.peaks; then
    pass "100 shards of 640 samples (90 empty) merge to the bytes of one run"
else
    fail "100 shards of 640 samples (90 empty) merge to the bytes of one run" "exit $rc" "$(cat "$tmp/err")"
fi
[ -n "$rss" ] && echo "# the merge of 100 partials: peak RSS $rss kB"

echo "1..$n"
[ $failed -eq 0 ]
