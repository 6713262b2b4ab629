# SPDX-License-Identifier: MIT
# %% [markdown]
# # libfracdamp from Python: a tutorial
#
# A notebook-style walk through the `fracdamp` package (docs/python.md):
# run it as a script (`python3 examples/python/tutorial.py`, a few
# seconds) or cell by cell (`# %%` marks the cells). Every keyword is the
# `fracdamp` program's option with dashes as underscores, with its
# defaults, and every array is a NumPy float64 array.
import math
import os

import numpy as np

import fracdamp

print(f"libfracdamp {fracdamp.library_version()} ({fracdamp.kernel_name()} kernels)")

# %% [markdown]
# ## 1. The operator D^a on samples
#
# The Caputo derivative of x(t) = t is t^(1-a) / Gamma(2-a). The split
# compact bank (grid "compact:TOL") fits the kernel to TOL; GL is first
# order in dt; the seed paper's grid is kept to reproduce the paper and is
# biased by several percent.
a, dt = 0.5, 0.01
t = np.arange(1001) * dt
exact = t ** (1 - a) / math.gamma(2 - a)
print("\nD^0.5 t on [0, 10], dt = 0.01: max relative error")
for label, options in [("compact bank, TOL 1e-8", dict(grid="compact:1e-8")),
                       ("Grunwald-Letnikov", dict(backend="gl")),
                       ("paper grid (300 states)", dict(grid="paper"))]:
    d = fracdamp.frac_apply(t, alpha=a, dt=dt, **options)
    err = np.max(np.abs(d[10:] / exact[10:] - 1))
    print(f"  {label:26s} {err:9.2e}")
    if label.startswith("compact"):
        assert err < 1e-8

# %% [markdown]
# ## 2. One response under the paper's random load
#
# `fracdamp.sample(seed=7)` is `fracdamp sample --seed 7`, row for row.
# Here 50 s of it, on the compact bank with a coarser step.
s = fracdamp.sample(seed=7, t_end=50.0, dt=0.01, grid="compact")
print(f"\nsample: {s.t.size} rows; x in [{s.x.min():.3f}, {s.x.max():.3f}], "
      f"rms over [25, 50] = {np.sqrt(np.mean(s.x[s.t >= 25] ** 2)):.3f}")
# A text figure: |x| every 5 s.
for k in range(0, s.t.size, 500):
    print(f"  t = {s.t[k]:4.0f}  {'#' * int(round(20 * abs(s.x[k])))}")

# %% [markdown]
# ## 3. An ensemble against the variance without sampling
#
# Monte Carlo over 200 samples (the result does not depend on threads),
# and the statistical linearisation of `fracdamp moments --linearize`
# with the same bank (operator "bank"), which sums the same M harmonics.
common = dict(t_end=40.0, dt=0.01, grid="compact")
e = fracdamp.ensemble(samples=200, seed=3, **common)
m = fracdamp.moments(linearize=True, operator="bank", **common)
var_mc = e.stats["var_x"]
print(f"\nvar x over [{e.stats['t_stat']:g}, {e.stats['t_end']:g}]: Monte Carlo "
      f"{var_mc:.4f} ({e.stats['samples']} samples), linearisation {m.var_x[0]:.4f}")
print("pdf of x over the window, against the Gaussian of the same variance:")
for k in range(0, e.pdf["x"].size, 10):
    bar = "#" * int(round(40 * e.pdf["pdf_x"][k]))
    print(f"  x = {e.pdf['x'][k]:6.2f}  {bar:34s}| gauss {e.pdf['gauss_x'][k]:.3f}")

# %% [markdown]
# ## 4. Errors
#
# A value the library refuses is a ValueError carrying the status and the
# library's detail; a keyword the CLI would refuse is one naming it.
try:
    fracdamp.frac_apply(t, alpha=1.5, dt=dt)
except ValueError as exc:
    print(f"\nfrac_apply(alpha=1.5): {type(exc).__name__} {exc.status_name}: {exc}")
try:
    fracdamp.sample(t_end=-1.0)
except ValueError as exc:
    print(f"sample(t_end=-1): {type(exc).__name__}: {exc}")

# %% [markdown]
# ## 5. A structure
#
# model= takes the CLI's model file: here a 10-storey building with a
# fractional damper in every storey, on a moving base. Its drift variances
# without sampling (exact: the building is linear).
here = os.path.dirname(os.path.abspath(__file__))
building = os.path.join(here, "..", "building10.model")
mb = fracdamp.moments(model=building, grid="compact")
print("\nbuilding: storey drift standard deviations (exact operator)")
for name, var in zip(mb.names, mb.var_x):
    if name.startswith("d"):
        print(f"  {name:4s} {math.sqrt(var):.4f} {'#' * int(round(400 * math.sqrt(var)))}")
