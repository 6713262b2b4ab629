# SPDX-License-Identifier: MIT
"""The fractional operator on sampled data: fd_frac_apply()."""
import numpy as np

from . import _options, _specs
from ._errors import call, option_error
from ._handles import Handles
from ._lib import dbl_p


def frac_apply(x, *, alpha=0.3, dt=0.002, backend="maxwell", grid="compact"):
    """The Caputo derivative D^alpha of the samples x[i] = x(i dt) as a new
    float64 array of the same length (its first value is 0).

    backend "gl": the Grunwald-Letnikov series (first order in dt, O(n^2)).
    backend "maxwell": a Maxwell bank, with grid as the CLI's --grid:
    "paper" (the seed paper's 300 states; biased by 8-57 %, kept to
    reproduce the paper), "compact[:TOL]" (the split compact bank fitted to
    TOL on [dt, (n-1) dt], L1-2 reading of the samples: error O(dt^(3-a))
    plus ~TOL), "compact-tail[:TOL]" or "log[:N[:YMIN:YMAX]]".
    The defaults are the CLI's (--alpha 0.3 --dt 0.002 --method maxwell
    --grid compact; before 1.2 the default grid was "paper": name it to
    reproduce the paper). The compact bank needs 0.02 <= alpha <= 0.98
    (otherwise give grid="paper" | "log" or backend="gl"). Errors: ValueError (a FracdampValueError carrying the
    library's status and detail) for a refused value or an x of another
    shape than (n,); TypeError for a value of the wrong type (alpha, dt:
    numbers, not strings or bools; x: real numbers, not complex - nothing
    is cast).
    """
    # The package's one rule for arguments: numbers are numbers (a string
    # is a TypeError, as for sample()'s keywords), arrays are real and 1-D.
    alpha = _options.number("frac_apply", "alpha", alpha)
    dt = _options.number("frac_apply", "dt", dt)
    for name, value in (("backend", backend), ("grid", grid)):
        if not isinstance(value, str):
            raise TypeError(f"fracdamp.frac_apply: {name} must be a string, got {value!r}")
    if backend not in ("maxwell", "gl"):
        raise option_error("frac_apply", "backend", f"unknown backend '{backend}' "
                                                    "(maxwell | gl)")
    samples = _options.real_array("frac_apply", "x", x)
    n = samples.size
    spec = _specs.parse_grid("frac_apply", grid)
    if backend == "maxwell" and spec.kind == "compact" and 0.0 < alpha < 1.0 and \
            not _options.COMPACT_MIN_ALPHA <= alpha <= _options.COMPACT_MAX_ALPHA:
        raise option_error("frac_apply", "alpha", f"a compact bank (grid '{grid}') needs "
                                                  f"{_options.COMPACT_MIN_ALPHA:g} <= a <= "
                                                  f"{_options.COMPACT_MAX_ALPHA:g}, got "
                                                  f"{alpha:g} (give grid='paper' | 'log' or "
                                                  "backend='gl')")
    out = np.zeros(n, dtype=np.float64)
    with Handles() as hs:
        # A compact bank is fitted over the signal's whole span (at least
        # two steps: it needs a span > dt; with n <= 2 samples no lag
        # beyond one step is read, so the wider fit changes nothing).
        op = _options.build_operator("frac_apply", hs, backend, spec, alpha, dt,
                                     max(n - 1, 2) * dt, grid)
        call("fd_frac_apply", op, dt, n, samples.ctypes.data_as(dbl_p),
             out.ctypes.data_as(dbl_p))
    return out
