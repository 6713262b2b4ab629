# SPDX-License-Identifier: MIT
"""fracdamp.rare() against `fracdamp rare` of the same build: the same
options give the same doubles in every field of --out, --trace and --ccdf
(the CLI writes %.17g, which float() reads back to the very double, so the
comparisons are exact); 1 and 2 threads the same; plain Monte Carlo counts
the failures ensemble() counts; the edge cases Pf = 1 and Pf = 0; every
refused keyword named as the CLI names the option. Cheap: N = 200 samples
per level, t_end of 2 to 4 s."""
import importlib
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np

import fracdamp

from support import cli_status, run_cli, same_bits

_rare = importlib.import_module("fracdamp.rare")  # fracdamp.rare is the function

# The oscillator (alpha 0.3, the compact bank) under white noise over 2 s:
# Pf(|x| >= 1.5) ~ 1e-3, three levels of N = 200.
OSC = {"forcing": "white", "t_end": 2.0, "dt": 0.01, "level_samples": 200, "seed": 3}
# Two DOFs, a springpot and an observed drift (docs/structures.md).
MODEL = "dof a mass=1\ndof b mass=1\nspring a ground k=4\nspring b a k=2\n" \
        "dashpot a ground c=0.2\nspringpot b a c=0.3 alpha=0.5\nload a scale=1\n" \
        "observe drift b a\n"


def model_file(tmp, text=MODEL):
    path = os.path.join(tmp, "two.model")
    with open(path, "w") as fp:
        fp.write(text)
    return path


def fields(e):
    """An estimate's numbers, for comparing two calls."""
    return [e.pf, e.cov, e.lo, e.hi, e.levels, e.samples] + \
        [e.trace[k] for k in sorted(e.trace)] + [e.ccdf["level"], e.ccdf["pf"]]


class AgainstTheCli(unittest.TestCase):
    def check(self, **options):
        r = fracdamp.rare(**options)
        files = run_cli("rare", options, files=("trace", "ccdf"))
        header, out = files["out"]
        self.assertEqual(header, ["quantity", "barrier", "pf", "cov", "lo", "hi", "levels",
                                  "samples"])
        self.assertEqual(out["quantity"], r.quantity)
        # (support.read_csv reads the barrier column as numbers.)
        self.assertTrue(same_bits(out["barrier"], [float(b) for b in r.barrier]))
        for name in ("pf", "cov", "lo", "hi", "levels", "samples"):
            self.assertTrue(same_bits(out[name], getattr(r, name)), f"{options}: {name}")
        # --trace: each estimate's levels in order; its empty fields are NaN.
        header, trace = files["trace"]
        self.assertEqual(header, ["quantity", "barrier", "level", "threshold", "p_level",
                                  "cov_level", "acceptance"])
        self.assertEqual(trace["quantity"], [e.quantity for e in r for _ in range(e.levels)])
        self.assertTrue(same_bits(trace["barrier"], [float(e.barrier) for e in r
                                                     for _ in range(e.levels)]))
        for name in ("level", "threshold", "p_level", "cov_level", "acceptance"):
            mine = np.concatenate([e.trace[name] for e in r])
            self.assertTrue(same_bits(trace[name], mine), f"{options}: trace {name}")
        # --ccdf: per quantity that of its highest barrier's estimate, then
        # the series' (rare_csv.h).
        highest = [e for e in r if e.quantity == "series" or
                   e.barrier_level == max(f.barrier_level for f in r if f.quantity == e.quantity)]
        header, ccdf = files["ccdf"]
        self.assertEqual(header, ["quantity", "level", "pf"])
        self.assertEqual(ccdf["quantity"], [e.quantity for e in highest
                                            for _ in range(e.ccdf["pf"].size)])
        for name in ("level", "pf"):
            mine = np.concatenate([e.ccdf[name] for e in highest])
            self.assertTrue(same_bits(ccdf[name], mine), f"{options}: ccdf {name}")
        return r

    def test_oscillator_two_barriers_and_the_series(self):
        r = self.check(barrier=[1.0, 1.5], series=True, **OSC)
        self.assertEqual(r.quantity, ["x", "x", "series"])
        self.assertEqual(r.barrier, ["1.0", "1.5", "1"])
        self.assertGreater(r[1].levels, 1)  # a real subset run, not level 0 only
        # The series of both is the lower barrier's event: the same doubles.
        self.assertEqual(fields(r[0])[:6], fields(r[2])[:6])

    def test_model_spectral_gaussian_one_sided_mma(self):
        with tempfile.TemporaryDirectory(prefix="fracdamp-py-") as tmp:
            self.check(model=model_file(tmp), barrier=["a=0.6", "drift=0.4"], one_sided=True,
                       forcing="spectral", amplitudes="gaussian", psd="kanai-tajimi:8,0.4",
                       envelope="trapezoid:0,1,3", M=60, dw=0.25, move="mma", p0=0.2,
                       t_end=3.0, dt=0.01, every=2, level_samples=200, seed=5, series=True)

    def test_random_phase_and_the_method_alias(self):
        self.check(barrier="0.5", forcing="spectral", M=80, dw=0.1, t_end=4.0, dt=0.02,
                   level_samples=200, max_levels=2, method="gl", estimator="subset")
        self.check(barrier=[0.8, 1.2], method="mc", samples=300, **{
            k: v for k, v in OSC.items() if k != "level_samples"})


