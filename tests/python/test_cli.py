# SPDX-License-Identifier: MIT
"""The package against the fracdamp program of the same build: the same
options give the same doubles - every row of `sample`, every column of
`ensemble`'s --out, --pdf and --stats, `moments`' variances. The CLI writes
%.17g, which float() reads back to the very double, so the comparisons are
exact, not within a tolerance."""
import os
import tempfile
import unittest

import numpy as np

import fracdamp

from support import SOURCE, run_cli, same_bits

BUILDING = os.path.join(SOURCE, "examples", "building10.model")


class Sample(unittest.TestCase):
    def check(self, **options):
        s = fracdamp.sample(**options)
        header, cols = run_cli("sample", options)["out"]
        self.assertEqual(header, ["t", "x", "v"])
        for name in header:
            self.assertTrue(same_bits(cols[name], getattr(s, name)), f"{options}: {name}")
        return s

    def test_defaults_seed_7(self):
        # fracdamp.sample(seed=7) is `fracdamp sample --seed 7`: the paper's
        # oscillator, 100001 rows.
        s = self.check(seed=7)
        self.assertEqual(s.t.size, 100001)
        t, x, v = s
        self.assertIs(x, s.x)

    def test_methods_loads_and_envelopes(self):
        self.check(method="gl", newton=3, t_end=5.0, every=7, seed=3)
        self.check(grid="compact:1e-8", preset="paper2", t_end=10.0, dt=0.01)
        self.check(grid="log:24", forcing="white", sample_index=5, t_end=5.0, x0=0.5)
        self.check(forcing="harmonic", amp=2.0, omega=1.5, t_end=5.0, v0=-1.0)
        self.check(psd="kanai-tajimi:15.6,0.6", envelope="shinozuka-sato:0.13,0.5",
                   t_end=5.0, M=200)
        self.check(psd="iso8608:C,20", envelope="trapezoid:1,2,4", t_end=5.0, dw=0.1)

    def test_record_as_file_and_as_arrays(self):
        t = np.linspace(0.0, 5.0, 501)
        f = np.sin(3.0 * t) * np.exp(-0.2 * t)
        with tempfile.TemporaryDirectory(prefix="fracdamp-py-") as tmp:
            path = os.path.join(tmp, "record.csv")
            with open(path, "w") as fp:
                fp.write("t,f\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(t, f)))
            from_file = self.check(forcing="file:" + path, scale=9.81, base=True, t_end=5.0)
        from_arrays = fracdamp.sample(forcing=(t, f), scale=9.81, base=True, t_end=5.0)
        self.assertTrue(same_bits(from_file.x, from_arrays.x))

    def test_structure(self):
        options = {"model": BUILDING, "t_end": 2.0, "dt": 0.001, "grid": "compact",
                   "every": 10, "seed": 4}
        s = fracdamp.sample(**options)
        header, cols = run_cli("sample", options)["out"]
        names = ["t"] + [f"x_{d}" for d in s.dofs] + [f"v_{d}" for d in s.dofs] + \
            [f"x_{o}" for o in s.observed_names]
        self.assertEqual(header, names)
        mine = np.column_stack([s.t, s.x, s.v, s.observed])
        theirs = np.column_stack([cols[n] for n in header])
        self.assertTrue(same_bits(mine, theirs))


class Ensemble(unittest.TestCase):
    def test_stats_and_columns(self):
        options = {"samples": 130, "t_end": 20.0, "seed": 11, "bins": 40, "threads": 2}
        e = fracdamp.ensemble(**options)
        files = run_cli("ensemble", options, files=("stats", "pdf"))
        # The window's variance, as --stats reports it: identical doubles.
        _, stats = files["stats"]
        for name, value in e.stats.items():
            self.assertTrue(same_bits(stats[name], [value]), name)
        header, out = files["out"]
        self.assertEqual(header, ["t", "mean_x", "var_x", "mean_v", "var_v"])
        for name in header:
            self.assertTrue(same_bits(out[name], getattr(e, name)), name)
        header, pdf = files["pdf"]
        self.assertEqual(header, list(e.pdf))
        for name in header:
            self.assertTrue(same_bits(pdf[name], e.pdf[name]), name)
        # Independent of the thread count, as the CLI's files are.
        one = fracdamp.ensemble(**dict(options, threads=1))
        self.assertTrue(same_bits(one.var_x, e.var_x))
        self.assertEqual(one.stats, e.stats)

    def check_barriers(self, e, files):
        header, passage = files["passage"]
        self.assertEqual(header, list(e.passage))
        for name in header:
            self.assertTrue(same_bits(passage[name], e.passage[name]), name)
        _, peaks = files["peaks"]
        for quantity, table in e.peaks.items():
            rows = [k for k, q in enumerate(peaks["quantity"]) if q == quantity]
            for name in ("level", "cdf", "gumbel_cdf"):
                self.assertTrue(same_bits(peaks[name][rows], table[name]), f"{quantity} {name}")
        _, crossings = files["crossings"]
        self.assertEqual(crossings["quantity"], [r["quantity"] for r in e.crossings])
        self.assertTrue(same_bits(crossings["barrier"], [r["level"] for r in e.crossings]))
        for name in ("rate", "stderr", "rice_rate"):
            self.assertTrue(same_bits(crossings[name], [r[name] for r in e.crossings]), name)

    def test_barriers(self):
        # --passage, --peaks and --crossings, with the levels written as the
        # CLI prints them in its headers.
        options = {"samples": 40, "t_end": 20.0, "dt": 0.01, "grid": "compact",
                   "barrier": ["1.0", 1.5], "levels": 12, "one_sided": True}
        e = fracdamp.ensemble(**options)
        files = run_cli("ensemble", options, files=("passage", "peaks", "crossings"))
        self.check_barriers(e, files)
        self.assertIn("p_x_1.5", e.passage)
        options = {"model": BUILDING, "t_end": 2.0, "dt": 0.001, "grid": "compact",
                   "samples": 16, "barrier": ["d1=0.05", "f10=0.2"], "peak_window": "run"}
        e = fracdamp.ensemble(**options)
        self.check_barriers(e, run_cli("ensemble", options,
                                       files=("passage", "peaks", "crossings")))

    def test_window_and_gl(self):
        options = {"samples": 20, "t_end": 5.0, "t_stat": 1.0, "method": "gl", "every": 5}
        e = fracdamp.ensemble(**options)
        _, stats = run_cli("ensemble", options, files=("stats",))["stats"]
        self.assertTrue(same_bits(stats["var_x"], [e.stats["var_x"]]))
        self.assertTrue(same_bits(stats["var_v"], [e.stats["var_v"]]))
        self.assertEqual(e.stats["t_stat"], 1.0)

    def test_structure(self):
        options = {"model": BUILDING, "t_end": 2.0, "dt": 0.001, "grid": "compact",
                   "samples": 16, "bins": 10}
        e = fracdamp.ensemble(**options)
        files = run_cli("ensemble", options, files=("stats",))
        _, stats = files["stats"]
        n = len(stats["dof"])
        for row, name in enumerate(stats["dof"]):
            qx = e.stats["x_" + name]
            self.assertEqual(stats["var_x"][row], qx["var"], name)
            if "v_" + name in e.stats:
                self.assertEqual(stats["var_v"][row], e.stats["v_" + name]["var"], name)
        self.assertEqual(n, 20)  # 10 floors and 10 drifts
        _, out = files["out"]
        for q, name in enumerate(e.quantities):
            kind, who = name.split("_", 1)
            self.assertTrue(same_bits(out[f"var_{kind}_{who}"], e.var[:, q]), name)


class Moments(unittest.TestCase):
    def check(self, **options):
        m = fracdamp.moments(**options)
        _, cols = run_cli("moments", options)["out"]
        self.assertEqual(cols["dof"], m.names)
        self.assertTrue(same_bits(cols["var_x"], m.var_x))
        self.assertTrue(same_bits(cols["var_v"], m.var_v))

    def test_stationary(self):
        self.check(linearize=True)
        self.check(linearize=True, forcing="white")
        self.check(linearize=True, operator="bank", grid="compact")
        self.check(eps=0.0, psd="kanai-tajimi:15.6,0.6", spectrum="continuous")
        self.check(model=BUILDING)

    def test_transient(self):
        # A compact bank: the paper grid's 300 states make the Lyapunov
        # equation 20 s long, for the CLI as for us.
        options = {"linearize": True, "transient": True, "t_end": 5.0, "every": 100,
                   "grid": "compact", "envelope": "trapezoid:0,1,4"}
        m = fracdamp.moments(**options)
        _, cols = run_cli("moments", options)["out"]
        for name in ("t", "var_x", "var_v"):
            self.assertTrue(same_bits(cols[name], getattr(m, name)), name)

    def test_observed_rates(self):
        # Issue 27: var_v of an observed drift is its rate's, the exact sum
        # sum_k 2 S0 dw w_k^2 |X_a - X_b|^2 (NumPy's solve of Z(w) X = p
        # here), equal bit for bit to the CLI's; transient rows have them too.
        model = os.path.join(SOURCE, "tests", "cli", "three-storey.model")
        S0, dw, M = 0.05, 0.1, 300
        opts = {"model": model, "S0": S0, "dw": dw, "M": M}
        m = fracdamp.moments(**opts)
        _, cols = run_cli("moments", opts)["out"]
        self.assertTrue(same_bits(cols["var_v"], m.var_v))
        mass, k = [1.0, 1.5, 0.8], [3.0, 2.0, 1.0]
        c, a = [0.8, 0.6, 0.5], [0.4, 0.4, 0.7]
        want = np.zeros(2)
        for q in range(1, M + 1):
            w = q * dw
            Z = np.diag([-w * w * mi for mi in mass]).astype(complex)
            for i in range(3):
                kk = k[i] + c[i] * (1j * w) ** a[i] + (1j * w * 0.1 if i == 2 else 0)
                Z[i, i] += kk
                if i > 0:
                    Z[i - 1, i - 1] += kk
                    Z[i, i - 1] -= kk
                    Z[i - 1, i] -= kk
            x = np.linalg.solve(Z, [0.0, 0.0, 1.0])
            want += 2 * S0 * dw * w * w * np.abs([x[1] - x[0], x[2] - x[1]]) ** 2
        self.assertEqual(m.names[3:], ["d2", "d3"])
        np.testing.assert_allclose(m.var_v[3:], want, rtol=1e-10, atol=0)
        tr = {"model": model, "transient": True, "t_end": 2.0, "dt": 0.01, "every": 20,
              "grid": "compact"}
        t = fracdamp.moments(**tr)
        _, cols = run_cli("moments", tr)["out"]
        self.assertEqual(t.var_v_observed.shape, (11, 2))
        for q, name in enumerate(("d2", "d3")):
            self.assertTrue(same_bits(cols["var_v_" + name], t.var_v_observed[:, q]), name)
        self.assertTrue(np.all(t.var_v_observed[1:] > 0))


if __name__ == "__main__":
    unittest.main()
