#!/bin/sh
# Hostile input to the files of fracdamp (issue 26): a crafted partial, a
# planted link, a checkpoint named like an input or an output, a crafted or
# stale checkpoint, two runs on one checkpoint. Every case checks the exit
# status, the one line on stderr, and that no file outside the named outputs
# changed (the victims' SHA-256 before and after). One TAP line per case.
# usage: test-hostile.sh FRACDAMP_PROGRAM SOURCE_ROOT
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$2
craft="python3 $src/tests/cli/craft.py"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
fail() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }
cd "$tmp" || exit 1

# Victims: files that no case may change, create or delete.
mkdir victims
for v in a b c secret; do echo "victim $v: do not touch" >"victims/$v"; done
victims_sum() { (cd victims && ls -A && sha256sum -- *) 2>&1; }
victims_before=$(victims_sum)
intact() { [ "$(victims_sum)" = "$victims_before" ]; }
V=$tmp/victims

# CASE DESC EXPECTED_RC PATTERN COMMAND...: exit status, one stderr line
# matching PATTERN, victims intact, and no output named out.* left.
case_() {
    desc=$1 want=$2 pattern=$3
    shift 3
    rm -f out.* merged.*
    "$@" >/dev/null 2>err
    rc=$?
    if [ $rc -eq "$want" ] && [ "$(wc -l <err)" -eq 1 ] && grep -q -- "$pattern" err && intact &&
        [ -z "$(ls out.* merged.* 2>/dev/null)" ]; then
        pass "$desc"
    else
        fail "$desc" "exit $rc (expected $want)" "$(cat err)" "victims: $(victims_sum | tr '\n' ' ')"
    fi
}

sdof="--preset paper1 --grid compact --samples 130 --t-end 5 --dt 0.01 --every 10"
# The same 3 blocks, long enough (~1 s a chunk) to be interrupted.
sdof_long="--preset paper1 --grid compact --samples 130 --t-end 400 --dt 0.005 --every 10"
# shellcheck disable=SC2086
"$bin" ensemble $sdof --shard 1/2 --partial p1.fdp && "$bin" ensemble $sdof --shard 2/2 --partial p2.fdp ||
    fail "the shards of the cases ran"
"$bin" merge --out whole.csv p1.fdp p2.fdp || fail "the genuine partials merge"

# --- 1. A partial is data: no option of its tag writes, reads or deletes --
hostile() { # DESC TAG_WORDS_TO_APPEND [PATTERN]
    $craft tag-append p1.fdp h1.fdp "$2" && $craft tag-append p2.fdp h2.fdp "$2" ||
        { fail "$1: crafted"; return; }
    case_ "$1" 2 "${3:-not a partial of this program}" "$bin" merge --out merged.csv h1.fdp h2.fdp
}
hostile "a tag adding --checkpoint /abs/victim: refused, the victim kept" "--checkpoint\n$V/a\n"
hostile "a tag adding --checkpoint=/abs/victim: refused" "--checkpoint=$V/a\n"
hostile "a tag adding --out /abs/file: refused, the file kept" "--out\n$V/b\n"
hostile "a tag adding --pdf /abs/new: refused, nothing created" "--pdf\n$V/new.csv\n"
hostile "a tag adding --shard 1/1 --partial /abs/file: refused" "--shard\n1/1\n--partial\n$V/c\n"
hostile "a tag adding --help: refused (not exit 0)" "--help\n"
hostile "a tag adding --threads 64: refused" "--threads\n64\n"
hostile "a tag adding --resume: refused" "--resume\n"
hostile "a tag adding --progress: refused" "--progress\n"
hostile "a tag adding an unknown option: refused" "--frobnicate\n1\n"
hostile "a tag adding a bare word: refused" "hello\n"
hostile "a tag with a control character: refused" "--seed\n1\\x1b[2J\n"
hostile "a tag option without its value: refused" "--seed\n"
hostile "a tag adding --model /abs/secret by path: refused, the secret not shown" \
    "--model\n$V/secret\n" "a file named otherwise than by its content's hash"
grep -q "do not touch" err && fail "the secret's content stays out of the message" "$(cat err)" ||
    pass "the secret's content stays out of the message"
hostile "a tag adding --forcing file:/abs/secret by path: refused" "--forcing\nfile:$V/secret\n" \
    "a file named otherwise"
