# SPDX-License-Identifier: MIT
"""The package under hostile input (issue 26, the Python minors): Ctrl-C
during a long call is KeyboardInterrupt; one rule for every numeric keyword;
complex, bool and string arrays refused, never cast; a wrong shape named as
such; a NUL in a path a FracdampValueError naming the keyword; a barrier
given twice refused."""
import importlib
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest
import warnings

import numpy as np

import fracdamp
from fracdamp import _options

# The modules (fracdamp.sample etc. are the functions of the same names).
_sample, _ensemble, _moments = (importlib.import_module("fracdamp." + name)
                                for name in ("sample", "ensemble", "moments"))

# A child that starts a call which would run for hours, says so, and prints
# how it ended. SIGINT's handler is set explicitly: a child started in the
# background of a non-interactive shell inherits SIGINT ignored.
CHILD = r"""
import signal, sys, time
signal.signal(signal.SIGINT, signal.default_int_handler)
import fracdamp
# Runs of hours on the paper grid (named: the default compact bank is not
# fitted beyond t_end / dt = 1e9, and its fit over 1e7 s is itself long).
calls = {
    "sample": lambda: fracdamp.sample(t_end=1e7, every=1000, grid="paper"),
    "sample_model": lambda: fracdamp.sample(model=sys.argv[2], t_end=1e7, every=1000,
                                            grid="paper"),
    "ensemble": lambda: fracdamp.ensemble(samples=10**6, t_end=200.0, every=100, threads=2),
    "moments": lambda: fracdamp.moments(transient=True, forcing="white", eps=0.0,
                                        t_end=1e7, every=1, grid="paper"),
}
print("ready", flush=True)
start = time.monotonic()
try:
    calls[sys.argv[1]]()
    print("returned", flush=True)
except BaseException as exc:
    context = type(exc.__context__).__name__ if exc.__context__ is not None else "None"
    print(f"raised {type(exc).__name__} after {time.monotonic() - start:.2f} s "
          f"(context {context}): {exc}", flush=True)
"""
MODEL = "dof a mass=1\ndof b mass=1\nload b scale=1\nspring a ground k=1\n" \
        "spring b a k=1\nspringpot a ground c=0.5 alpha=0.5\ndashpot b a c=0.1\n"


