/* SPDX-License-Identifier: MIT */
/* The Duffing shape - one DOF, a springpot and a spring to the ground -
 * stepped by scalar code that performs the general kernel's operations in
 * the same order (system_kernel.c), so both give the same bits. */
#include "bank_kernel.h"
#include "split_kernel.h"
#include "system_kernel.h"

/* x'' of the one DOF for the bank force S: accelerations()'s operations. */
static inline double duffing_accel(const fd_syskernel *k, double w, double x, double v, double S)
{
    const fd_sk_bank *bk = &k->bank[0];
    double acc = k->load_p[0] * w;
    acc -= bk->c * (S + bk->k_elastic * (x - bk->d0) + bk->k_viscous * v);
    acc -= (k->spring_k + k->spring_e3 * x * x) * x;
    return acc / k->mass[0];
}

void fd__duffing_rk4(fd_syskernel *k, double h, const double w[3], double *z)
{
    const fd_sk_bank *bk = &k->bank[0];
    double *u = z + 2, d[4];
    fd__bank_dots(k->simd, bk->n, u, bk->coef, d);
    const double x = z[0], v = z[1], half = 0.5 * h, *sum = bk->sum;
    const double a1 = duffing_accel(k, w[0], x, v, d[0]);
    const double x2 = x + half * v, v2 = v + half * a1;
    const double a2 = duffing_accel(k, w[1], x2, v2, d[1] + half * v * sum[0]);
    const double x3 = x + half * v2, v3 = v + half * a2;
    const double a3 = duffing_accel(k, w[1], x3, v3,
                                    d[2] + half * v2 * sum[0] - 0.25 * h * h * v * sum[1]);
    const double x4 = x + h * v3, v4 = v + h * a3;
    const double s4 = d[3] + h * v3 * sum[0] - half * h * v2 * sum[1] +
                      0.25 * h * h * h * v * sum[2];
    const double a4 = duffing_accel(k, w[2], x4, v4, s4);
    const double sixth = h / 6.0;
    fd__bank_update(k->simd, bk->n, u, bk->coef, v, v2, v3, sixth * v4);
    z[0] = x + sixth * (v + 2.0 * (v2 + v3) + v4);
    z[1] = v + sixth * (a1 + 2.0 * (a2 + a3) + a4);
}

void fd__duffing_etd4(fd_syskernel *k, double h, const double w[3], double *z)
{
    const fd_sk_bank *bk = &k->bank[0];
    double *u = z + 2, d[4];
    fd__bank_dots(k->simd, bk->n, u, bk->coef, d);
    const double x = z[0], v = z[1], half = 0.5 * h, *sum = bk->sum;
    const double acc_u = duffing_accel(k, w[0], x, v, d[0]);
    const double xa = x + half * v, va = v + half * acc_u;
    const double acc_a = duffing_accel(k, w[1], xa, va, d[1] + v * sum[0]);
    const double xb = x + half * va, vb = v + half * acc_a;
    const double acc_b = duffing_accel(k, w[1], xb, vb, d[1] + va * sum[0]);
    const double xc = x + h * vb, vc = v + h * acc_b;
    const double acc_c = duffing_accel(k, w[2], xc, vc, d[2] + v * sum[1] + 2.0 * vb * sum[0]);
    const double sixth = h / 6.0;
    z[0] = x + sixth * (v + 2.0 * (va + vb) + vc);
    z[1] = v + sixth * (acc_u + 2.0 * (acc_a + acc_b) + acc_c);
    fd__bank_update(k->simd, bk->n, u, bk->coef, v, va + vb, vc, 0.0);
}

void fd__duffing_split(fd_syskernel *k, double h, const double w[3], double *z)
{
    fd_sk_bank *bk = &k->bank[0];
    double *u = z + 2, *q = u + bk->n, d[4];
    fd__split_previous(bk, q);
    fd__bank_dots(k->simd, bk->n, u, bk->coef, d);
    const double x = z[0], v = z[1], half = 0.5 * h;
    const double a1 = duffing_accel(k, w[0], x, v, fd__split_force(bk, 1, d, 0.0, 0.0));
    const double x2 = x + half * v, v2 = v + half * a1;
    const double a2 = duffing_accel(k, w[1], x2, v2, fd__split_force(bk, 2, d, v, v2));
    const double x3 = x + half * v2, v3 = v + half * a2;
    const double a3 = duffing_accel(k, w[1], x3, v3, fd__split_force(bk, 3, d, v, v3));
    const double x4 = x + h * v3, v4 = v + h * a3;
    const double a4 = duffing_accel(k, w[2], x4, v4, fd__split_force(bk, 4, d, v, v4));
    const double sixth = h / 6.0;
    z[0] = x + sixth * (v + 2.0 * (v2 + v3) + v4);
    z[1] = v + sixth * (a1 + 2.0 * (a2 + a3) + a4);
    fd__split_finish(k->simd, bk, u, q, h, v, a1, z[1]);
}