hostile "a tag adding --psd=file:/abs/secret: refused" "--psd=file:$V/secret\n" "a file named otherwise"
sum=$(sha256sum "$V/secret" | cut -c1-64)
hostile "a tag naming a file by hash needs it from the merge's own --model" \
    "--model\nsha256:$sum\n" "--model: the shards' run read a file here"
$craft tag-append p1.fdp h1.fdp "--model\nsha256:$sum\n"
$craft tag-append p2.fdp h2.fdp "--model\nsha256:$sum\n"
echo "spring a b k=1" >other.model
case_ "merge --model with another file than the hash's: refused" 2 "is not the file the shards read" \
    "$bin" merge --model other.model --out merged.csv h1.fdp h2.fdp
case_ "merge --model when the run read none: refused" 2 "--model: the partials' run read no such file" \
    "$bin" merge --model other.model --out merged.csv p1.fdp p2.fdp
$craft tag p1.fdp h1.fdp "" && $craft tag p2.fdp h2.fdp ""
"$bin" merge --out merged.csv h1.fdp h2.fdp 2>err
[ $? -eq 2 ] && grep -q "another run" err && intact && pass "an empty tag (other options) is another run's" ||
    fail "an empty tag (other options) is another run's" "$(cat err)"

# --- 2. No predictable temporary name is followed ------------------------
ck_hash() { python3 -c 'import sys
h=0xcbf29ce484222325
for b in sys.argv[1].encode(): h=((h^b)*0x100000001b3)&(2**64-1)
print("%016x" % h)' "$1"; }
ln -s "$V/a" ".fracdamp-ckpt-$(ck_hash ck)"
# shellcheck disable=SC2086
"$bin" ensemble $sdof --checkpoint ck --out out.csv 2>err && cmp -s out.csv whole.csv && intact &&
    [ ! -e ck ] && pass "a link at the old fixed temporary name is not followed" ||
    fail "a link at the old fixed temporary name is not followed" "$(cat err)"
ln -s "$V/b" ".fracdamp-lock-$(ck_hash ck)"
# shellcheck disable=SC2086
case_ "a link at the lock's name: refused, its target kept" 2 "--checkpoint: 'ck': cannot make its lock" \
    "$bin" ensemble $sdof --checkpoint ck --out out.csv
rm -f .fracdamp-*

# --- 3 and 5. No output is an input, nor another output ------------------
echo "t,f" >rec.csv && printf '0,0\n5,1\n10,0\n' >>rec.csv
cp "$src/tests/cli/three-storey.model" m.model
ln -s m.model link.model
ln m.model hard.model
keep() { sha256sum m.model rec.csv p1.fdp p2.fdp; }
kept=$(keep)
same_file() { # DESC PATTERN COMMAND...
    d=$1 p=$2
    shift 2
    case_ "$d" 2 "$p" "$@"
    [ "$(keep)" = "$kept" ] || fail "$d: the inputs kept" "$(keep)"
}
# shellcheck disable=SC2086
same_file "--checkpoint X --out X: refused" "--checkpoint: 'out.x' is also the output of --out" \
    "$bin" ensemble $sdof --checkpoint out.x --out out.x
# shellcheck disable=SC2086
same_file "--checkpoint X --pdf X: refused" "is also the output of --pdf" \
    "$bin" ensemble $sdof --pdf out.x --checkpoint out.x
same_file "--model M --checkpoint M: refused, the model kept" "--checkpoint: 'm.model' is also the input of --model" \
    "$bin" ensemble --model m.model --samples 10 --t-end 1 --checkpoint m.model
same_file "merge --out P P Q: refused, the partial kept" "--out: 'p1.fdp' is also a partial to merge" \
    "$bin" merge --out p1.fdp p1.fdp p2.fdp
same_file "merge --pdf Q P Q: refused" "--pdf: 'p2.fdp' is also a partial to merge" \
    "$bin" merge --pdf p2.fdp p1.fdp p2.fdp
same_file "sample --model M --out M: refused" "--out: 'm.model' is also the input of --model" \
    "$bin" sample --model m.model --t-end 1 --out m.model
same_file "sample --model M --out a link to M: refused" "--out: 'link.model' is also the input" \
    "$bin" sample --model m.model --t-end 1 --out link.model
same_file "sample --model M --out a hard link to M: refused" "--out: 'hard.model' is also the input" \
    "$bin" sample --model m.model --t-end 1 --out hard.model
same_file "ensemble --model M --pdf M: refused" "--pdf: 'm.model' is also the input of --model" \
    "$bin" ensemble --model m.model --samples 10 --t-end 1 --pdf m.model
same_file "ensemble --model M --shard 1/1 --partial M: refused" "--partial: 'm.model' is also the input" \
    "$bin" ensemble --model m.model --samples 10 --t-end 1 --shard 1/1 --partial m.model
same_file "sample --forcing file:R --out R: refused" "--out: 'rec.csv' is also the input of --forcing" \
    "$bin" sample --forcing file:rec.csv --t-end 5 --out rec.csv
same_file "moments --model M --out M: refused" "--out: 'm.model' is also the input of --model" \
    "$bin" moments --model m.model --out m.model
same_file "moments --psd file:R --spectrum continuous --out R: refused" "--out: 'rec.csv' is also the input of --psd" \
    "$bin" moments --psd file:rec.csv --spectrum continuous --out rec.csv
same_file "ensemble --psd file:R --stats R: refused" "--stats: 'rec.csv' is also the input of --psd" \
    "$bin" ensemble --psd file:rec.csv --samples 10 --t-end 1 --stats rec.csv

# --- 10. A checkpoint is checked whole before any work -------------------
# A checkpoint saved at SIGTERM once the run is under way (its progress
# shows): the run's own layout, 3 chunks of 130 samples.
interrupted() { # CHECKPOINT RUN_OPTIONS...
    ck=$1
    shift
    rm -f progress.err # an earlier run's bar would pass for this one's
    "$bin" ensemble "$@" --threads 1 --checkpoint "$ck" --checkpoint-every 1e9 --progress \
        --out out.csv >/dev/null 2>progress.err &
    pid=$!
    i=0
    while [ $i -lt 200 ] && ! grep -q "%" progress.err 2>/dev/null; do sleep 0.05; i=$((i + 1)); done
    kill -TERM $pid 2>/dev/null
    wait $pid
    rm -f out.csv
}
# shellcheck disable=SC2086
interrupted ck.keep $sdof_long
if [ -f ck.keep ]; then
    $craft count ck.keep ck.crafted 1000
    cp ck.crafted ck.try
    # shellcheck disable=SC2086
    case_ "a checkpoint claiming 1000 chunks for a 3-block run: exit 2 at once" 2 \
        "--checkpoint: 'ck.try' holds 1000 chunks, this run has 3" \
        "$bin" ensemble $sdof --checkpoint ck.try --resume --out out.csv
    cmp -s ck.try ck.crafted && pass "the refused checkpoint is left as it was" ||
        fail "the refused checkpoint is left as it was"
else
    fail "a checkpoint was saved at SIGTERM"
fi
# A checkpoint with its first chunk done (saved after each chunk), then
# that chunk moved to another slot: refused at once, not after the others.
# shellcheck disable=SC2086
"$bin" ensemble $sdof_long --threads 1 --checkpoint ck.one --out out.csv >/dev/null 2>&1 &
pid=$!
i=0
while [ $i -lt 400 ] && [ ! -s ck.one ]; do sleep 0.05; i=$((i + 1)); done
kill -TERM $pid 2>/dev/null
wait $pid
rm -f out.csv
if [ -s ck.one ] && $craft slot ck.one ck.slot 2; then
    # shellcheck disable=SC2086
    case_ "a checkpoint whose chunk sits in another chunk's slot: exit 2 at once" 2 \
        "--checkpoint: 'ck.slot': its chunk 2 does not hold that chunk's samples" \
        "$bin" ensemble $sdof_long --checkpoint ck.slot --resume --out out.csv
else
    fail "a checkpoint was saved after the first chunk"
fi
cp "$src/tests/cli/three-storey.model" mc.model
mrun="--model mc.model --samples 200 --t-end 50 --dt 0.005 --every 10 --S0 0.05"
# shellcheck disable=SC2086
interrupted ck.m $mrun
echo "# changed" >>mc.model
# shellcheck disable=SC2086
case_ "a resume after the model file changed: exit 2 at once, naming --checkpoint" 2 \
    "--checkpoint: 'ck.m' is another run's" "$bin" ensemble $mrun --checkpoint ck.m --resume --out out.csv
mkdir -p nodir.d && rmdir nodir.d
# shellcheck disable=SC2086
case_ "--checkpoint in a missing directory: exit 2 before any work" 2 "--checkpoint" \
    "$bin" ensemble $sdof --checkpoint nodir.d/ck --out out.csv

# --- 11. One run per checkpoint ------------------------------------------
slow="--preset paper1 --grid compact --samples 2000 --t-end 40 --dt 0.01 --every 100 --threads 1"
# shellcheck disable=SC2086
"$bin" ensemble $slow --checkpoint ck.shared --resume --progress --out out.first 2>first.err &
pid=$!
i=0
while [ $i -lt 100 ] && ! grep -q "%" first.err 2>/dev/null; do sleep 0.1; i=$((i + 1)); done
# shellcheck disable=SC2086
"$bin" ensemble $slow --checkpoint ck.shared --resume --out out.second 2>err
rc=$?
kill -TERM $pid 2>/dev/null
wait $pid
if [ $rc -eq 2 ] && grep -q -- "--checkpoint: 'ck.shared' is in use by another fracdamp run" err &&
    [ ! -e out.second ]; then
    pass "a second run on a checkpoint in use: exit 2, nothing written"
else
    fail "a second run on a checkpoint in use: exit 2, nothing written" "exit $rc" "$(cat err)"
fi
# shellcheck disable=SC2086
"$bin" ensemble --preset paper1 --grid compact --samples 200 --t-end 40 --dt 0.01 --every 100 --checkpoint ck.shared2 --out out.third 2>err &&
    [ -z "$(ls -A | grep '^\.fracdamp-lock')" ] && pass "a finished run leaves no lock file" ||
    fail "a finished run leaves no lock file" "$(ls -A)"

# --- Minor: the shard's digits -------------------------------------------
# shellcheck disable=SC2086
case_ "--shard ' 1/1': exit 2 (digits only)" 2 "--shard" "$bin" ensemble $sdof --shard " 1/1" --partial out.p
# shellcheck disable=SC2086
case_ "--shard +1/+1: exit 2 (digits only)" 2 "--shard" "$bin" ensemble $sdof --shard "+1/+1" --partial out.p
# shellcheck disable=SC2086
case_ "--shard 1/1 with a trailing space: exit 2" 2 "--shard" "$bin" ensemble $sdof --shard "1/1 " --partial out.p

# --- Minor: a barrier given twice ----------------------------------------
# shellcheck disable=SC2086
case_ "--barrier 1 --barrier 1.0: exit 2 (one column name twice)" 2 "--barrier: '1.0' repeats '1'" \
    "$bin" ensemble $sdof --barrier 1 --barrier 1.0 --passage out.p
case_ "--barrier d2=0.1 --barrier d2=1e-1 on a model: exit 2" 2 "--barrier: 'd2=1e-1' repeats 'd2=0.1'" \
    "$bin" ensemble --model m.model --samples 10 --t-end 1 --barrier d2=0.1 --barrier d2=1e-1 --passage out.p
# shellcheck disable=SC2086
"$bin" ensemble $sdof --barrier 1 --barrier 1.5 --passage out.p >/dev/null 2>err && rm -f out.p &&
    pass "two barriers of one quantity at two levels are fine" || fail "two barriers of one quantity at two levels are fine" "$(cat err)"

# --- Minor: what only --peaks uses, a model file's byte-order mark -------
# shellcheck disable=SC2086
case_ "--levels without --peaks: exit 2 naming it" 2 "--levels: applies to --peaks only" \
    "$bin" ensemble $sdof --barrier 0.5 --passage out.p --levels 10
# shellcheck disable=SC2086
case_ "--peak-window without --peaks: exit 2 naming it" 2 "--peak-window: applies to --peaks only" \
    "$bin" ensemble $sdof --barrier 0.5 --passage out.p --peak-window run
{ printf '\357\273\277'; cat "$src/tests/cli/three-storey.model"; } >bom.model
"$bin" sample --model bom.model --t-end 1 --out bom.csv 2>err &&
    "$bin" sample --model "$src/tests/cli/three-storey.model" --t-end 1 --out nobom.csv &&
    cmp -s bom.csv nobom.csv && pass "a model file with a UTF-8 byte-order mark reads as without it" ||
    fail "a model file with a UTF-8 byte-order mark reads as without it" "$(cat err)"
{ head -n 2 "$src/tests/cli/three-storey.model"; printf '\302\240'; tail -n +3 "$src/tests/cli/three-storey.model"; } >nbsp.model
case_ "an invisible character before a declaration is shown as \\xNN" 2 "unknown declaration '\\\\xC2\\\\xA0" \
    "$bin" sample --model nbsp.model --t-end 1 --out out.csv

intact && pass "no victim was changed by any case" || fail "no victim was changed by any case" "$(victims_sum)"
echo "1..$n"
[ $failed -eq 0 ]
