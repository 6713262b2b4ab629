#!/bin/sh
# No public header may define a struct or union layout: every type is an
# opaque handle, so its size can change without an ABI break.
# usage: check-headers.sh HEADER...
set -eu
bad=$(grep -nE '(struct|union)[[:space:]]+[A-Za-z_0-9]*[[:space:]]*\{' "$@" || true)
if [ -n "$bad" ]; then
    echo "struct/union layout in a public header:"
    echo "$bad"
    exit 1
fi
echo "no struct or union layout in $# public headers"
