#!/bin/sh
# What --out, --pdf and --stats do with every kind of name: devices and
# FIFOs written in place (never replaced), symbolic links written through,
# long names, modes, read-only files, one file named twice, a full file
# system, a directory as an output, and standard output that cannot be
# written. Root-only cases (mknod, a tmpfs mount) make their objects inside
# this test's own temporary directory and undo them; they are skipped, and
# say so, without root. One TAP line per case.
# usage: test-output.sh FRACDAMP_PROGRAM
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
tmp=$(mktemp -d)
cleanup() {
    for m in "$tmp/full" "$tmp/rofs"; do mountpoint -q "$m" 2>/dev/null && umount "$m"; done
    rm -rf "$tmp"
}
trap cleanup EXIT
n=0 failed=0
pass() { n=$((n + 1)); echo "ok $n - $1"; }
fail() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; shift; for l in "$@"; do echo "# $l"; done; }
skip() { n=$((n + 1)); echo "ok $n - $1 # SKIP $2"; }
check() { # DESC COMMAND...: pass if the command succeeds
    desc=$1
    shift
    if "$@"; then pass "$desc"; else fail "$desc" "$(cat "$tmp/err" 2>/dev/null)"; fi
}
no_temp() { ! ls -A "$@" 2>/dev/null | grep -q '^\.fracdamp-'; }
one_line() { [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "$1" "$tmp/err"; }
root=0
[ "$(id -u)" -eq 0 ] && root=1
short="--forcing harmonic --t-end 1 --every 50"
small="--samples 3 --t-end 4 --every 10 --M 50"
umask 022

# --- Devices and FIFOs: written in place, never replaced -------------------
if [ $root -eq 1 ] && mknod "$tmp/null" c 1 3 2>/dev/null; then
    "$bin" sample $short --out "$tmp/null" 2>"$tmp/err"
    rc=$?
    check "a character device (our own /dev/null node) stays a device, exit 0" \
        sh -c "[ $rc -eq 0 ] && [ -c '$tmp/null' ] && [ ! -s '$tmp/null' ]"
    "$bin" ensemble $small --out "$tmp/null" --pdf "$tmp/null2.csv" 2>"$tmp/err"
    check "ensemble --out a device: the device stays, the pdf file is written" \
        sh -c "[ $? -eq 0 ] && [ -c '$tmp/null' ] && [ -s '$tmp/null2.csv' ]"
else
    skip "a character device stays a device" "needs root for mknod"
    skip "ensemble --out a device" "needs root for mknod"
fi
mkfifo "$tmp/fifo"
cat "$tmp/fifo" >"$tmp/from-fifo" &
reader=$!
"$bin" sample $short --out "$tmp/fifo" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] || kill $reader 2>/dev/null # it never opened the FIFO: no end of file
wait $reader
"$bin" sample $short --out "$tmp/plain.csv"
check "a FIFO is written, not replaced" \
    sh -c "[ $rc -eq 0 ] && [ -p '$tmp/fifo' ] && cmp -s '$tmp/from-fifo' '$tmp/plain.csv'"

# --- Standard output ---------------------------------------------------------
"$bin" sample $short --out - >"$tmp/dash.csv"
check "--out - writes standard output" cmp -s "$tmp/dash.csv" "$tmp/plain.csv"
"$bin" sample $short >"$tmp/default.csv"
check "no --out writes standard output" cmp -s "$tmp/default.csv" "$tmp/plain.csv"
# Our own link to /proc/self/fd/1 first: only if it is safe is the system's
# /dev/stdout named (it used to be replaced by a file).
ln -s /proc/self/fd/1 "$tmp/stdout-link"
"$bin" sample $short --out "$tmp/stdout-link" | cat >"$tmp/via-link.csv"
if cmp -s "$tmp/via-link.csv" "$tmp/plain.csv" && [ -L "$tmp/stdout-link" ]; then
    pass "a link to /proc/self/fd/1 (a pipe) writes standard output"
    "$bin" sample $short --out /dev/stdout | cat >"$tmp/devstdout.csv"
    check "--out /dev/stdout into a pipe writes standard output" \
        sh -c "cmp -s '$tmp/devstdout.csv' '$tmp/plain.csv' && [ -L /dev/stdout ]"
    "$bin" sample $short --out /dev/stdout >"$tmp/redirected.csv"
    check "--out /dev/stdout redirected to a file writes that file" \
        sh -c "cmp -s '$tmp/redirected.csv' '$tmp/plain.csv' && [ -L /dev/stdout ] && [ -c /dev/null ]"
