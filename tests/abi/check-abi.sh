#!/bin/sh
# Compare the built library's ABI with the committed baseline.
# Any difference fails: an incompatible one (abidiff bit 8) is a break, a
# compatible one (bit 4, e.g. an added function) means the baseline was not
# updated in the same commit. docs/abi.md says how to update it on purpose.
# usage: check-abi.sh LIBRARY.so BASELINE.abi HEADERS_DIR
set -u
lib=$1 baseline=$2 headers=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

abidw --no-corpus-path --headers-dir "$headers" --out-file "$tmp/current.abi" "$lib" || {
    echo "abidw failed on $lib"
    exit 1
}
abidiff --no-corpus-path --headers-dir2 "$headers" "$baseline" "$tmp/current.abi" >"$tmp/report"
rc=$?
cat "$tmp/report"
if [ $rc -eq 0 ]; then
    echo "ABI identical to $baseline"
    exit 0
fi
if [ $((rc & 3)) -ne 0 ]; then
    echo "abidiff could not compare (exit $rc)"
    exit 1
fi
# abidiff sets bit 8 only for some breaks (e.g. a removed symbol); a changed
# signature or type is reported as bit 4. Only pure additions are compatible.
changed=$(sed -n 's/.*changes summary: \([0-9]*\) Removed[^,]*, \([0-9]*\) Changed.*/\1 \2/p' "$tmp/report" |
    awk '{ n += $1 + $2 } END { print n + 0 }')
if [ $((rc & 8)) -ne 0 ] || [ "$changed" -gt 0 ]; then
    echo "INCOMPATIBLE ABI change against $baseline (abidiff exit $rc, $changed removed or changed)."
    echo "Restore compatibility, or bump the soname and update the baseline on purpose (docs/abi.md)."
else
    echo "Compatible ABI addition (abidiff exit $rc): update $baseline in the same commit (docs/abi.md)."
fi
exit 1
