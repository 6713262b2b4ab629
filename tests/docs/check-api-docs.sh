#!/bin/sh
# The API reference has no gaps: doxygen, with every "undocumented" warning
# made an error (docs/Doxyfile.in), must run over include/fracdamp without a
# single warning. Then the check proves it can fail: the same run over a copy
# of the headers with one "@return" taken out must report it.
# usage: check-api-docs.sh SOURCE_ROOT DOXYGEN
set -u
src=$1
doxygen=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM

# HTML, not XML alone: doxygen 1.9.4 with only GENERATE_XML reports "parameters
# (return type) of member ... are not documented" for fully documented
# functions; the HTML run, which `ninja docs` makes, checks correctly.
run_doxygen() { # SRCDIR LOG
    sed -e "s|@SRCDIR@|$1|g" -e "s|@OUTDIR@|$tmp/out|g" -e "s|@VERSION@|test|g" \
        -e "s|@HTML@|YES|g" -e "s|@XML@|NO|g" "$src/docs/Doxyfile.in" > "$tmp/Doxyfile"
    "$doxygen" "$tmp/Doxyfile" > "$2" 2>&1
}

if ! run_doxygen "$src" "$tmp/log" || [ -s "$tmp/log" ]; then
    echo "FAIL: doxygen reports gaps in the public headers:"
    sed "s|$src/||" "$tmp/log"
    exit 1
fi

mkdir -p "$tmp/copy/docs"
cp -R "$src/include" "$tmp/copy/include"
cp "$src/docs/Doxyfile.in" "$src/docs/api-mainpage.md" "$tmp/copy/docs/"
# fd_rk4_dim documents its return in one "@return" line: with that line
# turned into plain text it documents no return value.
sed -i 's|^ \* @return FD_OK and the system size in `\*dim`; FD_ENULL (stepper or dim)\.$| * The system size: FD_OK; FD_ENULL.|' \
    "$tmp/copy/include/fracdamp/rk4.h"
if cmp -s "$src/include/fracdamp/rk4.h" "$tmp/copy/include/fracdamp/rk4.h"; then
    echo "FAIL: the mutation found nothing to change in rk4.h (update this test)"
    exit 1
fi
if run_doxygen "$tmp/copy" "$tmp/log" && ! grep -q "fd_rk4_dim" "$tmp/log"; then
    echo "FAIL: a removed @return (fd_rk4_dim) went unreported"
    exit 1
fi
echo "ok: no gaps; a removed @return is reported"