else
    fail "a link to /proc/self/fd/1 (a pipe) writes standard output"
    skip "--out /dev/stdout into a pipe" "the link case failed: /dev/stdout not risked"
    skip "--out /dev/stdout redirected" "the link case failed: /dev/stdout not risked"
fi

# --- Symbolic links: written through ----------------------------------------
mkdir "$tmp/real"
echo old >"$tmp/real/target.csv"
ln -s real/target.csv "$tmp/link.csv"
ln -s link.csv "$tmp/link2.csv"
"$bin" sample $short --out "$tmp/link2.csv" 2>"$tmp/err"
check "through a chain of two links the target is written and the links stay" \
    sh -c "[ -L '$tmp/link.csv' ] && [ -L '$tmp/link2.csv' ] && cmp -s '$tmp/real/target.csv' '$tmp/plain.csv'"
ln -s real/new.csv "$tmp/dangling.csv"
"$bin" sample $short --out "$tmp/dangling.csv" 2>"$tmp/err"
check "a dangling link: its target is created, the link stays" \
    sh -c "[ -L '$tmp/dangling.csv' ] && cmp -s '$tmp/real/new.csv' '$tmp/plain.csv'"
check "no temporary file is left beside links or targets" no_temp "$tmp" "$tmp/real"

# --- Names and modes ---------------------------------------------------------
long=$(awk 'BEGIN { while (n++ < 246) printf "a"; printf ".csv" }') # 250 characters
"$bin" sample $short --out "$tmp/$long" 2>"$tmp/err"
check "a 250-character file name works" cmp -s "$tmp/$long" "$tmp/plain.csv"
"$bin" sample $short --out "$tmp/mode.csv"
check "a new file is 0644 under umask 022" sh -c "[ \"\$(stat -c %a '$tmp/mode.csv')\" = 644 ]"
chmod 640 "$tmp/mode.csv"
"$bin" sample $short --out "$tmp/mode.csv"
check "a replaced 0640 file stays 0640" sh -c "[ \"\$(stat -c %a '$tmp/mode.csv')\" = 640 ]"
chmod 644 "$tmp/mode.csv"
"$bin" sample $short --out "$tmp/mode.csv"
check "a replaced 0644 file stays 0644" sh -c "[ \"\$(stat -c %a '$tmp/mode.csv')\" = 644 ]"
chmod 4755 "$tmp/mode.csv"
"$bin" sample $short --out "$tmp/mode.csv"
check "a replaced set-uid 4755 file becomes 0755 (data is not a program)" \
    sh -c "[ \"\$(stat -c %a '$tmp/mode.csv')\" = 755 ]"
if [ $root -eq 1 ] && chown nobody "$tmp/mode.csv" 2>/dev/null; then
    "$bin" sample $short --out "$tmp/mode.csv"
    check "root replacing another user's file keeps its owner" \
        sh -c "[ \"\$(stat -c %U '$tmp/mode.csv')\" = nobody ]"
else
    skip "root replacing another user's file keeps its owner" "needs root and user nobody"
fi
echo keep >"$tmp/ro.csv"
chmod 444 "$tmp/ro.csv"
"$bin" sample $short --out "$tmp/ro.csv" 2>"$tmp/err"
rc=$?
check "a 0444 file is not replaced: exit 2 naming --out, file unchanged" \
    sh -c "[ $rc -eq 2 ] && [ \"\$(cat '$tmp/ro.csv')\" = keep ] && grep -q -- '--out' '$tmp/err' && [ \$(wc -l <'$tmp/err') -eq 1 ]"

# --- One run, several outputs ------------------------------------------------
same() { # DESC ARGS...: exit 2 naming the second option, nothing written
    desc=$1
    shift
    rm -f "$tmp/s.csv"
    "$bin" ensemble $small "$@" >"$tmp/stdout" 2>"$tmp/err"
    rc=$?
    if [ $rc -eq 2 ] && one_line "also the output of" && [ ! -e "$tmp/s.csv" ] && [ ! -s "$tmp/stdout" ] &&
        no_temp "$tmp"; then
        pass "$desc"
    else
        fail "$desc" "exit $rc" "$(cat "$tmp/err")"
    fi
}
same "--out and --pdf naming one file: exit 2" --out "$tmp/s.csv" --pdf "$tmp/s.csv"
same "--out and --stats naming one file by two spellings: exit 2" --out "$tmp/s.csv" --stats "$tmp/./s.csv"
touch "$tmp/s-existing.csv"
ln -s s-existing.csv "$tmp/s-link.csv"
same "--pdf naming --out's file through a link: exit 2" --out "$tmp/s-existing.csv" --pdf "$tmp/s-link.csv"
same "--out - and --pdf /dev/stdout: exit 2" --out - --pdf /dev/stdout

