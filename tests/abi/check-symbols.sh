#!/bin/sh
# The shared library must export exactly the symbols listed in the version
# script, every one under a FRACDAMP_* node and named fd_*.
# usage: check-symbols.sh LIBRARY.so MAPFILE
set -eu
lib=$1 map=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Defined dynamic symbols with their version, e.g. fd_frac_free@@FRACDAMP_1.0
readelf --dyn-syms --wide "$lib" |
    awk '$7 != "UND" && ($5 == "GLOBAL" || $5 == "WEAK") && $8 != "" { print $8 }' |
    grep -v '^FRACDAMP_[0-9.]*$' | sort >"$tmp/exported"
sed 's/@.*//' "$tmp/exported" | sort >"$tmp/names"
# Names listed in the map file: lines "    name;" inside the nodes.
sed -n 's/^[[:space:]]*\([A-Za-z_][A-Za-z0-9_]*\);.*/\1/p' "$map" | sort >"$tmp/listed"

status=0
if ! diff -u "$tmp/listed" "$tmp/names" >"$tmp/diff"; then
    echo "exported symbols differ from $map (- listed only, + exported only):"
    cat "$tmp/diff"
    status=1
fi
if grep -v '^fd_' "$tmp/names"; then
    echo "the symbols above do not start with fd_"
    status=1
fi
if grep -v '@@\{0,1\}FRACDAMP_[0-9][0-9.]*$' "$tmp/exported"; then
    echo "the symbols above carry no FRACDAMP_* version"
    status=1
fi
soname=$(readelf -d "$lib" | sed -n 's/.*Library soname: \[\(.*\)\]/\1/p')
if [ "$soname" != "libfracdamp.so.1" ]; then
    echo "soname is '$soname', expected libfracdamp.so.1"
    status=1
fi
[ $status -eq 0 ] && echo "$(wc -l <"$tmp/names") symbols, all fd_* under FRACDAMP_*, soname $soname"
exit $status
