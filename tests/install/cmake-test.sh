#!/bin/sh
# Install the built tree into a temporary root and build a CMake project
# against it (tests/install/cmake-consumer): find_package(fracdamp 1.1
# REQUIRED) and fracdamp::fracdamp, shared and static, a C and a C++
# program each, then run them. Also: a request for version 2 is refused.
# usage: cmake-test.sh BUILD_DIR SOURCE_DIR CMAKE
set -eu
build=$1 src=$2 cmake=$3
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
meson install -C "$build" --no-rebuild --quiet --destdir "$root" >/dev/null
# The prefix and libdir the build installs to, moved into the temporary root:
# from the build's options, not from the depth of the config file, which
# depends on the libdir (lib/<triplet>, lib64, lib).
options=$(meson introspect --buildoptions "$build" | python3 -c '
import json, sys
opts = {o["name"]: o["value"] for o in json.load(sys.stdin)}
print(opts["prefix"])
print(opts["libdir"])')
prefix=$root$(echo "$options" | sed -n 1p)
libdir=$(echo "$options" | sed -n 2p)
case $libdir in
/*) libdir=$root$libdir ;; # meson keeps a libdir outside the prefix absolute
*) libdir=$prefix/$libdir ;;
esac
config=$libdir/cmake/fracdamp/fracdampConfig.cmake
[ -f "$config" ] && [ -f "$(dirname "$config")/fracdampConfigVersion.cmake" ] ||
    { echo "fracdampConfig.cmake / fracdampConfigVersion.cmake not installed in $libdir/cmake/fracdamp"; exit 1; }
for kind in shared static; do
    static=OFF
    [ $kind = static ] && static=ON
    "$cmake" -S "$src/tests/install/cmake-consumer" -B "$root/$kind" -DCMAKE_PREFIX_PATH="$prefix" \
        -DFRACDAMP_SOURCE="$src" -DFRACDAMP_USE_STATIC_LIBS=$static \
        -DCMAKE_C_FLAGS="-Wall -Wextra -pedantic -Werror" \
        -DCMAKE_CXX_FLAGS="-Wall -Wextra -pedantic -Werror" >"$root/$kind.log" 2>&1 &&
        "$cmake" --build "$root/$kind" >>"$root/$kind.log" 2>&1 ||
        { echo "$kind: the CMake consumer did not build"; cat "$root/$kind.log"; exit 1; }
    for exe in consumer_c consumer_cxx; do
        if [ $kind = shared ]; then
            readelf -d "$root/$kind/$exe" | grep -q 'NEEDED.*\[libfracdamp.so.1\]' ||
                { echo "$kind $exe does not link libfracdamp.so.1"; exit 1; }
        else
            ! readelf -d "$root/$kind/$exe" | grep -q 'libfracdamp' ||
                { echo "$kind $exe links libfracdamp dynamically"; exit 1; }
        fi
        LD_LIBRARY_PATH="$libdir" "$root/$kind/$exe" >"$root/run.out" ||
            { echo "$kind $exe failed:"; cat "$root/run.out"; exit 1; }
    done
    echo "CMake consumer, $kind: C and C++ built against fracdamp::fracdamp and ran"
done
# A major version the package is not: find_package must fail.
mkdir -p "$root/v2"
cat >"$root/v2/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.16)
project(v2 C)
find_package(fracdamp 2.0 REQUIRED)
CM
if "$cmake" -S "$root/v2" -B "$root/v2/b" -DCMAKE_PREFIX_PATH="$prefix" >"$root/v2.log" 2>&1; then
    echo "find_package(fracdamp 2.0) was accepted by a 1.x package"
    exit 1
fi
echo "find_package(fracdamp 2.0) refused by the 1.x package"