mkdir "$tmp/dir"
echo keep >"$tmp/m.csv"
"$bin" ensemble $small --out "$tmp/m.csv" --pdf "$tmp/dir" 2>"$tmp/err"
rc=$?
check "a directory as --pdf: exit 2 at once naming --pdf, --out's old file unchanged" \
    sh -c "[ $rc -eq 2 ] && [ \"\$(cat '$tmp/m.csv')\" = keep ] && grep -q -- '--pdf' '$tmp/err' && [ \$(wc -l <'$tmp/err') -eq 1 ]"
"$bin" ensemble $small --out "$tmp/m.csv" --pdf "$tmp/none/p.csv" 2>"$tmp/err"
rc=$?
check "a missing directory for --pdf: exit 2 naming --pdf" \
    sh -c "[ $rc -eq 2 ] && [ \"\$(cat '$tmp/m.csv')\" = keep ] && grep -q -- '--pdf' '$tmp/err'"
mkdir "$tmp/rofs"
if [ $root -eq 1 ] && mount -t tmpfs -o size=64k,ro tmpfs "$tmp/rofs" 2>/dev/null; then
    "$bin" ensemble $small --out "$tmp/m.csv" --pdf "$tmp/rofs/p.csv" 2>"$tmp/err"
    rc=$?
    umount "$tmp/rofs"
    check "a read-only file system for --pdf: exit 2 at once naming --pdf" \
        sh -c "[ $rc -eq 2 ] && [ \"\$(cat '$tmp/m.csv')\" = keep ] && grep -q -- '--pdf.*Read-only' '$tmp/err'"
else
    skip "a read-only file system for --pdf" "needs root to mount a tmpfs"
fi
if [ $root -eq 0 ]; then
    chmod 555 "$tmp/dir"
    "$bin" ensemble $small --out "$tmp/m.csv" --pdf "$tmp/dir/p.csv" 2>"$tmp/err"
    rc=$?
    chmod 755 "$tmp/dir"
    check "a read-only directory for --pdf: exit 2 naming --pdf" \
        sh -c "[ $rc -eq 2 ] && [ \"\$(cat '$tmp/m.csv')\" = keep ] && grep -q -- '--pdf' '$tmp/err'"
else
    skip "a read-only directory for --pdf" "root writes into any directory"
fi
# A user who may write the directory but not the file: rename() would let
# them replace it; the writer refuses, as a shell's > would.
if [ $root -eq 1 ] && command -v setpriv >/dev/null && chmod 755 "$tmp" &&
    setpriv --reuid=nobody --regid=nogroup --clear-groups "$bin" --version >/dev/null 2>&1; then
    mkdir "$tmp/open"
    chmod 777 "$tmp/open"
    echo keep >"$tmp/open/k.csv"
    chmod 644 "$tmp/open/k.csv"
    setpriv --reuid=nobody --regid=nogroup --clear-groups "$bin" sample $short --out "$tmp/open/k.csv" \
        2>"$tmp/err"
    rc=$?
    check "a plain user cannot replace a file they may not write: exit 2, file unchanged" \
        sh -c "[ $rc -eq 2 ] && [ \"\$(cat '$tmp/open/k.csv')\" = keep ] && grep -q 'not writable' '$tmp/err'"
    chmod 700 "$tmp"
else
    skip "a plain user cannot replace a file they may not write" "needs root, setpriv and user nobody"
fi
check "no temporary file left by the refused runs" no_temp "$tmp" "$tmp/dir"

