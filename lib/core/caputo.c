/* SPDX-License-Identifier: MIT */
#include "caputo.h"

#include <math.h>

void fd__phi123(double z, double *p1, double *p2, double *p3)
{
    if (fabs(z) < 1.0) {
        /* phi_k(z) = sum_n z^n / (n + k)!; 20 terms give < 1e-19 at |z| < 1. */
        double s1 = 0.0, s2 = 0.0, s3 = 0.0;
        double term1 = 1.0, term2 = 0.5, term3 = 1.0 / 6.0; /* z^0 / k! */
        for (int n = 0; n < 20; ++n) {
            s1 += term1;
            s2 += term2;
            s3 += term3;
            term1 *= z / (double)(n + 2);
            term2 *= z / (double)(n + 3);
            term3 *= z / (double)(n + 4);
        }
        *p1 = s1;
        *p2 = s2;
        *p3 = s3;
        return;
    }
    /* phi_{k+1} = (phi_k - 1/k!) / z from phi_0 = e^z: for |z| >= 1 the
     * subtractions lose at most a few bits. */
    *p1 = expm1(z) / z;
    *p2 = (*p1 - 1.0) / z;
    *p3 = (*p2 - 0.5) / z;
}

void fd__caputo_moments(double a, double len, double lag, size_t degree, double *I)
{
    /* int_0^x k(u) (x - u)^i du = i! x^(i+1-a) / Gamma(i+2-a). With
     * L = len + lag and (L - u)^m = sum_i C(m,i) len^(m-i) (lag - u)^i,
     *   I[m] = m! L^(m+1-a) / Gamma(m+2-a)
     *          - sum_i C(m,i) len^(m-i) i! lag^(i+1-a) / Gamma(i+2-a).
     * The two parts differ by a factor (L / lag)^(1-a) at least, so for the
     * lags used (lag <= len) the subtraction loses under two digits. */
    const double L = len + lag;
    double g[4], fact[4] = {1.0, 1.0, 2.0, 6.0};
    for (size_t i = 0; i <= degree; ++i)
        g[i] = fact[i] / tgamma((double)i + 2.0 - a);
    for (size_t m = 0; m <= degree; ++m) {
        if (!(len > 0.0)) {
            I[m] = 0.0;
            continue;
        }
        double value = g[m] * pow(L, (double)m + 1.0 - a);
        if (lag > 0.0) {
            double binom = 1.0;
            for (size_t i = 0; i <= m; ++i) {
                value -= binom * pow(len, (double)(m - i)) * g[i] *
                         pow(lag, (double)i + 1.0 - a);
                binom = binom * (double)(m - i) / (double)(i + 1);
            }
        }
        I[m] = value;
    }
}

void fd__exp_moments(double r, double len, double M[3])
{
    /* int_0^len e^(-r (len - s)) s^m ds = m! len^(m+1) phi_(m+1)(-r len). */
    double p1, p2, p3;
    fd__phi123(-r * len, &p1, &p2, &p3);
    M[0] = len * p1;
    M[1] = len * len * p2;
    M[2] = 2.0 * len * len * len * p3;
}
