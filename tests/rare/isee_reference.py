#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Independent reference for the Au & Beck first-passage benchmark (issue 28).

The benchmark: x'' + 2 zeta w x' + w^2 x = W(t), w = 7.85 rad/s, zeta = 0.02,
white noise of two-sided PSD S0 = 1 held over each step dt = 0.02 (value
sigma theta_i, sigma = sqrt(2 pi S0 / dt), theta_i iid N(0, 1)), classical
RK4 with the held value at every stage (fd_forcing_create_white), from rest,
t in [0, 30] (N = 1500 steps), Y = max_{k=0..N} |x_k|, Pf(b) = P(Y >= b).

RK4 on z' = M z + e2 u with u constant over the step is exactly the 4th
order Taylor polynomial of the step, so the map is linear and exact:
    z_{k+1} = A z_k + B theta_k,
    A = I + hM + (hM)^2/2 + (hM)^3/6 + (hM)^4/24,
    B = h (I + hM/2 + (hM)^2/6 + (hM)^3/24) [0, sigma]^T,
and x_k = sum_{i<k} g_{k,i} theta_i with g_{k,i} = e1^T A^(k-1-i) B.

Pf is computed by importance sampling with elementary events (ISEE; Au &
Beck 2001, Probabilistic Engineering Mechanics 16(3) 213-222): the failure
domain is the union of E_k = {|x_k| >= b}, P(E_k) = 2 Phi(-b / sigma_k);
draw k with probability P(E_k) / S, S = sum_k P(E_k), then theta from the
standard normal conditioned on E_k (x_k from the normal tail beyond +-b,
the rest from the conditional Gaussian theta = theta0 + g_k (x_k -
g_k.theta0) / |g_k|^2); the estimator is S * mean(1 / #{j : |x_j| >= b}).
It is unbiased and has small variance for a linear map (each term lies in
[S / N, S]). Plain Monte Carlo by the step recursion (not the matrix H the
ISEE uses: an independent path through the map) checks it at b = 1.6
(--mc-barrier: another).

Usage: python3 tests/rare/isee_reference.py [--samples N] [--mc N]
                                            [--mc-barrier B] [--seed S]
Prints the table; deterministic for a given seed. Needs only NumPy.
"""
import argparse
import math
import sys
import time

try:
    import numpy as np
except ImportError as exc:  # exit 77: a skip to meson
    print("%s: skipped (%s)" % (sys.argv[0], exc))
    sys.exit(77)

W = 7.85
ZETA = 0.02
S0 = 1.0
DT = 0.02
T_END = 30.0
N_STEPS = int(round(T_END / DT))  # 1500
BARRIERS = (1.6, 2.1, 2.5)


def rk4_map(w=W, zeta=ZETA, s0=S0, h=DT):
    """A (2x2) and B (2,) of RK4 with the input held over the step."""
    m = np.array([[0.0, 1.0], [-w * w, -2.0 * zeta * w]])
    hm = h * m
    eye = np.eye(2)
    hm2 = hm @ hm
    hm3 = hm2 @ hm
    hm4 = hm3 @ hm
    a = eye + hm + hm2 / 2.0 + hm3 / 6.0 + hm4 / 24.0
    sigma = math.sqrt(2.0 * math.pi * s0 / h)
    b = h * (eye + hm / 2.0 + hm2 / 6.0 + hm3 / 24.0) @ np.array([0.0, sigma])
    return a, b


def impulse_matrix(a, b, n=N_STEPS):
    """H (n+1 x n): x_k = H[k] . theta, H[k, i] = e1^T A^(k-1-i) B for i < k."""
    imp = np.empty(n)
    z = b.copy()
    for j in range(n):
        imp[j] = z[0]
        z = a @ z
    hmat = np.zeros((n + 1, n))
    for k in range(1, n + 1):
        hmat[k, :k] = imp[k - 1::-1]
    return hmat


def norm_sf(x):
    """P(N(0,1) > x), accurate in the far tail (math.erfc)."""
    return 0.5 * math.erfc(x / math.sqrt(2.0))


def norm_isf(p):
    """x with P(N(0,1) > x) = p, by bisection on erfc (closed-form use only)."""
    lo, hi = -40.0, 40.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if norm_sf(mid) > p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def normal_tail(rng, a):
    """|Z| conditioned on Z >= a for a > 0 (Marsaglia's tail method)."""
    out = np.empty(a.shape)
    todo = np.arange(a.size)
    while todo.size:
        aa = a[todo]
        x = np.sqrt(aa * aa - 2.0 * np.log1p(-rng.random(todo.size)))
        ok = rng.random(todo.size) * x < aa
        out[todo[ok]] = x[ok]
        todo = todo[~ok]
    return out


FFT_LEN = 4096  # >= 2 N - 1: the FFT product is the linear convolution


def convolve(imp_f, theta):
    """x = theta H^T (n x N+1) as the causal convolution x_k = sum_{i<k}
    h_{k-1-i} theta_i by FFT (imp_f: rfft of h); 10x faster than the
    product here and equal to it to ~1e-15."""
    n = theta.shape[1]
    x = np.empty((theta.shape[0], n + 1))
    x[:, 0] = 0.0
    x[:, 1:] = np.fft.irfft(np.fft.rfft(theta, FFT_LEN, axis=1) * imp_f, FFT_LEN, axis=1)[:, :n]
    return x


def isee(hmat, cov, barrier, samples, rng, chunk=2000):
    """Pf and its standard error by ISEE."""
    imp_f = np.fft.rfft(hmat[-1, ::-1], FFT_LEN)  # h_0 .. h_{N-1}
    sig = np.sqrt(np.diag(cov))
    pk = np.array([2.0 * norm_sf(barrier / s) if s > 0 else 0.0 for s in sig])
    total = pk.sum()
    prob = pk / total
    terms = np.empty(samples)
    done = 0
    while done < samples:
        n = min(chunk, samples - done)
        k = rng.choice(pk.size, size=n, p=prob)
        theta0 = rng.standard_normal((n, hmat.shape[1]))
        x0 = convolve(imp_f, theta0)
        sign = np.where(rng.random(n) < 0.5, -1.0, 1.0)
        xk = sign * sig[k] * normal_tail(rng, barrier / sig[k])
        # theta = theta0 + g_k c maps to x = x0 + c H g_k = x0 + c cov[k]
        c = (xk - x0[np.arange(n), k]) / cov[k, k]
        x = x0 + c[:, None] * cov[k, :]
        hit = np.abs(x) >= barrier
        hit[np.arange(n), k] = True  # |x_k| >= b by construction (rounding)
        terms[done:done + n] = total / hit.sum(axis=1)
        done += n
    pf = terms.mean()
    se = terms.std(ddof=1) / math.sqrt(samples)
    return pf, se, total


def monte_carlo(a, b, barrier, samples, rng, chunk=20000):
    """Plain Monte Carlo of P(max_k |x_k| >= b) by the step recursion."""
    fails = 0
    done = 0
    while done < samples:
        n = min(chunk, samples - done)
        x = np.zeros(n)
        v = np.zeros(n)
        peak = np.zeros(n)
        for _ in range(N_STEPS):
            th = rng.standard_normal(n)
            x, v = a[0, 0] * x + a[0, 1] * v + b[0] * th, a[1, 0] * x + a[1, 1] * v + b[1] * th
            np.maximum(peak, np.abs(x), out=peak)
        fails += int((peak >= barrier).sum())
        done += n
    pf = fails / samples
    return pf, math.sqrt(pf * (1.0 - pf) / samples), fails


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--samples", type=int, default=100000, help="ISEE samples per barrier")
    ap.add_argument("--mc", type=int, default=1000000, help="plain MC samples at b = 1.6 (0: skip)")
    ap.add_argument("--barriers", default=",".join("%g" % b for b in BARRIERS),
                    help="comma-separated barriers of the table")
    ap.add_argument("--csv", help="also write the table as CSV 'barrier,pf,se' to this file")
    ap.add_argument("--mc-barrier", type=float, default=BARRIERS[0],
                    help="the barrier of the plain MC check (one of the table's)")
    ap.add_argument("--seed", type=int, default=20010416)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)

    a, b = rk4_map()
    hmat = impulse_matrix(a, b)
    cov = hmat @ hmat.T
    # the same variance by the Lyapunov recursion P <- A P A^T + B B^T
    p = np.zeros((2, 2))
    for _ in range(N_STEPS):
        p = a @ p @ a.T + np.outer(b, b)
    sig_n = math.sqrt(cov[N_STEPS, N_STEPS])
    sig_stat = math.sqrt(math.pi * S0 / (2.0 * ZETA * W ** 3))
    print("# Au & Beck benchmark: w = %.2f, zeta = %.2f, S0 = %g, dt = %g, [0, %g] s, N = %d"
          % (W, ZETA, S0, DT, T_END, N_STEPS))
    print("sigma_x(30) exact map   %.10f" % sig_n)
    print("sigma_x(30) Lyapunov    %.10f" % math.sqrt(p[0, 0]))
    print("sigma_x continuous stat %.10f  (ratio map/continuous %.6f)" % (sig_stat, sig_n / sig_stat))
    pf_fixed = 1e-6
    b_fixed = sig_n * norm_isf(pf_fixed / 2.0)
    print("fixed time t = 30: P(|x_N| >= b) = 2 Phi(-b / sigma_N); Pf = 1e-6 at b = %.10f"
          " (b / sigma_N = %.10f; check 2 Phi(-b/sigma_N) = %.6e)"
          % (b_fixed, b_fixed / sig_n, 2.0 * norm_sf(b_fixed / sig_n)))
    print()
    print("%-6s %-13s %-11s %-8s %-11s %-8s" % ("b", "Pf_ISEE", "SE", "cov", "sum P(E_k)", "time_s"))
    results = {}
    for bar in [float(v) for v in args.barriers.split(",")]:
        t0 = time.perf_counter()
        pf, se, total = isee(hmat, cov, bar, args.samples, rng)
        results[bar] = (pf, se)
        print("%-6g %-13.6e %-11.4e %-8.4f %-11.4e %-8.1f"
              % (bar, pf, se, se / pf, total, time.perf_counter() - t0))
    if args.csv:
        with open(args.csv, "w") as out:
            out.write("barrier,pf,se\n")
            for bar, (pf, se) in results.items():
                out.write("%.10g,%.6e,%.4e\n" % (bar, pf, se))
    status = 0
    if args.mc > 0:
        bar = args.mc_barrier
        t0 = time.perf_counter()
        pf, se, fails = monte_carlo(a, b, bar, args.mc, rng)
        if bar not in results:
            results[bar] = isee(hmat, cov, bar, args.samples, rng)[:2]
        ref, rse = results[bar]
        z = (pf - ref) / math.sqrt(se * se + rse * rse)
        print()
        print("plain MC b = %g: %d / %d failures, Pf = %.6e, SE %.4e; (MC - ISEE) / SE = %+.2f  (%.1f s)"
              % (bar, fails, args.mc, pf, se, z, time.perf_counter() - t0))
        if abs(z) > 3.0:
            print("MISMATCH: plain MC and ISEE differ by more than 3 SE")
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
