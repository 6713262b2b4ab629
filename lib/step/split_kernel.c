/* SPDX-License-Identifier: MIT */
#include "split_kernel.h"

#include <math.h>

#include "../core/caputo.h"
#include "bank_kernel.h"

void fd__split_prepare(fd_sk_bank *bk, double hp, double h)
{
    if (bk->hp == hp && bk->h == h)
        return;
    const size_t n = bk->n;
    double *c = bk->coef;
    for (size_t j = 0; j < n; ++j) {
        const double r = bk->rate[j], w = bk->weight[j];
        double M[3];
        fd__exp_moments(r, hp, M);
        c[j] = w * exp(-r * hp);
        c[n + j] = w * exp(-r * (hp + 0.5 * h));
        c[2 * n + j] = w * exp(-r * (hp + h));
        c[3 * n + j] = c[2 * n + j];
        c[4 * n + j] = exp(-r * hp);
        c[5 * n + j] = M[0];
        c[6 * n + j] = M[1];
        c[7 * n + j] = M[2];
    }
    const double a = bk->alpha, lags[3] = {0.0, 0.5 * h, h};
    for (int s = 0; s < 3; ++s) {
        fd__caputo_moments(a, hp, lags[s], 2, bk->moment + 3 * s);
        bk->lambda[s] = pow(lags[s], 1.0 - a) / tgamma(3.0 - a);
    }
    bk->one_minus_a = 1.0 - a;
    bk->hp = hp;
    bk->h = h;
}

void fd__split_finish(fd_simd simd, const fd_sk_bank *bk, double *u, double *q, double h,
                      double d1, double g1, double d_end)
{
    fd__bank_update(simd, bk->n, u, bk->coef, q[0], q[1], q[2], 0.0);
    q[0] = d1;
    q[1] = g1;
    q[2] = (d_end - d1 - h * g1) / (h * h);
    q[3] = h;
}
