#!/bin/sh
# The README's main job, from a fresh Debian 12 machine: install what is
# missing, build the library in release mode, run the first tutorial.
# (The paper reproduction will take this place once it exists.)
set -eu
cd "$(dirname "$0")/.."
sh .ci/ensure-packages.sh meson ninja-build pkg-config gcc libc6-dev
if [ -d build/release ]; then
    meson setup --reconfigure build/release --buildtype=release -Dtests=false >/dev/null
else
    meson setup build/release --buildtype=release -Dtests=false >/dev/null
fi
ninja -C build/release >/dev/null
build/release/examples/frac_signal