class Amplitudes(unittest.TestCase):
    """amplitudes, the CLI's shared load option (--amplitudes), is a keyword
    of every function: the CLI's bits, and another load than random phases."""

    def test_sample_and_ensemble_take_it(self):
        options = {"forcing": "spectral", "amplitudes": "gaussian", "M": 60, "dw": 0.25,
                   "t_end": 4.0, "dt": 0.01, "seed": 2}
        s = fracdamp.sample(**options)
        _, cols = run_cli("sample", options)["out"]
        self.assertTrue(same_bits(cols["x"], s.x))
        self.assertFalse(same_bits(fracdamp.sample(**{**options, "amplitudes": None}).x, s.x))
        e = fracdamp.ensemble(samples=40, **options)
        _, stats = run_cli("ensemble", {"samples": 40, **options}, files=("stats",))["stats"]
        self.assertTrue(same_bits(stats["var_x"], [e.stats["var_x"]]))
        with self.assertRaisesRegex(fracdamp.FracdampValueError,
                                    "^fracdamp.ensemble: amplitudes: applies to forcing"):
            fracdamp.ensemble(forcing="white", amplitudes="random-phase")


class Properties(unittest.TestCase):
    def test_threads_do_not_change_a_bit(self):
        for options in ({"barrier": [1.0, 1.5], "series": True, **OSC},
                        {"barrier": 1.5, "estimator": "mc", "samples": 400, "forcing": "white",
                         "t_end": 2.0, "dt": 0.01, "seed": 3}):
            one = fracdamp.rare(threads=1, **options)
            two = fracdamp.rare(threads=2, **options)
            for a, b in zip(one, two):
                for x, y in zip(fields(a), fields(b)):
                    self.assertTrue(same_bits(x, y), options)

    def test_plain_monte_carlo_counts_the_ensembles_passages(self):
        # Sample i of both is the load reseeded to (seed, i): rare's N_F / N
        # is ensemble()'s passage at its last row, the same division.
        gaussian = {"forcing": "spectral", "amplitudes": "gaussian", "M": 60, "dw": 0.25}
        for one_sided, load in ((False, {"forcing": "white"}), (True, {"forcing": "white"}),
                                (False, gaussian)):
            common = {"t_end": 2.0, "dt": 0.01, "seed": 9, "one_sided": one_sided, **load}
            levels = [0.9, 1.3] if load["forcing"] == "white" else [0.3, 0.45]
            r = fracdamp.rare(barrier=levels, estimator="mc", samples=500, **common)
            e = fracdamp.ensemble(barrier=levels, samples=500, **common)
            for est, key in zip(r, [f"p_x_{b!r}" for b in levels]):
                self.assertEqual(est.pf, e.passage[key][-1], (one_sided, key))
                self.assertEqual(est.levels, 1)
                self.assertEqual(est.samples, 500)
            self.assertGreater(r[0].pf, r[1].pf)
            self.assertGreater(r[1].pf, 0.0)

    def test_levels_are_consistent(self):
        r = fracdamp.rare(barrier=1.6, **OSC)
        e = r[0]
        n, p0 = 200, 0.1
        t = e.trace
        self.assertEqual(t["threshold"][-1], 1.6)  # the failure threshold, times B
        self.assertTrue((np.diff(t["threshold"]) > 0).all())
        self.assertEqual(t["gamma"][0], 0.0)
        self.assertTrue((t["gamma"] >= 0.0).all())
        self.assertTrue(math.isnan(t["acceptance"][0]))
        self.assertTrue(((t["acceptance"][1:] > 0) & (t["acceptance"][1:] <= 1)).all())
        # delta_j^2 = (1 - p_j) / (N p_j) (1 + gamma_j) (Au & Beck eq. 29):
        # the library's own few roundings of doubles, so 1e-12 is ample.
        p = t["p_level"]
        expected = np.sqrt((1.0 - p) / (n * p) * (1.0 + t["gamma"]))
        self.assertTrue(np.allclose(t["cov_level"], expected, rtol=1e-12, atol=0.0))
        self.assertAlmostEqual(e.cov, math.sqrt(float(np.sum(t["cov_level"] ** 2))), delta=1e-12)
        # Pf = prod p_j: p0 but where ties at a threshold changed it.
        self.assertAlmostEqual(e.pf, float(np.prod(p)), delta=1e-14 * e.pf)
        self.assertLess(e.lo, e.pf)
        self.assertGreater(e.hi, e.pf)
        self.assertLessEqual(e.samples, n * (1 + (1 - p0) * (e.levels - 1)))
        # The CCDF: increasing levels, decreasing probabilities, down to Pf.
        c = e.ccdf
        self.assertTrue((np.diff(c["level"]) >= 0).all())
        self.assertTrue((np.diff(c["pf"]) <= 0).all())
        self.assertLessEqual(c["pf"][-1], e.pf * 1.0000001)

    def test_pf_1_and_pf_0(self):
        # x0 = 1 passes |x| >= 0.5 at row 0 in every sample: level 0 holds
        # N_F = N, Pf = 1 exactly, c.o.v. 0.
        options = {"barrier": 0.5, "x0": 1.0, "forcing": "white", "t_end": 1.0, "dt": 0.01,
                   "level_samples": 200}
        r = AgainstTheCli.check(self, **options)
        e = r[0]
        self.assertEqual((e.pf, e.cov, e.levels, e.samples), (1.0, 0.0, 1, 200))
        self.assertEqual(e.trace["p_level"][0], 1.0)
        self.assertLessEqual(e.lo, 1.0)
        self.assertEqual(e.hi, 1.0)
        # A barrier no sample of one level reaches: Pf = 0, no c.o.v. (NaN,
        # the CSV's empty field), the one-sided bound 1 - 0.05^(1/N).
        r = AgainstTheCli.check(self, barrier=1e3, max_levels=1, forcing="white", t_end=1.0,
                                dt=0.01, level_samples=200)
        e = r[0]
        self.assertEqual((e.pf, e.lo, e.levels), (0.0, 0.0, 1))
        self.assertTrue(math.isnan(e.cov))
        self.assertAlmostEqual(e.hi, 1.0 - 0.05 ** (1.0 / 200), delta=1e-15)

    def test_result_types(self):
        r = fracdamp.rare(barrier=[1.0, 1.5], **OSC)
        self.assertIsInstance(r, fracdamp.RareResult)
        self.assertIsInstance(r[0], fracdamp.RareEstimate)
        self.assertEqual(len(r), 2)
        self.assertEqual(r.pf.dtype, np.float64)
        self.assertEqual(r.samples.dtype, np.int64)
        self.assertEqual(list(r.pf), [e.pf for e in r])
        self.assertEqual(r[1].barrier_level, 1.5)
        for e in r:
            for a in list(e.trace.values()) + list(e.ccdf.values()):
                self.assertIsInstance(a, np.ndarray)
        self.assertIn("RareResult", repr(r))


