# SPDX-License-Identifier: MIT
"""No inf or NaN comes back as a result (issue 26, findings 7 and 8): the
conditions under which `fracdamp moments` and `fracdamp ensemble` exit 1 or
2 instead of writing inf/NaN raise here, worded like the CLI's line."""
import os
import tempfile
import unittest

import fracdamp

from support import cli_status

MODELS = {
    # d2 held only by a springpot of alpha 1/2: var x infinite under white noise.
    "springpot": "dof a mass=1\ndof d2 mass=1\nload d2 scale=1\nspring a ground k=1\n"
                 "dashpot a ground c=0.1\nspringpot d2 a c=0.5 alpha=0.5\n",
    # var v beyond the range of a double.
    "tiny": "dof a mass=2.3e-308\nload a scale=1\nspringpot a ground c=0.5 alpha=0.3\n",
    # k / m = 1e18: the bank model's covariance from rest is NaN from t = 0.001.
    "stiff": "dof a mass=1e-6\nload a scale=1\nspring a ground k=1e12\n"
             "springpot a ground c=1e-3 alpha=0.3\ndashpot a ground c=1e-3\n",
    # e3 times the linear variance is beyond a double (issue 26, minor).
    "keq": "dof a mass=1\nload a scale=1\nspring a ground k=1 e3=1e308\n"
           "dashpot a ground c=0.1\n",
    # b: nothing but its mass holds it.
    "free": "dof a mass=1\ndof b mass=2\nload b scale=1\nspring a ground k=1\n"
            "dashpot a ground c=0.1\n",
}


class Moments(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="fracdamp-py-")
        cls.path = {}
        for name, text in MODELS.items():
            cls.path[name] = os.path.join(cls.tmp.name, name + ".model")
            with open(cls.path[name], "w") as fp:
                fp.write(text)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def diverged(self, pattern, exit_status=1, **options):
        with self.assertRaises(fracdamp.DivergedError, msg=str(options)) as cm:
            fracdamp.moments(**options)
        self.assertEqual(cm.exception.status_name, "FD_EDIVERGED")
        self.assertIn(pattern, str(cm.exception))
        status, err = cli_status("moments", options)
        self.assertEqual(status, exit_status, err)
        self.assertIn(pattern, err)
        return cm.exception

    def test_finding_7_springpot_held_dof_continuous(self):
        self.diverged("var_x of DOF 'd2' is not finite", model=self.path["springpot"],
                      spectrum="continuous")

    def test_finding_7_springpot_held_dof_white(self):
        self.diverged("var_x of DOF 'd2' is not finite", model=self.path["springpot"],
                      forcing="white")

    def test_finding_7_tiny_mass(self):
        self.diverged("of DOF 'a' is not finite", model=self.path["tiny"], spectrum="continuous")

    def test_finding_7_stiff_transient(self):
        e = self.diverged("var_x_a at t = 0.001 is not finite", model=self.path["stiff"],
                          transient=True, dt=0.001, every=1, t_end=0.005)
        self.assertAlmostEqual(e.t, 0.001)

    def test_nothing_holds_a_dof(self):
        for options, name in (({"model": self.path["free"], "forcing": "white"}, "model"),
                              ({"omega0": 0.0, "c": 0.0, "eps": 0.0, "spectrum": "continuous"},
                               "omega0")):
            with self.assertRaises(fracdamp.FracdampValueError, msg=str(options)) as cm:
                fracdamp.moments(**options)
            self.assertIn(f": {name}: ", str(cm.exception))
            status, err = cli_status("moments", options)
            self.assertEqual(status, 2, err)
            self.assertIn(f"--{name}:", err)

    def test_an_overflowing_equivalent_stiffness_names_the_model(self):
        options = {"model": self.path["keq"], "linearize": True}
        with self.assertRaises(fracdamp.FracdampValueError) as cm:
            fracdamp.moments(**options)
        self.assertIn(": model: ", str(cm.exception))
        self.assertIn("equivalent stiffness", str(cm.exception))
        self.assertNotIn("PSD", str(cm.exception))
        status, err = cli_status("moments", options)
        self.assertEqual(status, 2, err)
        self.assertIn("--model:", err)

    def test_harmonics_of_the_springpot_held_dof_are_finite(self):
        r = fracdamp.moments(model=self.path["springpot"])
        self.assertTrue(all(map(lambda v: v == v and abs(v) != float("inf"), r.var_x)))


class Ensemble(unittest.TestCase):
    def test_finding_8_no_row_in_the_window(self):
        # 1000 steps, every 1001: the only row is t = 0, before the window
        # [1, 2] of the pdf, the stats, the peaks and the crossings.
        options = {"barrier": 0.001, "every": 1001, "t_end": 2.0, "samples": 4}
        with self.assertRaises(fracdamp.FracdampValueError) as cm:
            fracdamp.ensemble(**options)
        self.assertIn(": every: ", str(cm.exception))
        self.assertIn("no output row in the window", str(cm.exception))

    def test_overflowing_variance(self):
        # |x| ~ 1e153 under the bound 1e308: the pooled var x overflows.
        options = {"S0": 1e305, "bound": 1e308, "samples": 64, "t_end": 5.0, "eps": 0.0}
        with self.assertRaises(fracdamp.FracdampError) as cm:
            fracdamp.ensemble(**options)
        self.assertIn("is not finite", str(cm.exception))


if __name__ == "__main__":
    unittest.main()
