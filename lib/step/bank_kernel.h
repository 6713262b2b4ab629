/* SPDX-License-Identifier: MIT */
/* Private: one Maxwell bank over one step of RK4 or ETD-RK4, fused.
 *
 * Each state obeys u_j' = d' - r_j u_j: linear, diagonal, driven only by
 * the deformation rate d' of its springpot. Over one RK4 step its four stage
 * values are exact polynomials in r_j h applied to u_j, plus the stage
 * rates (d'_1 .. d'_4) times polynomials too. So the four bank forces
 * S_s = sum_j w_j U_s,j are dot products of the *same* u with four
 * precomputed weight vectors, plus scalar corrections in the stage rates,
 * and the new u is
 *     u_j <- R_j u_j + B1_j d'_1 + B2_j d'_2 + B3_j d'_3 + (h/6) d'_4,
 * R the RK4 stability polynomial. Identical to classic RK4 in exact
 * arithmetic (derivation: docs/performance.md), 8 FMAs per state instead
 * of ~16, in two vectorised passes over contiguous arrays. ETD-RK4 has the
 * same shape with exponential coefficients (system_kernel.c). */
#ifndef FD_BANK_KERNEL_H
#define FD_BANK_KERNEL_H

#include <stddef.h>

#include "../core/simd.h"

/* Fused coefficient doubles a bank of n states needs. */
#define FD_BANK_COEFS(n) (8 * (n))
/* ETD-RK4's stage-by-stage coefficients E, E2, Q, f1, f2, f3. */
#define FD_BANK_ETD_COEFS(n) (6 * (n))

/* The two vector passes, for any one-step map of this shape. coef =
 * [W1 W2 W3 W4 R B1 B2 B3], n each:
 *   dots[s] = sum_j W_s,j u_j;
 *   u_j <- R_j u_j + B1_j s1 + B2_j s2 + B3_j s3 + c. */
void fd__bank_dots(fd_simd simd, size_t n, const double *u, const double *coef,
                   double dots[4]);
void fd__bank_update(fd_simd simd, size_t n, double *u, const double *coef, double s1,
                     double s2, double s3, double c);

/* RK4's fused coefficients for step h, and sum[] = (sum w, sum w r,
 * sum w r^2). */
void fd__bank_rk4_coefficients(size_t n, const double *rate, const double *weight, double h,
                               double *coef, double sum[3]);

/* ETD-RK4's coefficients for step h: etd = [E E2 Q f1 f2 f3], the fused
 * [w, w E2, w E, 0, E, f1, 2 f2, f3], and sum[] = (sum w Q,
 * sum w (E2 Q - Q)). */
void fd__bank_etd4_coefficients(size_t n, const double *rate, const double *weight, double h,
                                double *etd, double *coef, double sum[2]);

#endif /* FD_BANK_KERNEL_H */