# --- A full file system: all or nothing -------------------------------------
mkdir "$tmp/full"
if [ $root -eq 1 ] && mount -t tmpfs -o size=64k,mode=755 tmpfs "$tmp/full" 2>/dev/null; then
    head -c 1048576 /dev/zero >"$tmp/full/filler" 2>/dev/null # fills it
    for where in stats out pdf; do
        echo keep-m >"$tmp/m.csv"
        echo keep-p >"$tmp/p.csv"
        rm -f "$tmp/s.csv"
        case $where in
        stats) args="--out $tmp/m.csv --pdf $tmp/p.csv --stats $tmp/full/s.csv" ;;
        out) args="--out $tmp/full/m.csv --pdf $tmp/p.csv --stats $tmp/s.csv" ;;
        pdf) args="--out $tmp/m.csv --pdf $tmp/full/p.csv --stats $tmp/s.csv" ;;
        esac
        # shellcheck disable=SC2086
        "$bin" ensemble $small $args 2>"$tmp/err"
        rc=$?
        if [ $rc -eq 1 ] && [ "$(cat "$tmp/m.csv")" = keep-m ] && [ "$(cat "$tmp/p.csv")" = keep-p ] &&
            [ ! -e "$tmp/s.csv" ] && [ ! -e "$tmp/full/s.csv" ] && [ ! -e "$tmp/full/m.csv" ] &&
            [ ! -e "$tmp/full/p.csv" ] && no_temp "$tmp" "$tmp/full" && one_line "--$where"; then
            pass "full file system under --$where: exit 1 naming it, no output left, earlier files unchanged"
        else
            fail "full file system under --$where: exit 1, nothing left" "exit $rc" "$(cat "$tmp/err")"
        fi
    done
    "$bin" sample --t-end 50 --out "$tmp/full/new.csv" 2>"$tmp/err"
    rc=$?
    check "sample onto a full file system: exit 1 naming --out, nothing left" \
        sh -c "[ $rc -eq 1 ] && [ ! -e '$tmp/full/new.csv' ] && grep -q -- '--out' '$tmp/err'"
    check "no temporary file on the full file system" no_temp "$tmp/full"
    umount "$tmp/full"
else
    for k in 1 2 3 4 5; do skip "full file system case $k" "needs root to mount a tmpfs"; done
fi

# --- Standard output that cannot be written ----------------------------------
if [ $root -eq 1 ] && mknod "$tmp/full-dev" c 1 7 2>/dev/null; then
    for cmdline in "--help" "--version" "sample --help" "sample $short" "bench --reps 1 --t-end 1 --no-gl --samples 1"; do
        # shellcheck disable=SC2086
        "$bin" $cmdline >"$tmp/full-dev" 2>"$tmp/err"
        rc=$?
        if [ $rc -eq 1 ] && one_line "standard output"; then
            pass "fracdamp $cmdline onto a full device: exit 1 with one line"
        else
            fail "fracdamp $cmdline onto a full device: exit 1 with one line" "exit $rc" "$(cat "$tmp/err")"
        fi
    done
else
    for k in 1 2 3 4 5; do skip "standard output onto a full device, case $k" "needs root for mknod"; done
fi

# --- The rest of the hostile pass -------------------------------------------
mkdir "$tmp/cwd"
(cd "$tmp/cwd" && "$bin" sample --out --help >"$tmp/stdout" 2>"$tmp/err")
rc=$?
check "sample --out --help: a missing value (exit 2 naming --out), not help" \
    sh -c "[ $rc -eq 2 ] && [ ! -s '$tmp/stdout' ] && grep -q -- '--out' '$tmp/err' && [ ! -e '$tmp/cwd/--help' ]"
(cd "$tmp/cwd" && "$bin" sample --out=--help $short 2>"$tmp/err")
rc=$?
check "--out=--help names a file explicitly" sh -c "[ $rc -eq 0 ] && [ -s '$tmp/cwd/--help' ]"
FRACDAMP_KERNEL=bogus "$bin" sample $short --out "$tmp/kernel.csv" 2>"$tmp/err"
rc=$?
check "FRACDAMP_KERNEL=bogus: one warning line, the default kernel's result" \
    sh -c "[ $rc -eq 0 ] && grep -q 'warning: FRACDAMP_KERNEL' '$tmp/err' && [ \$(wc -l <'$tmp/err') -eq 1 ] && cmp -s '$tmp/kernel.csv' '$tmp/plain.csv'"
"$bin" sample $short --out "$tmp/nl.csv" --dt "$(printf '0.01\nx')" 2>"$tmp/err"
check "a newline inside a value still gives one message line" sh -c "[ \$(wc -l <'$tmp/err') -eq 1 ]"

echo "1..$n"
[ $failed -eq 0 ]
