#!/bin/sh
# An install into a real custom prefix (not --destdir: an rpath names the
# final place), as a user without root does (issue 27, finding 5):
# - the installed bin/fracdamp has a RUNPATH to PREFIX/LIBDIR and runs with
#   no LD_LIBRARY_PATH (it exited 127 before install_rpath);
# - the Python package is installed for the interpreter meson chose (the
#   build's python-installation.txt: the interpreter, its site-packages),
#   which is the outer build's, and `import fracdamp` works with exactly
#   that interpreter from the installed prefix, loading the library there;
# - -Dpython_interpreter=OTHER picks another interpreter (a configure only).
# A build of the library and the program alone (about 20 s on 2 cores).
# usage: prefix-test.sh SOURCE_DIR MESON PYTHON_INTERPRETER_OPTION EXPECTED_PYTHON
# EXPECTED_PYTHON: the outer build's interpreter, empty where it installs no
# package (then the inner build must install none either).
set -eu
src=$1 meson=$2 python_opt=$3 expected_python=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
build=$tmp/build
log=$tmp/log
"$meson" setup "$build" "$src" --prefix="$prefix" -Dpython_interpreter="$python_opt" \
    -Dtests=false -Dexamples=false -Dmpi=disabled -Dabi_check=disabled >"$log" 2>&1 &&
    ninja -C "$build" >>"$log" 2>&1 && "$meson" install -C "$build" --no-rebuild >>"$log" 2>&1 ||
    { cat "$log"; exit 1; }
libdir=$(meson introspect --buildoptions "$build" | python3 -c '
import json, sys
print({o["name"]: o["value"] for o in json.load(sys.stdin)}["libdir"])')
case $libdir in
/*) ;;
*) libdir=$prefix/$libdir ;;
esac
[ -f "$libdir/libfracdamp.so.1" ] || { echo "libfracdamp.so.1 not installed in $libdir"; exit 1; }

# The program: its RUNPATH, then a run with no LD_LIBRARY_PATH.
prog=$prefix/bin/fracdamp
[ -x "$prog" ] || { echo "$prog was not installed"; exit 1; }
readelf -d "$prog" | grep -E '\((RUNPATH|RPATH)\)' | grep -qF "[$libdir]" ||
    { echo "$prog has no rpath to $libdir:"; readelf -d "$prog" | grep -E 'RUNPATH|RPATH|NEEDED'; exit 1; }
cd "$tmp"
env -u LD_LIBRARY_PATH "$prog" --version >"$tmp/version" ||
    { echo "env -u LD_LIBRARY_PATH $prog --version failed (exit $?)"; exit 1; }
env -u LD_LIBRARY_PATH "$prog" sample --forcing harmonic --t-end 0.01 >/dev/null
ldd "$prog" | grep -qF "$libdir/libfracdamp.so.1" ||
    { echo "$prog does not load the library of $libdir:"; ldd "$prog"; exit 1; }
echo "$prog runs without LD_LIBRARY_PATH: RUNPATH $libdir, $(head -n 1 "$tmp/version")"

# The Python package, for the interpreter meson chose.
info=$build/python/python-installation.txt
if [ -z "$expected_python" ]; then
    [ ! -f "$info" ] || { echo "the outer build installs no Python package, this one does: $(cat "$info")"; exit 1; }
    echo "no Python package (the outer build installs none either)"
    exit 0
fi
[ -f "$info" ] || { echo "no $info: the Python package was not installed for $expected_python"; exit 1; }
python=$(sed -n 1p "$info")
site=$(sed -n 2p "$info")
[ "$python" = "$expected_python" ] ||
    { echo "the package was installed for $python, the outer build's interpreter is $expected_python"; exit 1; }
case $site in
"$prefix"/*) ;;
*) echo "the package went to $site, outside the prefix $prefix"; exit 1 ;;
esac
[ -f "$site/fracdamp/__init__.py" ] && [ -f "$site/fracdamp/_config.py" ] ||
    { echo "fracdamp/__init__.py or _config.py not in $site"; exit 1; }
env -u LD_LIBRARY_PATH -u FRACDAMP_LIBRARY -u PYTHONHOME PYTHONPATH="$site" "$python" - "$prefix" <<'PY'
import os
import sys

import fracdamp

prefix = os.path.realpath(sys.argv[1])
for what, path in (("package", fracdamp.__file__), ("library", fracdamp.library_path())):
    path = os.path.realpath(path)
    assert path.startswith(prefix + os.sep), f"the {what} came from {path}, not from {prefix}"
print(f"{sys.executable}: import fracdamp {fracdamp.__version__} from {os.path.dirname(fracdamp.__file__)}, "
      f"library {fracdamp.library_path()}")
PY

# Another interpreter, named by -Dpython_interpreter (where there is one:
# the first python3 on PATH when it is not meson's): configured only.
other=$(env -u PYTHONHOME python3 -c 'import sys; print(sys.executable)' 2>/dev/null || true)
if [ -n "$other" ] && [ "$(realpath "$other")" != "$(realpath "$python")" ]; then
    "$meson" setup "$tmp/other" "$src" --prefix="$prefix" -Dpython_interpreter="$other" -Dpython=enabled \
        -Dtests=false -Dexamples=false -Dmpi=disabled -Dabi_check=disabled >"$log" 2>&1 ||
        { cat "$log"; exit 1; }
    chosen=$(sed -n 1p "$tmp/other/python/python-installation.txt")
    [ "$chosen" = "$other" ] ||
        { echo "-Dpython_interpreter=$other installs for $chosen"; exit 1; }
    echo "-Dpython_interpreter=$other: installs into $(sed -n 2p "$tmp/other/python/python-installation.txt")"
fi
