#!/bin/sh
# The man pages match the programs: every command of `fracdamp --help` has a
# page, each page renders with `man -l` without a warning, and every option
# that `fracdamp COMMAND --help` lists is on the command's page. Then the
# check proves it can fail, on a copy of a page with one option taken out.
# usage: test-man.sh FRACDAMP MAN_DIR
set -u
fracdamp=$1
dir=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
n=0
failed=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
not_ok() { n=$((n + 1)); failed=1; echo "not ok $n - $1"; }

# Options of a --help text, one per line ("--t-end"), and whether each is
# on a page (in roff, dashes are written \-).
options_of() { grep -o -- '--[A-Za-z0-9][A-Za-z0-9-]*' | sort -u; }
missing_from() { # PAGE < options: those not on PAGE (one grep for all)
    sed 's/-/\\-/g' > "$tmp/wanted"
    # Fonts (\fB..\fR) off, so that -w sees where a name ends.
    sed 's/\\f[BIRP]/ /g' "$1" | grep -owF -f "$tmp/wanted" | sort -u > "$tmp/found"
    sort -u "$tmp/wanted" | comm -23 - "$tmp/found" | sed 's/\\-/-/g'
}

check_page() { # NAME PAGE HELP_TEXT_FILE
    if [ ! -f "$2" ]; then
        not_ok "$1: no page $2"
        return
    fi
    MANWIDTH=100 man --warnings -l "$2" > "$tmp/render" 2> "$tmp/warn"
    if [ $? -ne 0 ] || [ -s "$tmp/warn" ] || [ ! -s "$tmp/render" ]; then
        not_ok "$1: man -l renders with warnings"
        sed 's/^/# /' "$tmp/warn"
    else
        ok "$1: man -l renders without warnings"
    fi
    options_of < "$3" | missing_from "$2" > "$tmp/missing"
    if [ -s "$tmp/missing" ]; then
        not_ok "$1: options of --help missing from the page: $(tr '\n' ' ' < "$tmp/missing")"
    else
        ok "$1: each of its $(options_of < "$3" | wc -l) options is on the page"
    fi
}

"$fracdamp" --help > "$tmp/help-top"
check_page fracdamp "$dir/fracdamp.1" "$tmp/help-top"
commands=$(sed -n '/^Commands:/,/^[^ ]/s/^  \([a-z][a-z0-9-]*\) .*/\1/p' "$tmp/help-top")
[ -n "$commands" ] && ok "fracdamp --help lists commands: $(echo $commands)" || not_ok "no commands found"
for cmd in $commands; do
    "$fracdamp" "$cmd" --help > "$tmp/help-$cmd"
    check_page "fracdamp-$cmd" "$dir/fracdamp-$cmd.1" "$tmp/help-$cmd"
done

# The check itself: drop --threads from a copy of the ensemble page.
grep -v -- '\\-\\-threads' "$dir/fracdamp-ensemble.1" > "$tmp/cut.1"
options_of < "$tmp/help-ensemble" | missing_from "$tmp/cut.1" > "$tmp/missing"
if grep -qx -- '--threads' "$tmp/missing"; then
    ok "an option removed from a page is reported"
else
    not_ok "an option removed from a page went unreported"
fi
echo "1..$n"
exit $failed
