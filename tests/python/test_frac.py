# SPDX-License-Identifier: MIT
"""fracdamp.frac_apply against the closed form of the Caputo derivative:
D^a t^p = Gamma(p+1) / Gamma(p+1-a) t^(p-a). Each tolerance says where it
comes from (include/fracdamp/frac.h, docs/operator-accuracy.md)."""
import math
import unittest

import numpy as np

import fracdamp

ALPHAS = (0.1, 0.3, 0.5, 0.6, 0.9)


def exact(t, p, a):
    return math.gamma(p + 1) / math.gamma(p + 1 - a) * t ** (p - a)


class CompactBank(unittest.TestCase):
    """The split compact bank (grid "compact:TOL"): its exponentials carry
    the history older than one step with a kernel fitted to relative error
    <= TOL on [dt, horizon]; the last step is integrated exactly."""

    def test_ramp_within_the_fit_tolerance(self):
        # x = t: the samples' reading is exact for a linear signal, so the
        # only error is the kernel fit, <= TOL relative (1e-8 here; measured
        # 0.9e-10 .. 5.3e-10).
        dt = 0.01
        t = np.arange(1001) * dt
        for a in ALPHAS:
            d = fracdamp.frac_apply(t, alpha=a, dt=dt, backend="maxwell", grid="compact:1e-8")
            self.assertEqual(d[0], 0.0)
            err = np.max(np.abs(d[1:] / exact(t[1:], 1, a) - 1))
            self.assertLessEqual(err, 1e-8, f"alpha {a}")

    def test_parabola_after_the_first_steps(self):
        # x = t^2: the L1-2 reading (parabola through the last three
        # samples) is exact except on the first step, read linearly; that
        # error fades as t grows. From t = 1 on it is 0.8e-8 .. 3.2e-8
        # (measured) on top of the fit's 1e-8: bound 1e-6.
        dt = 0.01
        t = np.arange(1001) * dt
        for a in ALPHAS:
            d = fracdamp.frac_apply(t ** 2, alpha=a, dt=dt, grid="compact:1e-8")
            err = np.max(np.abs(d[100:] / exact(t[100:], 2, a) - 1))
            self.assertLessEqual(err, 1e-6, f"alpha {a}")


class GrunwaldLetnikov(unittest.TestCase):
    def test_first_order_in_dt(self):
        # GL is first order: error c(a, p) dt / t, c in [0.045, 0.5]
        # (docs/operator-accuracy.md); halving dt halves it. Observed order
        # over dt = 0.01, 0.005, 0.0025 at t = 1: 1 +- 0.1 (measured
        # 0.999 .. 1.001), and |error| < 0.5 dt at t = 1.
        for a in ALPHAS:
            errors = []
            for dt in (0.01, 0.005, 0.0025):
                n = int(round(1.0 / dt))
                t = np.arange(n + 1) * dt
                d = fracdamp.frac_apply(t, alpha=a, dt=dt, backend="gl")
                errors.append(abs(d[-1] / exact(1.0, 1, a) - 1))
                self.assertLess(errors[-1], 0.5 * dt, f"alpha {a} dt {dt}")
            for e1, e2 in zip(errors, errors[1:]):
                self.assertAlmostEqual(math.log2(e1 / e2), 1.0, delta=0.1)


class PaperGrid(unittest.TestCase):
    def test_bias_as_documented(self):
        # The paper's 300-state grid (the default, as the CLI's --grid
        # paper) is biased low by 8-57 % on D^a t^p over t in [1, 100]
        # (frac.h, docs/operator-accuracy.md): every value in t in [1, 10]
        # is 5-60 % below the closed form.
        dt = 0.01
        t = np.arange(1001) * dt
        for a in ALPHAS:
            d = fracdamp.frac_apply(t, alpha=a, dt=dt)
            rel = d[100:] / exact(t[100:], 1, a) - 1
            self.assertTrue(np.all(rel < -0.05) and np.all(rel > -0.60), f"alpha {a}")


class Arguments(unittest.TestCase):
    def test_any_sequence_in_float64_out(self):
        d = fracdamp.frac_apply([0, 1, 2, 3], alpha=0.5, dt=1.0, backend="gl")
        self.assertEqual(d.dtype, np.float64)
        self.assertEqual(d.shape, (4,))
        # x_i = i, dt = 1: GL gives sum_k g_k (i - k), by hand for i = 1: 1.
        self.assertEqual(d[1], 1.0)

    def test_refusals_are_value_errors(self):
        with self.assertRaises(ValueError):
            fracdamp.frac_apply(np.zeros((2, 2)), alpha=0.5, dt=0.1)
        with self.assertRaises(ValueError) as cm:
            fracdamp.frac_apply([0.0, math.nan], alpha=0.5, dt=0.1, backend="gl")
        self.assertEqual(cm.exception.status_name, "FD_ENOTFINITE")
        with self.assertRaises(ValueError) as cm:
            fracdamp.frac_apply([], alpha=0.5, dt=0.1, backend="gl")
        self.assertEqual(cm.exception.status_name, "FD_ESIZE")
        with self.assertRaises(ValueError):
            fracdamp.frac_apply([0.0, 1.0], alpha=0.5, dt=0.1, backend="fft")
        with self.assertRaises(ValueError):
            fracdamp.frac_apply([0.0, 1.0], alpha=0.5, dt=0.1, grid="log:1")


if __name__ == "__main__":
    unittest.main()
