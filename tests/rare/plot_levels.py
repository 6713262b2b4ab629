#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The figure of issue 28's peer comparison (docs/rare-events/levels.png).

(a) each subset-simulation level's threshold against its running estimate
of P(Y >= threshold), over the seeds, beside the exact CCDF of the peak
(ISEE, docs/rare-events/isee-ccdf.csv): an unbiased method's points
straddle the curve; (b) each seed's Pf / the ISEE reference at b = 2.1
and 2.5, per method. Inputs are the --trace and --runs files of
tests/rare/benchmark.sh and tests/rare/openturns_peer.py (both CSV
'barrier,seed,level,threshold,pf' and 'barrier,seed,pf,...').
Needs matplotlib (Debian python3-matplotlib); exit 77 without it.

usage: plot_levels.py OUT.png CCDF.csv LABEL:TRACE.csv:RUNS.csv ...
"""
import csv
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as exc:
    print("plot_levels: skipped (%s)" % exc)
    sys.exit(77)

REFERENCE = {2.1: 3.4765e-5, 2.5: 1.3194e-7}  # tests/rare/isee_reference.py


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__.split("usage: ")[1])
    out, ccdf = sys.argv[1], rows(sys.argv[2])
    methods = [arg.split(":") for arg in sys.argv[3:]]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
    ax.semilogy([float(r["barrier"]) for r in ccdf], [float(r["pf"]) for r in ccdf],
                "k-", lw=1.5, label="exact (ISEE)")
    markers = "os^vD"
    for i, (label, trace, runs) in enumerate(methods):
        tr = [r for r in rows(trace) if float(r["barrier"]) == 2.5]
        ax.semilogy([float(r["threshold"]) for r in tr], [float(r["pf"]) for r in tr],
                    markers[i % 5], ms=3.5, alpha=0.55, label=label)
        for j, b in enumerate(sorted(REFERENCE)):
            pf = [float(r["pf"]) / REFERENCE[b] for r in rows(runs) if float(r["barrier"]) == b]
            x = i + (j - 0.5) * 0.3
            bx.semilogy([x] * len(pf), pf, markers[i % 5], ms=4, alpha=0.6,
                        color="C%d" % i)
            mean = sum(pf) / len(pf)
            bx.plot([x - 0.1, x + 0.1], [mean, mean], "k-", lw=2)
    ax.set_xlabel("threshold y (peak |x|)")
    ax.set_ylabel("P(Y >= y)")
    ax.set_title("(a) levels of 12 runs to b = 2.5 vs the exact CCDF")
    ax.set_xlim(1.2, 2.6)
    ax.set_ylim(1e-8, 0.2)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    bx.axhline(1.0, color="k", lw=0.8)
    bx.set_xticks(range(len(methods)))
    bx.set_xticklabels([m[0].replace(" ", "\n", 1) for m in methods], fontsize=8)
    bx.set_ylabel("Pf / exact (left: b = 2.1, right: 2.5; bar: mean)")
    bx.set_title("(b) each seed's Pf, N = 1000, p0 = 0.1")
    bx.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
