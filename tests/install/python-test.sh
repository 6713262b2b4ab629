#!/bin/sh
# The installed Python package: install the built tree into a temporary
# root, then `import fracdamp` from the site-packages there, with no
# FRACDAMP_LIBRARY and no LD_LIBRARY_PATH, and check that it loaded the
# library installed beside it (not the build tree's, not the system's),
# computes D^a t against the closed form, and gives the installed program's
# results to the bit: a sample's CSV, an ensemble's --stats variances.
# usage: python-test.sh BUILD_DIR PYTHON
set -eu
build=$1 python=$2
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT

meson install -C "$build" --no-rebuild --quiet --destdir "$root" > "$root/install.log" ||
    { cat "$root/install.log"; exit 1; }
init=$(find "$root" -path '*/fracdamp/__init__.py' | head -n 1)
[ -n "$init" ] || { echo "the fracdamp package was not installed"; exit 1; }
[ -f "$(dirname "$init")/_config.py" ] || { echo "fracdamp/_config.py was not installed"; exit 1; }
site=$(dirname "$(dirname "$init")")
echo "installed into $site"
cli=$(find "$root" -path '*/bin/fracdamp' | head -n 1)
libdir=$(dirname "$(find "$root" -name 'libfracdamp.so.1' | head -n 1)")
[ -x "$cli" ] || { echo "bin/fracdamp was not installed"; exit 1; }
# From inside the root, so that neither the source tree nor the build tree
# is on sys.path.
cd "$root"
env -u FRACDAMP_LIBRARY -u LD_LIBRARY_PATH PYTHONPATH="$site" "$python" - "$root" "$cli" "$libdir" <<'PY'
import math
import os
import subprocess
import sys

import numpy as np

import fracdamp

root = os.path.realpath(sys.argv[1])
lib = os.path.realpath(fracdamp.library_path())
package = os.path.realpath(fracdamp.__file__)
assert package.startswith(root + os.sep), f"imported {package}, not the installed package"
assert lib.startswith(root + os.sep), f"loaded {lib}, not the library installed under {root}"
assert os.path.basename(fracdamp.library_path()) == "libfracdamp.so.1", fracdamp.library_path()
# D^a t = t^(1-a) / Gamma(2-a): the split compact bank reads a ramp exactly,
# its kernel fit is within TOL = 1e-8 (tests/python/test_frac.py).
dt, a = 0.01, 0.5
t = np.arange(1001) * dt
d = fracdamp.frac_apply(t, alpha=a, dt=dt, grid="compact:1e-8")
err = float(np.max(np.abs(d[1:] / (t[1:] ** (1 - a) / math.gamma(2 - a)) - 1)))
assert err <= 1e-8, err

# The installed program, on the installed library (only it gets the path).
cli, libdir = sys.argv[2], sys.argv[3]
env = dict(os.environ, LD_LIBRARY_PATH=libdir)


def program(*args):
    subprocess.run([cli, *args], check=True, env=env, cwd=root)


def columns(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.atleast_2d(np.loadtxt(path, delimiter=",", skiprows=1))
    return {n: data[:, k] for k, n in enumerate(names)}


# A sample: every row of the CSV, to the bit (it prints 17 digits).
s = fracdamp.sample(t_end=2.0, seed=3)
program("sample", "--t-end", "2", "--seed", "3", "--out", "sample.csv")
c = columns(os.path.join(root, "sample.csv"))
for name in ("t", "x", "v"):
    assert np.array_equal(c[name], getattr(s, name)), f"sample column {name} differs"
# An ensemble: the stationary window's variances of --stats, to the bit.
e = fracdamp.ensemble(samples=16, t_end=4.0, seed=5)
program("ensemble", "--samples", "16", "--t-end", "4", "--seed", "5",
        "--out", "moments.csv", "--stats", "stats.csv")
st = columns(os.path.join(root, "stats.csv"))
for name in ("var_x", "var_v"):
    assert st[name][0] == e.stats[name], f"{name}: {st[name][0]!r} != {e.stats[name]!r}"
print(f"python install test passed: {lib} version {fracdamp.library_version()}, "
      f"D^0.5 t max relative error {err:.2e}; a sample ({s.t.size} rows) and an ensemble's "
      f"var_x = {e.stats['var_x']:.6g}, var_v = {e.stats['var_v']:.6g} equal the installed "
      f"program's to the bit")
PY
