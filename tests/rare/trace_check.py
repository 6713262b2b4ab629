#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Each subset-simulation level against the exact CCDF (issue 28's benchmark).

Reads level traces of runs on the Au & Beck benchmark, CSV
'barrier,seed,level,threshold,pf' (tests/rare/benchmark.sh TRACE=FILE,
tests/rare/openturns_peer.py --trace FILE: pf the run's running estimate
of P(Y >= threshold)), and computes the true P(Y >= threshold) of every
level by ISEE (tests/rare/isee_reference.py, c.o.v. ~1.5 % at 5000
samples). An unbiased method has ratios true / estimated scattered
around 1 at every level; a ratio that grows with the level locates a
bias (chains that do not sample the conditional distribution). Prints
per level: the runs, the geometric mean and the spread (sd of log10) of
the ratio. The last level of each run is left out (its threshold is the
barrier itself and which runs reach a level depends on their estimates).

usage: trace_check.py [--samples 5000] [--barrier 2.5] TRACE.csv ...
"""
import argparse
import csv
import math
import os
import sys

try:
    import numpy as np
except ImportError as exc:  # exit 77: a skip to meson
    print("%s: skipped (%s)" % (sys.argv[0], exc))
    sys.exit(77)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from isee_reference import impulse_matrix, isee, rk4_map  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--samples", type=int, default=5000)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--barrier", type=float, default=2.5, help="the runs to this barrier")
    ap.add_argument("traces", nargs="+")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    a, b = rk4_map()
    hmat = impulse_matrix(a, b)
    cov = hmat @ hmat.T
    runs = {}
    for path in args.traces:
        with open(path) as f:
            for row in csv.DictReader(f):
                if float(row["barrier"]) == args.barrier:
                    runs.setdefault((path, row["seed"]), []).append(
                        (int(row["level"]), float(row["threshold"]), float(row["pf"])))
    ratios = {}
    for levels in runs.values():
        for level, y, est in sorted(levels)[:-1]:
            true = isee(hmat, cov, y, args.samples, rng)[0]
            ratios.setdefault(level, []).append(true / est)
    print("%-6s %-5s %-12s %-10s" % ("level", "runs", "geo_ratio", "sd_log10"))
    for level in sorted(ratios):
        lr = np.log10(ratios[level])
        print("%-6d %-5d %-12.3f %-10.3f"
              % (level, lr.size, 10.0 ** lr.mean(), lr.std(ddof=1) if lr.size > 1 else math.nan))
    return 0


if __name__ == "__main__":
    sys.exit(main())
