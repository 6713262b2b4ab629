# SPDX-License-Identifier: MIT
"""How failures reach Python: library statuses as exceptions carrying
fd_status_string and the library's detail, keyword checks as the CLI's."""
import unittest

import fracdamp
from fracdamp import _errors
from fracdamp._lib import lib

from support import cli_status


class LibraryStatuses(unittest.TestCase):
    def test_domain_error_is_a_value_error_with_the_detail(self):
        with self.assertRaises(ValueError) as cm:
            fracdamp.frac_apply([0.0, 1.0, 2.0], alpha=1.5, dt=0.1, grid="paper")
        e = cm.exception
        self.assertIsInstance(e, fracdamp.FracdampError)
        self.assertIsInstance(e, fracdamp.FracdampValueError)
        self.assertEqual((e.status, e.status_name), (3, "FD_EDOMAIN"))
        self.assertEqual(e.function, "fd_frac_create_maxwell_grid")
        self.assertTrue(str(e).startswith(fracdamp.status_string(3)))
        # The detail is the library's own line for this call, or "" where
        # the library set none; either way it is in the message.
        self.assertIn(e.detail, str(e))
        if e.detail:
            self.assertEqual(e.detail, fracdamp.last_error_message())

    def test_detail_of_fd_last_error_message(self):
        # A NULL handle straight through the ABI: the library names the
        # function and the argument ("fd_frac_apply: op is NULL").
        with self.assertRaises(ValueError) as cm:
            _errors.call("fd_frac_apply", None, 0.1, 1, None, None)
        e = cm.exception
        self.assertEqual(e.status_name, "FD_ENULL")
        self.assertEqual(e.detail, lib.fd_last_error_message().decode())
        self.assertTrue(e.detail.startswith("fd_frac_apply: "))
        self.assertEqual(str(e), fracdamp.status_string(1) + ": " + e.detail)

    def test_stale_detail_is_not_reused(self):
        # The library keeps its message like errno: a failure that sets none
        # leaves the last one there. It must not be attached to the next
        # failure of another function.
        with self.assertRaises(ValueError):
            _errors.call("fd_frac_apply", None, 0.1, 1, None, None)
        with self.assertRaises(ValueError) as cm:
            fracdamp.frac_apply([0.0, 1.0], alpha=1.5, dt=0.1, backend="gl")
        self.assertFalse(cm.exception.detail.startswith("fd_frac_apply:"))

    def test_status_classes(self):
        for status in (1, 2, 3, 4, 6):
            self.assertIsInstance(_errors.error_for(status, detail=""), ValueError)
        nomem = _errors.error_for(5, detail="")
        self.assertIsInstance(nomem, MemoryError)
        self.assertIsInstance(nomem, fracdamp.FracdampError)
        for status in (7, 9, 10, 11, 12, 13):
            e = _errors.error_for(status, detail="")
            self.assertIsInstance(e, fracdamp.FracdampError)
            self.assertNotIsInstance(e, (ValueError, MemoryError))
        self.assertIsInstance(_errors.error_for(8, detail=""), fracdamp.DivergedError)
        self.assertEqual(_errors.error_for(99, detail="").status_name, "fd_status 99")


class HandlesAreFreed(unittest.TestCase):
    """Handles go back to the library when the call's `with` block ends,
    normally or by an exception: fd_*_free(&h) sets h to NULL."""

    def test_freed_at_the_end_and_on_errors(self):
        from fracdamp._handles import Handles
        with Handles() as hs:
            op = hs.new("fd_frac_create_gl", "fd_frac_free", 0.5, None)
            model = hs.new("fd_duffing_create", "fd_duffing_free", 1.0, 1.0, 0.0, op, None)
            self.assertIsNotNone(op.value)
        self.assertIsNone(op.value)
        self.assertIsNone(model.value)
        with self.assertRaises(ValueError):
            with Handles() as hs:
                op = hs.new("fd_frac_create_gl", "fd_frac_free", 0.5, None)
                hs.new("fd_frac_create_gl", "fd_frac_free", 2.0, None)  # refused
        self.assertIsNone(op.value)


class Keywords(unittest.TestCase):
    def test_values_the_cli_refuses(self):
        # Each refused the same way by the CLI (exit 2): the keyword named.
        cases = [({"t_end": -1.0}, "t_end"), ({"alpha": 1.0}, "alpha"),
                 ({"method": "euler"}, "method"), ({"grid": "compact:2"}, "grid"),
                 ({"psd": "kanai-tajimi:1"}, "psd"), ({"envelope": "trapezoid:3,2,1"}, "envelope"),
                 ({"newton": 2}, "newton"), ({"forcing": "harmonic", "scale": 2.0}, "scale"),
                 ({"psd": "iso8608:C,20", "S0": 1.0}, "S0"), ({"preset": "paper3"}, "preset")]
        for options, name in cases:
            with self.assertRaises(ValueError, msg=str(options)) as cm:
                fracdamp.sample(**options)
            self.assertIn(f": {name}: ", str(cm.exception))
            status, err = cli_status("sample", options)
            self.assertEqual(status, 2, f"{options}: {err}")
            self.assertIn("--" + name.replace("_", "-") + ":", err)

    def test_python_type_errors(self):
        with self.assertRaises(TypeError):
            fracdamp.sample(t_ende=1.0)
        with self.assertRaises(TypeError):
            fracdamp.sample(every=1.5)
        with self.assertRaises(TypeError):
            fracdamp.sample(dt="0.1")
        with self.assertRaises(ValueError):
            fracdamp.sample(seed=-1)
        with self.assertRaises(ValueError):
            fracdamp.ensemble(samples=0)

    def test_diverged(self):
        options = {"forcing": "harmonic", "amp": 10.0, "bound": 1e-3, "t_end": 1.0}
        with self.assertRaises(fracdamp.DivergedError) as cm:
            fracdamp.sample(**options)
        e = cm.exception
        self.assertEqual(e.status_name, "FD_EDIVERGED")
        self.assertGreater(e.t, 0.0)
        self.assertEqual(cli_status("sample", options)[0], 3)
        with self.assertRaises(fracdamp.DivergedError) as cm:
            fracdamp.ensemble(samples=4, t_end=1.0, bound=1e-3)
        self.assertIsNotNone(cm.exception.sample)


if __name__ == "__main__":
    unittest.main()