# (keywords, the keyword named in the error, the CLI's option): each raises
# FracdampValueError "fracdamp.rare: NAME: ..." and the CLI exits 2 naming
# the option, for the same values.
BASE = {"barrier": 1.0, "forcing": "white", "t_end": 1.0, "dt": 0.01}
REFUSED = [
    ({"p0": 0.6}, "p0", "p0"),
    ({"p0": 0.0}, "p0", "p0"),
    ({"p0": 0.3}, "p0", "p0"),                          # 1/p0 not whole
    ({"p0": 0.25, "level_samples": 50}, "p0", "p0"),    # p0 N = 12.5
    ({"level_samples": 50}, "level_samples", "level-samples"),   # < 10 / p0
    ({"level_samples": 2**32 + 10}, "level_samples", "level-samples"),
    ({"max_levels": 0}, "max_levels", "max-levels"),
    ({"max_levels": 1001}, "max_levels", "max-levels"),
    ({"move": "slice"}, "move", "move"),
    ({"estimator": "is"}, "estimator", "estimator"),
    ({"method": "newmark"}, "method", "method"),
    ({"method": "mc", "estimator": "mc"}, "estimator", "estimator"),
    ({"samples": 100}, "samples", "samples"),           # subset takes level_samples
    ({"estimator": "mc", "p0": 0.2}, "p0", "p0"),       # mc takes samples
    ({"method": "mc", "move": "mma"}, "move", "move"),
    ({"estimator": "mc", "samples": 0}, "samples", "samples"),
    ({"threads": 0}, "threads", "threads"),
    ({"barrier": -1.0}, "barrier", "barrier"),
    ({"barrier": "x=1"}, "barrier", "barrier"),
    ({"barrier": [1.0, 1.0]}, "barrier", "barrier"),
    ({"forcing": "harmonic"}, "forcing", "forcing"),
    ({"t_end": 0.0}, "t_end", "t-end"),
    ({"method": "gl", "newton": 2}, "newton", "newton"),
    ({"amplitudes": "uniform", "forcing": "spectral"}, "amplitudes", "amplitudes"),
    ({"amplitudes": "gaussian"}, "amplitudes", "amplitudes"),  # white noise
    ({"psd": "kanai-tajimi:1,2"}, "psd", "psd"),        # not a spectral load
]


