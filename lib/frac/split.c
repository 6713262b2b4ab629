/* SPDX-License-Identifier: MIT */
/* Split Maxwell banks: the frequency response of their continuous model,
 * the exact kernel k(t) = t^(-a)/Gamma(1-a) below the split lag and the
 * bank's exponentials beyond it,
 *     G(w) = k_e + i w [ int_0^lag k(t) e^(-i w t) dt
 *                        + sum_j w_j e^(-(r_j + i w) lag) / (r_j + i w) ],
 * which tends to (i w)^a as the bank's kernel error goes to 0. */
#include <complex.h>
#include <math.h>

#include "../core/constants.h"
#include "frac_impl.h"

/* int_0^x s^(-a) e^(-i s) ds. */
static double complex lower_integral(double a, double x)
{
    if (x <= 8.0) {
        /* sum_m (-i x)^m / (m! (m + 1 - a)) x^(1-a): terms peak at
         * 8^8/8! ~ 400, so the sum keeps ~13 digits. */
        double complex sum = 0.0, term = 1.0; /* (-i x)^m / m! */
        for (int m = 0; m < 120; ++m) {
            const double complex add = term / ((double)m + 1.0 - a);
            sum += add;
            if (cabs(add) < 1e-18 * cabs(sum))
                break;
            term *= -I * x / (double)(m + 1);
        }
        return sum * pow(x, 1.0 - a);
    }
    /* The whole integral is Gamma(1-a) e^(-i pi (1-a)/2); the part beyond
     * x, on the ray s = x - i y, is -i e^(-i x) int_0^inf (x - i y)^(-a)
     * e^(-y) dy, a smooth integrand: 8-point Gauss-Legendre on unit panels
     * of [0, 45] (e^-45 ~ 3e-20), error far below 1e-15. */
    static const double node[4] = {0.1834346424956498, 0.5255324099163290,
                                   0.7966664774136267, 0.9602898564975363};
    static const double weight[4] = {0.3626837833783620, 0.3137066458778873,
                                     0.2223810344533745, 0.1012285362903763};
    double complex acc = 0.0;
    for (int panel = 0; panel < 45; ++panel)
        for (int k = 0; k < 8; ++k) {
            const double y = (double)panel + 0.5 + 0.5 * (k < 4 ? -node[k] : node[k - 4]);
            acc += 0.5 * weight[k % 4] * cpow(x - I * y, -a) * exp(-y);
        }
    const double complex beyond = -I * cexp(-I * x) * acc;
    return tgamma(1.0 - a) * cexp(-I * FD_PI * (1.0 - a) / 2.0) - beyond;
}

void fd__split_response(const fd_frac *op, double omega, double *re, double *im)
{
    const fd_maxwell *mw = &op->b.mw;
    const double a = op->alpha, lag = mw->split_lag;
    double complex local;
    if (omega > 0.0)
        local = pow(omega, a - 1.0) * lower_integral(a, omega * lag) / tgamma(1.0 - a);
    else
        local = pow(lag, 1.0 - a) / tgamma(2.0 - a);
    double complex history = 0.0;
    for (size_t j = 0; j < mw->n; ++j) {
        const double complex s = mw->rate[j] + I * omega;
        history += mw->weight[j] * cexp(-s * lag) / s;
    }
    const double complex G = mw->k_elastic + I * omega * (local + history);
    *re = creal(G);
    *im = cimag(G);
}
