#!/bin/sh
# Every docs/NAME.md that a header, a source file or a document names
# exists (a stale reference fails here, not in a reader's hands).
# usage: docs-links.sh SOURCE_ROOT
set -u
cd "$1" || exit 1
missing=0
for ref in $(grep -rhoE 'docs/[A-Za-z0-9_-]+\.md' include lib examples docs README.md | sort -u); do
    if [ ! -f "$ref" ]; then
        echo "missing $ref, named in: $(grep -rlF "$ref" include lib examples docs README.md | tr '\n' ' ')"
        missing=1
    fi
done
[ $missing -eq 0 ] && echo "every docs/*.md named in include, lib, examples, docs and README exists"
exit $missing
