#!/bin/sh
# The paper-reproduction pipeline on a tiny case (4 + 2 samples, 20 s), so
# that it cannot rot: every figure is a real PNG, the report has its tables.
# usage: test-reproduce.sh FRACDAMP_PROGRAM SOURCE_DIR
set -u
bin=$1 src=$2
command -v gnuplot >/dev/null 2>&1 || { echo "gnuplot is not installed: skipped"; exit 77; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
if ! bash "$src/examples/paper/reproduce.sh" --samples 4 --gl-samples 2 --threads 2 --t-end 20 \
    --fracdamp "$bin" --out "$out" 2>"$out/log"; then
    cat "$out/log"
    echo "reproduce.sh failed"
    exit 1
fi
status=0
n=0
for f in "$out"/fig*.png; do
    n=$((n + 1))
    magic=$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')
    size=$(wc -c <"$f")
    if [ "$magic" != "89504e470d0a1a0a" ] || [ "$size" -lt 5000 ]; then
        echo "$f is not a valid, non-trivial PNG (magic $magic, $size bytes)"
        status=1
    fi
done
[ $n -ge 12 ] || { echo "only $n figures"; status=1; }
for section in "## Cost" "## Stationary second moments" "## Control: e0 = 0" "| 2 | GL-Newmark | 2 |" \
    "| 2 | Maxwell, compact bank | 4 |"; do
    grep -qF -- "$section" "$out/report.md" || { echo "report.md lacks '$section'"; status=1; }
done
# Every table cell is filled: no empty "||" and no "nan".
if grep -E '\|\s*\||nan|inf' "$out/report.md" | grep -v '^|---'; then
    echo "report.md has empty or non-finite cells"
    status=1
fi
# The default: GL on every sample (the Maxwell subset files are copies).
if ! bash "$src/examples/paper/reproduce.sh" --samples 2 --threads 2 --t-end 10 \
    --fracdamp "$bin" --out "$out/all" 2>"$out/log-all" ||
    ! grep -qF "| 2 | GL-Newmark | 2 |" "$out/all/report.md"; then
    cat "$out/log-all"
    echo "reproduce.sh with GL on every sample failed"
    status=1
fi
# Bad input: exit 2, one line naming the option.
bash "$src/examples/paper/reproduce.sh" --samples 0 --fracdamp "$bin" --out "$out/x" 2>"$out/err"
rc=$?
if [ $rc -ne 2 ] || ! grep -q -- '--samples' "$out/err"; then
    echo "--samples 0 gave exit $rc: $(cat "$out/err")"
    status=1
fi
# The main job as root once replaced /dev/null with a regular file (a rename
# onto --out /dev/null): after the runs above it must still be the device.
if [ ! -c /dev/null ]; then
    echo "/dev/null is no longer a character device after the pipeline"
    status=1
fi
[ $status -eq 0 ] && echo "pipeline ok: $n figures, report with all tables, /dev/null intact"
exit $status
