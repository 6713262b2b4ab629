#!/bin/sh
# The CMake package with a libdir that has no multiarch triplet (issue 26,
# finding 13: the test climbed four levels from the config file and failed
# with --libdir=lib, although the package works): a build of the library
# and program alone, configured with --libdir=lib, installed, then the
# CMake consumers of cmake-test.sh against it.
# usage: cmake-libdir-test.sh SOURCE_DIR CMAKE MESON
set -eu
src=$1 cmake=$2 meson=$3
build=$(mktemp -d)
trap 'rm -rf "$build"' EXIT
"$meson" setup "$build" "$src" --libdir=lib -Dtests=false -Dexamples=false -Dpython=disabled \
    -Dmpi=disabled -Dabi_check=disabled >"$build.log" 2>&1 && ninja -C "$build" >>"$build.log" 2>&1 ||
    { cat "$build.log"; rm -f "$build.log"; exit 1; }
rm -f "$build.log"
sh "$src/tests/install/cmake-test.sh" "$build" "$src" "$cmake"