class Refusals(unittest.TestCase):
    def test_bad_values_name_the_keyword_as_the_cli_names_the_option(self):
        for change, name, option in REFUSED:
            options = {**BASE, **change}
            with self.assertRaises(fracdamp.FracdampValueError, msg=str(change)) as cm:
                fracdamp.rare(**options)
            self.assertTrue(str(cm.exception).startswith(f"fracdamp.rare: {name}: "),
                            f"{change}: {cm.exception}")
            code, err = cli_status("rare", options)
            self.assertEqual(code, 2, f"{change}: {err}")
            self.assertIn(f"fracdamp rare: --{option}: ", err, str(change))

    def test_no_barrier_and_the_series_name(self):
        for barrier in (None, []):
            with self.assertRaisesRegex(fracdamp.FracdampValueError, "^fracdamp.rare: barrier: "):
                fracdamp.rare(**{**BASE, "barrier": barrier})
        with tempfile.TemporaryDirectory(prefix="fracdamp-py-") as tmp:
            path = model_file(tmp, MODEL.replace("drift", "series"))
            options = {**BASE, "model": path, "barrier": "series=1", "series": True}
            with self.assertRaisesRegex(fracdamp.FracdampValueError, "^fracdamp.rare: series: "):
                fracdamp.rare(**options)
            code, err = cli_status("rare", options)
            self.assertEqual(code, 2, err)
            self.assertIn("--series: ", err)

    def test_types_as_every_function(self):
        numeric = [(n, k) for n, k, _ in _rare.EXTRA if k in ("real", "count", "count?")]
        self.assertEqual({n for n, _ in numeric},
                         {"p0", "level_samples", "max_levels", "samples", "threads"})
        for name, kind in numeric:
            for value in ("1", True, 1 + 0j) + ((2.0,) if kind != "real" else ()):
                with self.assertRaisesRegex(TypeError, f"fracdamp.rare: {name} must be "):
                    fracdamp.rare(**{**BASE, name: value})
        for name in ("one_sided", "series"):
            with self.assertRaises(TypeError):
                fracdamp.rare(**{**BASE, name: "yes"})
        with self.assertRaises(TypeError):
            fracdamp.rare(**{**BASE, "level_samples_": 200})
        self.assertEqual(fracdamp.rare(**{**OSC, "barrier": 1.5, "p0": np.float64(0.1),
                                          "level_samples": np.int64(200)}).pf[0],
                         fracdamp.rare(**{**OSC, "barrier": 1.5}).pf[0])

    def test_divergence(self):
        with self.assertRaises(fracdamp.DivergedError) as cm:
            fracdamp.rare(**{**OSC, "barrier": 1.0, "bound": 0.5})
        self.assertIn("a sample diverged", str(cm.exception))
        code, _ = cli_status("rare", {**OSC, "barrier": 1.0, "bound": 0.5})
        self.assertEqual(code, 3)


