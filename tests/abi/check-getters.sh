#!/bin/sh
# Getters are named fd_<handle>_<noun>, never fd_<handle>_get_<noun>: the
# public headers may declare no *_get_* function but the one 1.0 name older
# than the rule (fd_frac_get_backend, kept because fd_frac_backend is its
# type's name and released names never change).
# usage: check-getters.sh HEADER...
set -u
allowed="fd_frac_get_backend"
found=$(sed -n 's/.*FD_API[^(]*[ *]\(fd_[a-z0-9_]*_get_[a-z0-9_]*\)(.*/\1/p' "$@" | sort -u)
bad=$(printf '%s\n' "$found" | grep -vx "$allowed" | grep .)
if [ -n "$bad" ]; then
    echo "getters named fd_<handle>_get_<noun> (name them fd_<handle>_<noun>):"
    printf '  %s\n' $bad
    exit 1
fi
printf '%s\n' "$found" | grep -qx "$allowed" ||
    { echo "the check found no $allowed: its pattern no longer matches the headers"; exit 1; }
echo "ok: no *_get_* getter but $allowed"
