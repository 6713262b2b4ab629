/* SPDX-License-Identifier: MIT */
#include "bank_kernel.h"

#include <math.h>

#include "../core/caputo.h"

/* The two passes, written once and compiled per instruction set. Lane l of
 * each dot product accumulates the states j = l (mod 8) and the lanes are
 * added in one fixed tree, so the AVX2 and AVX-512 builds (both with FMA)
 * give the same bits; the generic build (no FMA) rounds differently. */
#define LANES 8

#define FD_BANK_PASSES(SUFFIX, ATTR, MULADD)                                                    \
    ATTR static void bank_dots_##SUFFIX(size_t n, const double *restrict u,                   \
                                        const double *restrict coef, double dots[4])           \
    {                                                                                          \
        const double *restrict w1 = coef, *restrict w2 = coef + n, *restrict w3 = coef + 2 * n, \
                               *restrict w4 = coef + 3 * n;                                    \
        double a1[LANES] = {0}, a2[LANES] = {0}, a3[LANES] = {0}, a4[LANES] = {0};             \
        size_t j = 0;                                                                          \
        for (; j + LANES <= n; j += LANES)                                                     \
            for (size_t l = 0; l < LANES; ++l) {                                               \
                a1[l] = MULADD(w1[j + l], u[j + l], a1[l]);                                    \
                a2[l] = MULADD(w2[j + l], u[j + l], a2[l]);                                    \
                a3[l] = MULADD(w3[j + l], u[j + l], a3[l]);                                    \
                a4[l] = MULADD(w4[j + l], u[j + l], a4[l]);                                    \
            }                                                                                  \
        for (size_t l = 0; j + l < n; ++l) {                                                   \
            a1[l] = MULADD(w1[j + l], u[j + l], a1[l]);                                        \
            a2[l] = MULADD(w2[j + l], u[j + l], a2[l]);                                        \
            a3[l] = MULADD(w3[j + l], u[j + l], a3[l]);                                        \
            a4[l] = MULADD(w4[j + l], u[j + l], a4[l]);                                        \
        }                                                                                      \
        double *acc[4] = {a1, a2, a3, a4};                                                     \
        for (int s = 0; s < 4; ++s) {                                                          \
            const double *a = acc[s];                                                          \
            dots[s] = ((a[0] + a[4]) + (a[2] + a[6])) + ((a[1] + a[5]) + (a[3] + a[7]));       \
        }                                                                                      \
    }                                                                                          \
    ATTR static void bank_update_##SUFFIX(size_t n, double *restrict u,                       \
                                          const double *restrict coef, double v, double v2,    \
                                          double v3, double last)                              \
    {                                                                                          \
        const double *restrict r = coef + 4 * n, *restrict b1 = coef + 5 * n,                  \
                               *restrict b2 = coef + 6 * n, *restrict b3 = coef + 7 * n;       \
        for (size_t j = 0; j < n; ++j) {                                                       \
            double acc = MULADD(b3[j], v3, last);                                              \
            acc = MULADD(b2[j], v2, acc);                                                      \
            acc = MULADD(b1[j], v, acc);                                                       \
            u[j] = MULADD(r[j], u[j], acc);                                                    \
        }                                                                                      \
    }

FD_SIMD_KERNELS(FD_BANK_PASSES)

void fd__bank_dots(fd_simd simd, size_t n, const double *u, const double *coef, double dots[4])
{
    FD_SIMD_CALL(simd, bank_dots, n, u, coef, dots);
}

void fd__bank_update(fd_simd simd, size_t n, double *u, const double *coef, double s1,
                     double s2, double s3, double c)
{
    FD_SIMD_CALL(simd, bank_update, n, u, coef, s1, s2, s3, c);
}

/* RK4's stage polynomials for step h (see the header): with z = r h,
 *   U2 = (1 - z/2) u + (h/2) d'_1
 *   U3 = p3 u + (h/2) d'_2 - (r h^2/4) d'_1,                     p3 = 1 - z/2 + z^2/4
 *   U4 = p4 u + h d'_3 - (r h^2/2) d'_2 + (r^2 h^3/4) d'_1,      p4 = 1 - z p3
 *   u+ = R u + (h/6) [p4 d'_1 + (2 - z + z^2/2) d'_2 + (2 - z) d'_3 + d'_4],
 *   R = 1 - z + z^2/2 - z^3/6 + z^4/24. */
void fd__bank_rk4_coefficients(size_t n, const double *rate, const double *weight, double h,
                               double *c, double sum[3])
{
    double sw = 0.0, swr = 0.0, swr2 = 0.0;
    for (size_t j = 0; j < n; ++j) {
        const double w = weight[j], r = rate[j], z = r * h;
        const double p3 = 1.0 - 0.5 * z + 0.25 * z * z, p4 = 1.0 - z * p3;
        c[j] = w;
        c[n + j] = w * (1.0 - 0.5 * z);
        c[2 * n + j] = w * p3;
        c[3 * n + j] = w * p4;
        c[4 * n + j] = 1.0 - z * (1.0 - z * (0.5 - z * (1.0 / 6.0 - z / 24.0)));
        c[5 * n + j] = h / 6.0 * p4;
        c[6 * n + j] = h / 6.0 * (2.0 - z + 0.5 * z * z);
        c[7 * n + j] = h / 6.0 * (2.0 - z);
        sw += w;
        swr += w * r;
        swr2 += w * r * r;
    }
    sum[0] = sw;
    sum[1] = swr;
    sum[2] = swr2;
}

void fd__bank_etd4_coefficients(size_t n, const double *rate, const double *weight, double h,
                                double *etd, double *c, double sum[2])
{
    double *E = etd, *E2 = etd + n, *Q = etd + 2 * n, *f1 = etd + 3 * n, *f2 = etd + 4 * n,
           *f3 = etd + 5 * n;
    for (size_t j = 0; j < n; ++j) {
        const double z = -rate[j] * h;
        double p1, p2, p3, q1, q2, q3;
        fd__phi123(z, &p1, &p2, &p3);
        fd__phi123(0.5 * z, &q1, &q2, &q3);
        E[j] = exp(z);
        E2[j] = exp(0.5 * z);
        Q[j] = 0.5 * h * q1;
        f1[j] = h * (p1 - 3.0 * p2 + 4.0 * p3);
        f2[j] = h * (p2 - 2.0 * p3);
        f3[j] = h * (-p2 + 4.0 * p3);
    }
    double sum_wq = 0.0, sum_weq = 0.0;
    for (size_t j = 0; j < n; ++j) {
        const double w = weight[j];
        c[j] = w;
        c[n + j] = w * E2[j];
        c[2 * n + j] = w * E[j];
        c[3 * n + j] = 0.0;
        c[4 * n + j] = E[j];
        c[5 * n + j] = f1[j];
        c[6 * n + j] = 2.0 * f2[j];
        c[7 * n + j] = f3[j];
        sum_wq += w * Q[j];
        sum_weq += w * (E2[j] * Q[j] - Q[j]);
    }
    sum[0] = sum_wq;
    sum[1] = sum_weq;
}
