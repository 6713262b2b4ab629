# SPDX-License-Identifier: MIT
"""Shared by the Python tests: the CLI of the build tree and its CSV files.

The tests run with FRACDAMP_LIBRARY (the build tree's library),
FRACDAMP_CLI (its fracdamp program), FRACDAMP_SOURCE (the source root)
and PYTHONPATH (the source's python/ directory) set by tests/python/meson.build."""
import os
import subprocess
import tempfile

import numpy as np

CLI = os.environ.get("FRACDAMP_CLI", "fracdamp")
SOURCE = os.environ.get("FRACDAMP_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))


def cli_args(options):
    """--name value words of a dict of Python keywords (t_end -> --t-end)."""
    words = []
    for name, value in options.items():
        flag = "--" + name.replace("_", "-")
        if value is True:
            words.append(flag)
        elif isinstance(value, (list, tuple)):  # a repeatable option
            for item in value:
                words += [flag, str(item)]
        elif value is not False:
            words += [flag, repr(value) if isinstance(value, float) else str(value)]
    return words


def run_cli(command, options, files=()):
    """Run `fracdamp COMMAND` with options; returns {file option: (header,
    rows)} for "out" and each option in `files` (e.g. "stats", "pdf")."""
    with tempfile.TemporaryDirectory(prefix="fracdamp-py-") as tmp:
        paths = {name: os.path.join(tmp, name + ".csv") for name in ("out",) + tuple(files)}
        args = [CLI, command] + cli_args(options)
        for name, path in paths.items():
            args += ["--" + name, path]
        if command == "ensemble":
            args.append("--quiet")
        done = subprocess.run(args, capture_output=True, text=True)
        if done.returncode != 0:
            raise AssertionError(f"{' '.join(args)}: exit {done.returncode}: {done.stderr}")
        return {name: read_csv(path) for name, path in paths.items()}


def cli_status(command, options):
    """(exit status, stderr) of a CLI run whose output is not wanted."""
    with tempfile.TemporaryDirectory(prefix="fracdamp-py-") as tmp:
        args = [CLI, command] + cli_args(options) + ["--out", os.path.join(tmp, "out.csv")]
        done = subprocess.run(args, capture_output=True, text=True)
        return done.returncode, done.stderr


def read_csv(path):
    """(header, columns): columns by header name; numbers parsed with float(),
    which reads %.17g back to the same double; text columns stay str."""
    with open(path) as fp:
        lines = fp.read().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    cols = {}
    for k, name in enumerate(header):
        field = [r[k] for r in rows]
        try:
            cols[name] = np.array([float(f) if f else np.nan for f in field])
        except ValueError:
            cols[name] = field
    return header, cols


def same_bits(a, b):
    """Equal as doubles, NaN equal to NaN."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))
