/* SPDX-License-Identifier: MIT */
/* Phi on the uniforms' 53-bit grid and its inverse (normal.h): the map
 * between a spectral load's phases phi_k = 2 pi u_k and standard-normal
 * variables theta_k, u_k = U(theta_k). */
#include <math.h>

#include "normal.h"

#define SQRT1_2 0.70710678118654752440
#define SQRT_2PI 2.50662827463100050242

/* The upper tail 1 - Phi(x) = 0.5 erfc(x / sqrt 2): for x >= 0 it is at
 * most 0.5, where erfc keeps its relative accuracy. */
static double upper_tail(double x)
{
    return 0.5 * erfc(x * SQRT1_2);
}

uint64_t fd__normal_cell(double t)
{
    if (t < 0.0) {
        /* Phi(t) < 0.5: floor(Phi 2^53), exact scaling by a power of 2. */
        return (uint64_t)floor(upper_tail(-t) * 0x1.0p53);
    }
    /* floor((1 - q) 2^53) = 2^53 - ceil(q 2^53), with q's own bits. */
    const uint64_t c = (uint64_t)ceil(upper_tail(t) * 0x1.0p53);
    return c == 0 ? FD_NORMAL_CELLS - 1 : FD_NORMAL_CELLS - c;
}

/* Acklam's rational approximation of -Phi^-1(q) for 0 < q <= 0.5
 * (relative error < 1.2e-9): only the first guess. */
static double tail_guess(double q)
{
    static const double a[6] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                -2.759285104469687e+02, 1.383577518672690e+02,
                                -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[5] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                -1.556989798598866e+02, 6.680131188771972e+01,
                                -1.328068155288572e+01};
    static const double c[6] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                -2.400758277161838e+00, -2.549732539343734e+00,
                                4.374664141464968e+00,  2.938163982698783e+00};
    static const double d[4] = {7.784695709041462e-03, 3.224671290700398e-01,
                                2.445134137142996e+00, 3.754408661907416e+00};
    if (q < 0.02425) {
        const double r = sqrt(-2.0 * log(q));
        return -(((((c[0] * r + c[1]) * r + c[2]) * r + c[3]) * r + c[4]) * r + c[5]) /
               ((((d[0] * r + d[1]) * r + d[2]) * r + d[3]) * r + 1.0);
    }
    const double s = q - 0.5, r = s * s;
    return -(((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * s /
           (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

/* x >= 0 with upper_tail(x) = q for 0 < q <= 0.5, to a few ulps. The
 * smallest q is 2^-54 (x < 8.3), so the density never underflows. */
static double tail_inverse(double q)
{
    double x = tail_guess(q);
    /* Halley on f(x) = upper_tail(x) - q, f' = -phi, f'' = x phi: cubic
     * convergence, two steps from 1e-9 reach rounding; a few more cost
     * nothing and cover any guess. */
    for (int it = 0; it < 6; ++it) {
        const double phi = exp(-0.5 * x * x) / SQRT_2PI;
        const double dx = (upper_tail(x) - q) / phi;
        const double step = dx / (1.0 - 0.5 * x * dx);
        x += step;
        if (!(fabs(step) > 1e-17 * (1.0 + x)))
            break;
    }
    return x > 0.0 ? x : 0.0;
}

double fd__normal_cell_inverse(uint64_t j)
{
    /* Aim at the middle of the cell: (j + 1/2) 2^-53 from the smaller
     * tail, exact in a double on either side. */
    const int lower = j < FD_NORMAL_CELLS / 2;
    const double half = lower ? ((double)j + 0.5) * 0x1.0p-53
                              : ((double)(FD_NORMAL_CELLS - j) - 0.5) * 0x1.0p-53;
    double t = tail_inverse(half);
    if (lower)
        t = -t;
    /* The computed CDF is the judge: step by single ulps into cell j. A
     * cell spans at least two doubles (the narrowest, just above t = 1,
     * 2^-53 / (phi(1) 2^-52) ~ 2.07 of them), and the guess is within a few. */
    for (int it = 0; it < 256; ++it) {
        const uint64_t c = fd__normal_cell(t);
        if (c == j)
            break;
        t = nextafter(t, c < j ? INFINITY : -INFINITY);
    }
    return t;
}
