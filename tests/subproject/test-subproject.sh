#!/bin/sh
# libfracdamp as a meson subproject (README, "Using it"):
# a parent project that wraps it builds and runs a program against it
# through dependency('fracdamp'), and by default none of our tests and
# examples, nor CMocka, enter its build.
# usage: test-subproject.sh SOURCE_ROOT MESON
set -eu
src=$1 meson=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/parent/subprojects"
ln -s "$src" "$tmp/parent/subprojects/libfracdamp"
cat >"$tmp/parent/meson.build" <<'MB'
project('parent', 'c', default_options: ['c_std=c11'])
fracdamp = dependency('fracdamp', fallback: ['libfracdamp', 'fracdamp_dep'])
executable('parent_app', 'app.c', dependencies: fracdamp)
MB
cat >"$tmp/parent/app.c" <<'C'
#include <fracdamp/fracdamp.h>
#include <stdio.h>
int main(void)
{
    fd_frac *op = NULL;
    double x[4] = {0.0, 1.0, 2.0, 3.0}, d[4];
    if (fd_frac_create_gl(&op, 0.5, NULL) != FD_OK || fd_frac_apply(op, 0.1, 4, x, d) != FD_OK)
        return 1;
    fd_frac_free(&op);
    printf("D^0.5 x at t = 0.3: %.6f\n", d[3]);
    return 0;
}
C
cd "$tmp/parent"
"$meson" setup build >setup.log 2>&1 || { cat setup.log; exit 1; }
ninja -C build parent_app >build.log 2>&1 || { cat build.log; exit 1; }
./build/parent_app
targets=$("$meson" introspect --targets build)
case $targets in
*test_*|*example_*|*'"consumer'*) echo "our tests or examples were built into the parent"; exit 1 ;;
esac
tests=$("$meson" test -C build --list 2>&1 || true)
printf '%s\n' "$tests" | grep -q 'No tests defined' ||
    { echo "tests registered in the parent: $tests"; exit 1; }
if "$meson" introspect --dependencies build | grep -q '"cmocka"'; then
    echo "CMocka is a dependency of the parent"
    exit 1
fi
echo "as a subproject: the parent builds and runs against fracdamp; no tests, examples or CMocka"
