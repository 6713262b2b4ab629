/* SPDX-License-Identifier: MIT */
/* Private: RK4 on the Duffing + Maxwell-bank system, fused.
 *
 * Each state obeys u_j' = v - r_j u_j: linear, diagonal, driven only by the
 * velocity. Over one RK4 step its four stage values are exact polynomials in
 * r_j h applied to u_j, plus the stage velocities (v, V2, V3, V4) times
 * polynomials too. So the four bank forces S_s = sum_j w_j U_s,j are dot
 * products of the *same* u with four precomputed weight vectors, plus
 * scalar corrections in the stage velocities, and the new u is
 *     u_j <- R_j u_j + B1_j v + B2_j V2 + B3_j V3 + (h/6) V4,
 * R the RK4 stability polynomial. Identical to classic RK4 in exact
 * arithmetic (derivation: docs/performance.md), 8 FMAs per state instead
 * of ~16, in two vectorised passes over contiguous arrays. */
#ifndef FD_BANK_KERNEL_H
#define FD_BANK_KERNEL_H

#include <stddef.h>

#include "../core/simd.h"
#include "../model/duffing_impl.h"

/* Number of coefficient doubles a bank of n states needs. */
#define FD_BANK_RK4_COEFS(n) (8 * (n))

typedef struct fd_bank_rk4 {
    size_t n;
    fd_simd simd;
    double h;     /* the coefficients are for this step; 0: none yet */
    double *coef; /* 8 arrays of n: W1..W4 (stage dot products), R, B1..B3 */
    double sw, swr, swr2; /* sum w, sum w r, sum w r^2 */
} fd_bank_rk4;

/* The two vector passes, for any one-step map of this shape (RK4 here,
 * ETD-RK4 in etd4.c). coef = [W1 W2 W3 W4 R B1 B2 B3], n each:
 *   dots[s] = sum_j W_s,j u_j;
 *   u_j <- R_j u_j + B1_j s1 + B2_j s2 + B3_j s3 + c. */
void fd__bank_dots(fd_simd simd, size_t n, const double *u, const double *coef,
                   double dots[4]);
void fd__bank_update(fd_simd simd, size_t n, double *u, const double *coef, double s1,
                     double s2, double s3, double c);

/* x'' at a stage whose bank force sum_j w_j U_j is S (fd__bank_accel's
 * expression, with the sum given). */
double fd__bank_stage_accel(const fd_bank_system *sys, double load, double x, double v,
                            double S);

/* `coef` holds FD_BANK_RK4_COEFS(n) doubles owned by the caller. */
void fd__bank_rk4_init(fd_bank_rk4 *k, size_t n, double *coef);

/* One RK4 step of z = [x, v, u_1..u_n] under the scaled loads at t, t + h/2,
 * t + h. */
void fd__bank_rk4_step(fd_bank_rk4 *k, const fd_bank_system *sys, const double load[3],
                       double h, double *z);

#endif /* FD_BANK_KERNEL_H */
