#!/bin/sh
# The installed Python package: install the built tree into a temporary
# root, then `import fracdamp` from the site-packages there, with no
# FRACDAMP_LIBRARY and no LD_LIBRARY_PATH, and check that it loaded the
# library installed beside it (not the build tree's, not the system's) and
# computes D^a t against the closed form.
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
# From inside the root, so that neither the source tree nor the build tree
# is on sys.path.
cd "$root"
env -u FRACDAMP_LIBRARY -u LD_LIBRARY_PATH PYTHONPATH="$site" "$python" - "$root" <<'PY'
import math
import os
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
s = fracdamp.sample(t_end=0.1, seed=3)
assert s.t.size == 51 and np.isfinite(s.x).all()
print(f"python install test passed: {lib} version {fracdamp.library_version()}, "
      f"D^0.5 t max relative error {err:.2e}")
PY