class CtrlC(unittest.TestCase):
    """A SIGINT while the library computes: KeyboardInterrupt within a
    second or so (the call is stopped through its callbacks), not
    FracdampError "a user callback asked to stop", and not the end of a run
    of hours."""

    def interrupt(self, what, *args):
        child = subprocess.Popen([sys.executable, "-c", CHILD, what, *args],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            self.assertEqual(child.stdout.readline().strip(), "ready")
            time.sleep(1.0)  # well inside the library call by now
            child.send_signal(signal.SIGINT)
            sent = time.monotonic()
            out, _ = child.communicate(timeout=30)
            took = time.monotonic() - sent
        finally:
            if child.poll() is None:
                child.kill()
                child.communicate()
        self.assertEqual(child.returncode, 0, out)
        self.assertIn("raised KeyboardInterrupt after", out)
        self.assertNotIn("FracdampError", out)
        self.assertNotIn("Exception ignored", out)  # nothing swallowed by ctypes
        # The call ran for a while before the signal, and stopped soon after.
        self.assertGreater(float(out.split(" after ")[1].split()[0]), 0.5, out)
        self.assertLess(took, 15.0, out)

    def test_ctrl_c_in_sample_is_keyboard_interrupt(self):
        self.interrupt("sample")

    def test_ctrl_c_in_sample_of_a_model_is_keyboard_interrupt(self):
        with tempfile.TemporaryDirectory(prefix="fracdamp-py-") as tmp:
            path = os.path.join(tmp, "two.model")
            with open(path, "w") as fp:
                fp.write(MODEL)
            self.interrupt("sample_model", path)

    def test_ctrl_c_in_ensemble_is_keyboard_interrupt(self):
        self.interrupt("ensemble")

    def test_ctrl_c_in_moments_transient_is_keyboard_interrupt(self):
        self.interrupt("moments")

    def test_an_uninterrupted_call_is_unchanged(self):
        # The call runs on a helper thread; the results and the errors are
        # those of the call, from this thread or another.
        import threading
        here = fracdamp.sample(t_end=1.0, seed=3)
        there = []
        worker = threading.Thread(target=lambda: there.append(fracdamp.sample(t_end=1.0,
                                                                              seed=3)))
        worker.start()
        worker.join()
        self.assertTrue(np.array_equal(here.x, there[0].x))
        with self.assertRaises(fracdamp.DivergedError) as cm:
            fracdamp.sample(forcing="harmonic", amp=10.0, bound=1e-3, t_end=1.0)
        self.assertTrue(cm.exception.detail.startswith("fd_driver_run: "), cm.exception.detail)


NUMERIC = ("real", "real?", "count", "count?", "u64")
FUNCTIONS = {"sample": (fracdamp.sample, _sample.EXTRA),
             "ensemble": (fracdamp.ensemble, _ensemble.EXTRA),
             "moments": (fracdamp.moments, _moments.EXTRA)}


def numeric_keywords(extra):
    return [(name, kind) for name, kind, _ in _options.RUN_OPTIONS + extra if kind in NUMERIC]


class NumericKeywords(unittest.TestCase):
    """One rule for every numeric keyword of every function: int, float or a
    NumPy scalar; a string, bool, complex or None is a TypeError naming the
    keyword (issue 26: frac_apply(alpha='0.5') was taken, t_end='1' not)."""

    def refused(self, fn, cmd, name, value):
        with self.assertRaises(TypeError, msg=f"{cmd}({name}={value!r})") as cm:
            fn(**{name: value})
        self.assertIn(f"fracdamp.{cmd}: {name} must be ", str(cm.exception))

    def test_strings_bools_and_complex_are_type_errors_everywhere(self):
        names = set()
        for cmd, (fn, extra) in FUNCTIONS.items():
            for name, kind in numeric_keywords(extra):
                names.add(name)
                for value in ("1", "0.5", True, np.True_, 1 + 0j, b"1"):
                    self.refused(fn, cmd, name, value)
                if not kind.endswith("?"):
                    self.refused(fn, cmd, name, None)
        # Every numeric keyword of the CLI's options is among them.
        self.assertLessEqual({"alpha", "c", "omega0", "eps", "x0", "v0", "dt", "t_end", "every",
                              "scale", "amp", "omega", "S0", "dw", "M", "seed", "bound",
                              "newton", "sample_index", "samples", "threads", "t_stat", "bins",
                              "levels", "tol", "max_iter"}, names)

        def frac(**kw):
            return fracdamp.frac_apply([0.0, 1.0, 2.0], **kw)
        for name in ("alpha", "dt"):
            for value in ("1", "0.5", True, np.True_, 1 + 0j, None):
                self.refused(frac, "frac_apply", name, value)

    def test_numpy_scalars_are_numbers(self):
        for cmd, (_, extra) in FUNCTIONS.items():
            for name, kind in numeric_keywords(extra):
                value = np.float64(0.25) if kind.startswith("real") else np.int64(3)
                run = _options.parse(cmd, {name: value}, extra)
                self.assertEqual(getattr(run, name), value)
                self.assertIs(type(getattr(run, name)), float if kind.startswith("real") else int)
        a = fracdamp.frac_apply([0.0, 1.0, 2.0], alpha=np.float32(0.5), dt=np.int64(1),
                                backend="gl")
        b = fracdamp.frac_apply([0.0, 1.0, 2.0], alpha=0.5, dt=1.0, backend="gl")
        self.assertTrue(np.array_equal(a, b))

    def test_whole_numbers_are_not_reals(self):
        for cmd, (fn, extra) in FUNCTIONS.items():
            for name, kind in numeric_keywords(extra):
                if kind in ("count", "count?", "u64"):
                    self.refused(fn, cmd, name, 2.0)

    def test_frac_apply_text_keywords_are_strings(self):
        for name in ("backend", "grid"):
            with self.assertRaises(TypeError):
                fracdamp.frac_apply([0.0, 1.0], **{name: 1})


class Arrays(unittest.TestCase):
    """Arrays hold real numbers and have the shape asked for: nothing is
    cast (a complex array lost its imaginary part with a warning), and a
    2-D forcing is named as a wrong shape (it read as "t is not strictly
    increasing")."""

    t = np.linspace(0.0, 2.0, 21)

    def test_complex_input_is_refused_naming_the_argument(self):
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a ComplexWarning would be a cast
            cases = [
                (lambda: fracdamp.frac_apply(np.array([0.0, 1.0 + 1j, 2.0])), "x"),
                (lambda: fracdamp.frac_apply([0.0, 1j, 2.0]), "x"),
                (lambda: fracdamp.sample(forcing=(self.t, self.t + 0j), t_end=1.0), "forcing: f"),
                (lambda: fracdamp.sample(forcing=(self.t.astype(complex), self.t), t_end=1.0),
                 "forcing: t"),
                (lambda: fracdamp.moments(psd=(self.t + 1.0, (self.t + 1.0) * (1 + 1j)),
                                          eps=0.0, M=10), "psd: S"),
            ]
            for call, name in cases:
                with self.assertRaises(TypeError, msg=name) as cm:
                    call()
                self.assertIn(f": {name} must be an array of real numbers", str(cm.exception))
                self.assertIn("complex", str(cm.exception))

    def test_strings_and_bools_in_arrays_are_type_errors(self):
        for x in (["0", "1", "2"], [True, False, True], np.array([None, 1.0, 2.0])):
            with self.assertRaises(TypeError, msg=repr(x)) as cm:
                fracdamp.frac_apply(x)
            self.assertIn(": x must be an array of real numbers", str(cm.exception))

    def test_two_dimensional_forcing_names_the_shape(self):
        t2, f2 = np.stack([self.t, self.t], axis=1), np.ones((21, 2))
        cases = [({"forcing": (t2, f2)}, "forcing", "t has shape (21, 2)"),
                 ({"forcing": (self.t[:, None], np.ones((21, 1)))}, "forcing",
                  "t has shape (21, 1)"),
                 ({"forcing": (self.t, np.ones((1, 21)))}, "forcing", "f has shape (1, 21)"),
                 ({"forcing": "spectral", "psd": (t2 + 1.0, f2)}, "psd", "w has shape (21, 2)")]
        for options, name, shape in cases:
            for fn in (fracdamp.sample, fracdamp.ensemble):
                with self.assertRaises(fracdamp.FracdampValueError, msg=str(options)) as cm:
                    fn(t_end=1.0, **options)
                text = str(cm.exception)
                self.assertIn(f": {name}: {shape}: expected a one-dimensional array, shape (n,)",
                              text)
                self.assertNotIn("strictly increasing", text)
        with self.assertRaises(fracdamp.FracdampValueError) as cm:
            fracdamp.frac_apply(np.zeros((3, 2)))
        self.assertIn(": x: the array has shape (3, 2): expected a one-dimensional array",
                      str(cm.exception))

    def test_real_arrays_still_work(self):
        f = np.sin(self.t)
        a = fracdamp.sample(forcing=(self.t, f), t_end=1.0)
        b = fracdamp.sample(forcing=(list(self.t), f.astype(np.float32).astype(float)),
                            t_end=1.0)
        self.assertEqual(a.t.size, b.t.size)
        c = fracdamp.sample(forcing=((self.t * 10).astype(np.int64), f), t_end=1.0)
        self.assertEqual(c.t.size, a.t.size)


class Paths(unittest.TestCase):
    """A path with a NUL character cannot reach C as one string: a
    FracdampValueError naming the keyword (it was a plain ValueError of
    open(), "embedded null byte")."""

    def test_nul_in_a_path_is_a_fracdamp_value_error(self):
        cases = [({"model": "m\0.model"}, "model"),
                 ({"forcing": "file:rec\0.csv"}, "forcing"),
                 ({"psd": "file:psd\0.csv"}, "psd")]
        for options, name in cases:
            for cmd, (fn, _) in FUNCTIONS.items():
                with self.assertRaises(fracdamp.FracdampValueError, msg=f"{cmd} {options}") as cm:
                    fn(**options)
                self.assertIn(f"fracdamp.{cmd}: {name}: ", str(cm.exception))
                self.assertIn("NUL", str(cm.exception))
                self.assertEqual(cm.exception.status_name, "FD_EDOMAIN")

    def test_a_path_like_model_still_works(self):
        import pathlib
        with tempfile.TemporaryDirectory(prefix="fracdamp-py-") as tmp:
            path = pathlib.Path(tmp) / "two.model"
            path.write_text(MODEL)
            self.assertEqual(fracdamp.sample(model=path, t_end=0.1).x.shape, (51, 2))


class Barriers(unittest.TestCase):
    """The same quantity at the same level, as a number, is one barrier:
    given twice it is refused naming barrier (barrier=[1, 1.0] was silently
    collapsed into one key), as the CLI refuses a repeated --barrier."""

    def duplicate(self, barrier, model=None):
        options = {"samples": 4, "t_end": 2.0, "barrier": barrier}
        if model is not None:
            options["model"] = model
        with self.assertRaises(fracdamp.FracdampValueError, msg=repr(barrier)) as cm:
            fracdamp.ensemble(**options)
        self.assertIn("fracdamp.ensemble: barrier: ", str(cm.exception))
        self.assertIn("is the same barrier as", str(cm.exception))

    def test_duplicate_barriers_are_refused(self):
        for barrier in ([1, 1.0], ["1", "1e0"], [0.5, 2.0, "0.50"], [np.float64(2.0), 2]):
            self.duplicate(barrier)
        with tempfile.TemporaryDirectory(prefix="fracdamp-py-") as tmp:
            path = os.path.join(tmp, "two.model")
            with open(path, "w") as fp:
                fp.write(MODEL + "observe d b a\n")
            self.duplicate(["a=1", "b=2", "a=1.0"], path)
            self.duplicate(["d=0.1", "d=1e-1"], path)
            # Other quantities or other levels are other barriers.
            r = fracdamp.ensemble(samples=4, t_end=2.0, model=path,
                                  barrier=["a=1", "b=1", "d=1", "a=2"])
            self.assertEqual(len(r.crossings), 4)
        r = fracdamp.ensemble(samples=4, t_end=2.0, barrier=[1, 1.5])
        self.assertEqual(sorted(r.passage), ["hi_x_1.0", "hi_x_1.5", "lo_x_1.0", "lo_x_1.5",
                                             "p_x_1.0", "p_x_1.5", "t"])


if __name__ == "__main__":
    unittest.main()
