#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The peer for issue 28: OpenTURNS SubsetSampling on the Au & Beck benchmark.

The benchmark of tests/rare/isee_reference.py (viscous SDOF, w = 7.85 rad/s,
zeta = 0.02, white noise S0 = 1 held over dt = 0.02, RK4, [0, 30] s): the
model is Y(theta) = max_{k=0..N} |x_k| of the exact linear RK4 map over
the 1500 standard normals, evaluated for a whole block at once by NumPy
(an FFT convolution with the impulse response: nearly free), the event
Y >= b. SubsetSampling with p0 = 0.1 (setConditionalProbability) and N =
1000 samples per level = maximumOuterSampling x blockSize.

The block size matters in OpenTURNS 1.20 (SubsetSampling::generatePoints):
state j of a level is moved from state j - Nc (Nc = p0 N chains) as it was
before the block's model call, so a block larger than Nc does not grow
chains: with blockSize = 1000 every state is one move from its seed. The
default here, blockSize = Nc = 100 with 10 outer samplings, is the largest
block that grows true chains of 1 / p0 states (one block = one step of all
chains, the layout computeVarianceGamma assumes). --block picks another.

For each barrier, over the seeds (RandomGenerator.SetSeed): the mean Pf,
the spread (std / mean over the seeds, ddof = 1), the mean reported c.o.v.
(getCoefficientOfVariation), the mean and the least wall time of run()
(the model's share included, interpreter start and import not), the mean number of
model evaluations (counted in the model) and of levels. Exit 77 (skip)
when openturns or numpy cannot be imported.

Usage: python3 tests/rare/openturns_peer.py [--seeds 12] [--block 100]
                                            [--barriers 2.1,2.5] [--runs FILE]
                                            [--trace FILE]
"""
import argparse
import math
import os
import sys
import time

try:
    import numpy as np
    import openturns as ot
except ImportError as exc:  # the peer is optional: skip, as meson reads 77
    print("openturns_peer: skipped (%s)" % exc)
    sys.exit(77)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from isee_reference import N_STEPS, impulse_matrix, rk4_map  # noqa: E402

# ISEE references (tests/rare/isee_reference.py, default seed and 100000
# samples a barrier: c.o.v. 0.39 %, 0.31 %, 0.26 %)
REFERENCE = {1.6: 8.3232e-3, 2.1: 3.4765e-5, 2.5: 1.3194e-7}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=12)
    ap.add_argument("--samples", type=int, default=1000, help="samples per level N")
    ap.add_argument("--p0", type=float, default=0.1)
    ap.add_argument("--block", type=int, default=0, help="block size (0: p0 N)")
    ap.add_argument("--barriers", default="2.1,2.5")
    ap.add_argument("--runs", help="write every run to this CSV file")
    ap.add_argument("--trace", help="write every level (barrier,seed,level,threshold,pf) to this CSV file")
    args = ap.parse_args()
    block = args.block if args.block > 0 else int(round(args.p0 * args.samples))
    if args.samples % block:
        sys.exit("openturns_peer: --block must divide --samples")
    barriers = [float(b) for b in args.barriers.split(",")]

    a, b = rk4_map()
    # x_k = sum_{i<k} h_{k-1-i} theta_i, a causal convolution: by FFT, 10x
    # faster than theta H^T here; zero padding to 4096 >= 2 N - 1 makes it
    # the linear one (it agrees with theta H^T to 2e-15)
    imp = impulse_matrix(a, b)[N_STEPS, ::-1].copy()  # h_0 .. h_{N-1}
    fft_len = 4096
    imp_f = np.fft.rfft(imp, fft_len)
    calls = [0]

    def peak(theta):
        th = np.asarray(theta)
        calls[0] += th.shape[0]
        x = np.fft.irfft(np.fft.rfft(th, fft_len, axis=1) * imp_f, fft_len, axis=1)
        return np.abs(x[:, :N_STEPS]).max(axis=1, keepdims=True)  # x_1 .. x_N; x_0 = 0

    model = ot.PythonFunction(N_STEPS, 1, func_sample=peak)
    # independent standard normals; ot.Normal(1500) makes run() fail with
    # std::bad_alloc in 1.20, so the product of 1500 one-dimensional ones
    inputs = ot.RandomVector(ot.ComposedDistribution([ot.Normal()] * N_STEPS))
    output = ot.CompositeRandomVector(model, inputs)

    print("# OpenTURNS %s SubsetSampling, N = %d per level (%d x block %d), p0 = %g, %d seeds"
          % (ot.__version__, args.samples, args.samples // block, block, args.p0, args.seeds))
    print("%-5s %-11s %-10s %-7s %-8s %-8s %-7s %-7s %-8s %-6s"
          % ("b", "mean_Pf", "reference", "ratio", "spread", "rep_cov", "time_s", "min_s", "evals",
             "levels"))
    runs = open(args.runs, "w") if args.runs else None
    if runs:
        runs.write("barrier,seed,pf,cov,levels,evaluations,time_s\n")
    trace = open(args.trace, "w") if args.trace else None
    if trace:
        trace.write("barrier,seed,level,threshold,pf\n")
    for bar in barriers:
        event = ot.ThresholdEvent(output, ot.GreaterOrEqual(), bar)
        pf, cov, wall, evals, levels = [], [], [], [], []
        for seed in range(1, args.seeds + 1):
            ot.RandomGenerator.SetSeed(seed)
            algo = ot.SubsetSampling(event)
            algo.setConditionalProbability(args.p0)
            algo.setMaximumOuterSampling(args.samples // block)
            algo.setBlockSize(block)
            calls[0] = 0
            t0 = time.perf_counter()
            algo.run()
            wall.append(time.perf_counter() - t0)
            res = algo.getResult()
            pf.append(res.getProbabilityEstimate())
            cov.append(res.getCoefficientOfVariation())
            evals.append(calls[0])
            levels.append(algo.getStepsNumber())
            if trace:  # the running estimate P(Y >= threshold_j), level by level
                for j, (y, p) in enumerate(zip(algo.getThresholdPerStep(),
                                               algo.getProbabilityEstimatePerStep())):
                    trace.write("%g,%d,%d,%.10g,%.6e\n" % (bar, seed, j, y, p))
            if runs:
                runs.write("%g,%d,%.6e,%.4f,%d,%d,%.3f\n"
                           % (bar, seed, pf[-1], cov[-1], levels[-1], evals[-1], wall[-1]))
        pf = np.array(pf)
        mean = pf.mean()
        spread = pf.std(ddof=1) / mean if mean > 0 else math.inf
        ref = REFERENCE.get(bar, math.nan)
        print("%-5g %-11.4e %-10.3e %-7.3f %-8.3f %-8.3f %-7.3f %-7.3f %-8.0f %-6.2f"
              % (bar, mean, ref, mean / ref, spread, np.mean(cov), np.mean(wall), np.min(wall),
                 np.mean(evals), np.mean(levels)))
        sys.stdout.flush()
    for f in (runs, trace):
        if f:
            f.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
