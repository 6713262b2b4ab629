#!/bin/sh
# Run an example and compare its output with the committed golden file, as
# GSL does for its documentation examples: a tutorial whose numbers drift is
# a bug in the tutorial or in the library.
# usage: check-golden.sh PROGRAM GOLDEN
set -eu
out=$(mktemp)
trap 'rm -f "$out"' EXIT
"$1" >"$out"
if ! diff -u "$2" "$out"; then
    echo "output of $1 differs from $2 (- golden, + now)"
    exit 1
fi
echo "output of $(basename "$1") matches $(basename "$2")"