CHILD = r"""
import signal, sys, time
signal.signal(signal.SIGINT, signal.default_int_handler)
import fracdamp
# Runs of minutes (subset) and hours (mc). The run stops between batches
# of 1024 samples or chain steps: at 20 s of the defaults' dt, well under a
# second apart.
calls = {"subset": lambda: fracdamp.rare(barrier=5.0, level_samples=10000, t_end=20.0,
                                         threads=2),
         "mc": lambda: fracdamp.rare(barrier=5.0, estimator="mc", samples=10**9, t_end=20.0,
                                     threads=2)}
print("ready", flush=True)
start = time.monotonic()
try:
    calls[sys.argv[1]]()
    print("returned", flush=True)
except BaseException as exc:
    print(f"raised {type(exc).__name__} after {time.monotonic() - start:.2f} s: {exc}",
          flush=True)
"""


class CtrlC(unittest.TestCase):
    """As test_inputs.CtrlC: a SIGINT during the run is KeyboardInterrupt
    soon after, through the progress callback."""

    def interrupt(self, what):
        child = subprocess.Popen([sys.executable, "-c", CHILD, what], stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, text=True)
        try:
            self.assertEqual(child.stdout.readline().strip(), "ready")
            time.sleep(1.0)
            child.send_signal(signal.SIGINT)
            sent = time.monotonic()
            out, _ = child.communicate(timeout=60)
            took = time.monotonic() - sent
        finally:
            if child.poll() is None:
                child.kill()
                child.communicate()
        self.assertIn("raised KeyboardInterrupt after", out)
        self.assertNotIn("Exception ignored", out)
        self.assertLess(took, 20.0, out)

    def test_ctrl_c_in_subset_simulation(self):
        self.interrupt("subset")

    def test_ctrl_c_in_plain_monte_carlo(self):
        self.interrupt("mc")


if __name__ == "__main__":
    unittest.main()
