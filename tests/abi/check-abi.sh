#!/bin/sh
# Compare the built library's ABI with the committed baselines.
#  1. The current baseline (BASELINE.abi): any difference fails. An
#     incompatible one (abidiff bit 8) is a break; a compatible one (bit 4,
#     e.g. an added function) means the baseline was not updated in the same
#     commit. docs/abi.md says how to update it on purpose.
#  2. Every released baseline (RELEASED.abi ..., e.g. 1.0): the library may
#     only have added to it - nothing removed or changed - and no symbol
#     added since may carry that release's version node.
# usage: check-abi.sh LIBRARY.so BASELINE.abi HEADERS_DIR [RELEASED.abi NODE]...
set -u
lib=$1 baseline=$2 headers=$3
shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

abidw --no-corpus-path --headers-dir "$headers" --out-file "$tmp/current.abi" "$lib" || {
    echo "abidw failed on $lib"
    exit 1
}

# Removed or changed functions and variables in an abidiff report.
removed_or_changed() {
    sed -n 's/.*changes summary: \([0-9]*\) Removed[^,]*, \([0-9]*\) Changed.*/\1 \2/p' "$1" |
        awk '{ n += $1 + $2 } END { print n + 0 }'
}

status=0
abidiff --no-corpus-path --headers-dir2 "$headers" "$baseline" "$tmp/current.abi" >"$tmp/report"
rc=$?
cat "$tmp/report"
if [ $rc -eq 0 ]; then
    echo "ABI identical to $baseline"
elif [ $((rc & 3)) -ne 0 ]; then
    echo "abidiff could not compare (exit $rc)"
    status=1
elif [ $((rc & 8)) -ne 0 ] || [ "$(removed_or_changed "$tmp/report")" -gt 0 ]; then
    echo "INCOMPATIBLE ABI change against $baseline (abidiff exit $rc)."
    echo "Restore compatibility, or bump the soname and update the baseline on purpose (docs/abi.md)."
    status=1
else
    echo "Compatible ABI addition (abidiff exit $rc): update $baseline in the same commit (docs/abi.md)."
    status=1
fi

while [ $# -ge 2 ]; do
    released=$1 node=$2
    shift 2
    abidiff --no-corpus-path --headers-dir2 "$headers" "$released" "$tmp/current.abi" >"$tmp/released"
    rc=$?
    added=$(grep -c '\[A\]' "$tmp/released")
    if [ $((rc & 3)) -ne 0 ]; then
        echo "abidiff could not compare with $released (exit $rc)"
        status=1
    elif [ $((rc & 8)) -ne 0 ] || [ "$(removed_or_changed "$tmp/released")" -gt 0 ]; then
        cat "$tmp/released"
        echo "INCOMPATIBLE with the released $node ABI ($released)."
        status=1
    elif grep "\[A\] " "$tmp/released" | grep -q "@@$node}"; then
        grep "\[A\] " "$tmp/released" | grep "@@$node}"
        echo "symbols added after $node was released carry its version node"
        status=1
    else
        echo "against the released $node ABI: additions only ($added functions, none in $node)"
    fi
done
exit $status
