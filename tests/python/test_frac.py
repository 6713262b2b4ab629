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
        # The paper's 300-state grid (grid="paper", the default before
        # 1.2, as the CLI's --grid paper) is biased low by 8-57 % on D^a t^p over t in [1, 100]
        # (frac.h, docs/operator-accuracy.md): every value in t in [1, 10]
        # is 5-60 % below the closed form.
        dt = 0.01
        t = np.arange(1001) * dt
        for a in ALPHAS:
            d = fracdamp.frac_apply(t, alpha=a, dt=dt, grid="paper")
            rel = d[100:] / exact(t[100:], 1, a) - 1
            self.assertTrue(np.all(rel < -0.05) and np.all(rel > -0.60), f"alpha {a}")


def caputo_sin(t, a):
    """D^a sin t (Caputo, from 0) = t^(1-a) E_{2,2-a}(-t^2), the Mittag-Leffler
    series summed in double precision: its largest term at t <= 10 is
    ~e^t / sqrt(t) < 1e4, so cancellation costs at most ~1e-12."""
    if t == 0.0:
        return 0.0
    s, k = 0.0, 0
    while True:
        term = math.exp(2 * k * math.log(t) - math.lgamma(2 * k + 2 - a))
        s += -term if k % 2 else term
        if k > t and term < 1e-17:
            return t ** (1 - a) * s
        k += 1


class DefaultGrid(unittest.TestCase):
    """Since 1.2 the default grid is the split compact bank (issue 27)."""

    def test_exact_moments_need_no_bank(self):
        # The exact stationary moments use no bank: the compact bank's
        # alpha >= 0.02 must not refuse them (as fracdamp moments).
        r = fracdamp.moments(eps=0.0, alpha=0.01)
        p = fracdamp.moments(eps=0.0, alpha=0.01, grid="paper")
        self.assertEqual(list(r.var_x), list(p.var_x))

    def test_sin_within_1e_5(self):
        # frac_apply(np.sin(t), alpha=0.5, dt=0.01) against the closed form
        # on t in [0, 10]: the kernel fit (1e-6 relative) and the L1-2
        # reading (O(dt^2.5)) give 1.4e-6 measured; the paper grid, the
        # pre-1.2 default, is 7e-2 off.
        dt = 0.01
        t = np.arange(1001) * dt
        ref = np.array([caputo_sin(x, 0.5) for x in t])
        d = fracdamp.frac_apply(np.sin(t), alpha=0.5, dt=dt)
        self.assertLess(np.max(np.abs(d - ref)), 1e-5)
        self.assertTrue(np.array_equal(d, fracdamp.frac_apply(np.sin(t), alpha=0.5, dt=dt,
                                                              grid="compact")))
        paper = fracdamp.frac_apply(np.sin(t), alpha=0.5, dt=dt, grid="paper")
        self.assertGreater(np.max(np.abs(paper - ref)), 1e-2)

    def test_short_signals_and_the_way_out(self):
        # One or two samples: the fit spans two steps (compact needs > dt).
        self.assertEqual(list(fracdamp.frac_apply([1.0], alpha=0.5, dt=0.1)), [0.0])
        self.assertEqual(fracdamp.frac_apply([0.0, 1.0], alpha=0.5, dt=0.1).shape, (2,))
        with self.assertRaises(ValueError) as cm:
            fracdamp.frac_apply([0.0, 1.0, 2.0], alpha=0.01, dt=0.1)
        self.assertIn("grid='paper' | 'log' or backend='gl'", str(cm.exception))
        fracdamp.frac_apply([0.0, 1.0, 2.0], alpha=0.01, dt=0.1, grid="paper")

    def test_run_functions_default_to_compact(self):
        a = fracdamp.sample(t_end=2.0, seed=3)
        b = fracdamp.sample(t_end=2.0, seed=3, grid="compact")
        c = fracdamp.sample(t_end=2.0, seed=3, preset="paper1")
        d = fracdamp.sample(t_end=2.0, seed=3, grid="paper")
        for u, v in zip(a, b):
            self.assertTrue(np.array_equal(u, v))
        for u, v in zip(c, d):
            self.assertTrue(np.array_equal(u, v))
        self.assertFalse(np.array_equal(list(a)[1], list(d)[1]))
        with self.assertRaises(ValueError) as cm:
            fracdamp.sample(t_end=1.0, alpha=0.01)
        self.assertIn("the default grid", str(cm.exception))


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
