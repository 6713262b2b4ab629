#!/bin/sh
# The fracdamp program under valgrind memcheck, on success and on each kind
# of refusal (bad value, bad spec, bad file, bad output, a constructor's
# domain, signals aside): no invalid access, no definite or indirect leak.
# One TAP line per run.
# usage: test-valgrind.sh FRACDAMP_PROGRAM VALGRIND
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") valgrind=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0 failed=0
printf 't,f\n0,1\n2,-1\n' >"$tmp/rec.csv"
printf 'w,S\n0,1\n0.9,1e308\n30,1\n' >"$tmp/huge.csv"
mkdir "$tmp/dir"
printf 'dof a mass=1\ndof b mass=0.5\nspring a ground k=4\nspring b a k=2 e3=1\nspringpot a ground c=0.3 alpha=0.5\nspringpot b a c=0.2 alpha=0.3\nbase\nobserve d b a\n' >"$tmp/frame.model"
printf 'dof a mass=1\nspring a a k=1\nbase\n' >"$tmp/bad.model"
while IFS='|' read -r expect args; do
    n=$((n + 1))
    # shellcheck disable=SC2086
    (cd "$tmp" && "$valgrind" -q --error-exitcode=99 --leak-check=full \
        --errors-for-leak-kinds=definite,indirect "$bin" $args >/dev/null 2>"$tmp/err")
    rc=$?
    if [ $rc -eq "$expect" ]; then
        echo "ok $n - fracdamp $args: exit $expect, memcheck clean"
    else
        failed=$((failed + 1))
        echo "not ok $n - fracdamp $args: exit $rc, expected $expect"
        sed 's/^/# /' "$tmp/err" | head -20
    fi
done <<'RUNS'
0|sample --t-end 0.2 --out a.csv
0|sample --t-end 0.2 --grid compact --psd iso8608:C,20 --envelope shinozuka-sato:0.1,0.5 --out b.csv
0|sample --t-end 1 --forcing file:rec.csv --base --scale 9.81 --out c.csv
0|ensemble --samples 3 --threads 2 --t-end 1 --M 20 --out m.csv --pdf p.csv --stats s.csv
0|--help
2|sample --t-end 0.2 --alpha 0x1
2|sample --t-end 0.2 --psd kanai-tajimi:1,0
2|sample --t-end 1 --psd file:huge.csv
2|sample --t-end 1 --forcing file:dir
2|ensemble --samples 2 --t-end 1 --out x.csv --pdf ./x.csv
2|ensemble --samples 2 --t-end 1 --out y.csv --pdf dir
2|sample --out --help
3|sample --forcing harmonic --eps -1 --amp 5 --omega 0.5 --t-end 100 --out d.csv
0|sample --model frame.model --t-end 0.5 --grid compact --out e.csv
0|ensemble --model frame.model --samples 3 --threads 2 --t-end 1 --M 20 --method gl --out f.csv --pdf g.csv --stats h.csv
2|sample --model bad.model --t-end 1
RUNS
echo "1..$n"
[ $failed -eq 0 ]
