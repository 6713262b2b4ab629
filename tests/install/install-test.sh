#!/bin/sh
# Install the built tree into a temporary root and build consumers the way
# users do: through `pkg-config fracdamp`, shared and --static, in C99, C11
# and C++11, with -Wall -Wextra -pedantic -Werror. Then run them.
# usage: install-test.sh BUILD_DIR SOURCE_DIR [SANITIZE]
# SANITIZE is the build's b_sanitize value: consumers of a sanitized library
# must link the sanitizer runtimes, which cannot be linked statically, so the
# --static consumers are built only when it is "none".
set -eu
build=$1 src=$2 sanitize=${3:-none}
CC=${CC:-cc}
CXX=${CXX:-c++}
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT

meson install -C "$build" --no-rebuild --quiet --destdir "$root" >/dev/null
pc=$(find "$root" -name fracdamp.pc | head -n 1)
[ -n "$pc" ] || { echo "fracdamp.pc was not installed"; exit 1; }
# Our .pc file from the temporary root, with its prefix moved there; the
# packages it requires privately (LAPACKE, BLAS) from the system's.
prefix=$(sed -n 's/^prefix=//p' "$pc")
export PKG_CONFIG_PATH="$(dirname "$pc")"
unset PKG_CONFIG_LIBDIR PKG_CONFIG_SYSROOT_DIR
pc_args="--define-variable=prefix=$root$prefix"
cflags=$(pkg-config $pc_args --cflags fracdamp)
libs=$(pkg-config $pc_args --libs fracdamp)
static_libs=$(pkg-config $pc_args --static --libs fracdamp)
libdir=$(pkg-config $pc_args --variable=libdir fracdamp)

# Installed layout: real file (named by the version pkg-config reports),
# soname link, development link.
version=$(pkg-config $pc_args --modversion fracdamp)
[ -f "$libdir/libfracdamp.so.$version" ] && [ -L "$libdir/libfracdamp.so.1" ] &&
    [ -L "$libdir/libfracdamp.so" ] && [ -f "$libdir/libfracdamp.a" ] ||
    { echo "unexpected library layout in $libdir:"; ls -l "$libdir"; exit 1; }
# The man pages, under share/man/man1 (where the build makes them).
if command -v python3 >/dev/null 2>&1; then
    for page in fracdamp fracdamp-sample fracdamp-ensemble fracdamp-merge fracdamp-moments fracdamp-bench; do
        [ -f "$root$prefix/share/man/man1/$page.1" ] ||
            { echo "man page $page.1 not installed under share/man/man1"; exit 1; }
    done
fi
incdir=$(dirname "$(find "$root" -path '*/fracdamp/fracdamp.h' | head -n 1)")
sh "$src/tests/abi/check-headers.sh" "$incdir"/*.h
sh "$src/tests/abi/check-symbols.sh" "$libdir/libfracdamp.so.1" "$src/lib/fracdamp.map"

strict="-Wall -Wextra -pedantic -Werror"
[ "$sanitize" = none ] || strict="$strict -fsanitize=$sanitize"
out="$root/bin"
mkdir -p "$out"
for std in c99 c11; do
    # shellcheck disable=SC2086
    $CC -std=$std $strict $cflags "$src/tests/headers/consumer.c" -o "$out/shared-$std" $libs
    [ "$sanitize" = none ] || continue
    # shellcheck disable=SC2086
    $CC -std=$std $strict -static $cflags "$src/tests/headers/consumer.c" -o "$out/static-$std" $static_libs
done
# shellcheck disable=SC2086
$CXX -std=c++11 $strict $cflags "$src/tests/headers/consumer.cpp" -o "$out/shared-cxx11" $libs
if [ "$sanitize" = none ]; then
    # shellcheck disable=SC2086
    $CXX -std=c++11 $strict -static $cflags "$src/tests/headers/consumer.cpp" -o "$out/static-cxx11" $static_libs
fi

for exe in "$out"/shared-*; do
    readelf -d "$exe" | grep -q 'NEEDED.*\[libfracdamp.so.1\]' ||
        { echo "$exe does not link libfracdamp.so.1"; exit 1; }
    LD_LIBRARY_PATH="$libdir" "$exe"
done
for exe in "$out"/static-*; do
    [ -e "$exe" ] || continue
    if readelf -d "$exe" 2>/dev/null | grep -q NEEDED; then
        echo "$exe is not statically linked"; exit 1
    fi
    "$exe"
done
# The installed program runs against the installed library.
prog=$(find "$root" -type f -name fracdamp -perm -u+x | head -n 1)
[ -n "$prog" ] || { echo "the fracdamp program was not installed"; exit 1; }
LD_LIBRARY_PATH="$libdir" "$prog" --version
LD_LIBRARY_PATH="$libdir" "$prog" sample --forcing harmonic --t-end 0.01 >/dev/null

if [ "$sanitize" = none ]; then
    echo "install test passed: shared and static consumers in C99, C11, C++11"
else
    echo "install test passed: shared consumers in C99, C11, C++11 (static skipped: -fsanitize=$sanitize)"
fi
