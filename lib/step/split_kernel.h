/* SPDX-License-Identifier: MIT */
/* Private: a springpot on a split bank over one step of the explicit
 * steppers (RK4 and ETD-RK4 step it alike).
 *
 * Its share of the step's stage forces splits at t_(n-1), the start of the
 * previous step (length hp), for a stage at t_n + c h:
 *   history  sum_j w_j e^(-r_j (hp + c h)) U_j(t_(n-1)), the states one step
 *            back: lags >= hp + c h >= the split lag, where the bank is fitted;
 *   previous int_(t_(n-1))^(t_n) k(t - s) d'(s) ds with the previous step's
 *            d' = q0 + q1 s + q2 s^2 (kept in the state), closed form;
 *   current  int_(t_n)^(t_n + c h) k(t - s) d'(s) ds with d' linear from the
 *            step's rate d'_1 to the stage's rate d'_s (the line RK4's stage
 *            velocity lies on): ((c h)^(1-a) / Gamma(3-a)) ((1-a) d'_1 + d'_s).
 * After the step, U takes the previous step exactly (exponential moments of
 * the quadratic), and the step just taken becomes the new quadratic: d'_1,
 * its slope (the stage-1 acceleration) and the new end rate. The history
 * dot products and the update are the fused passes of bank_kernel.h with
 * coef = [W(0) W(1/2) W(1) W(1) E M0 M1 M2].
 *
 * Orders: the quadratic is O(h^3) per step and the history sums it
 * exactly; the current step's line and the stage velocities (RK4's are
 * O(h^2) each) enter with weight O(h^(1-a)), so the stage forces are
 * O(h^(3-a)) and the response converges at order min(3-a, 4) >= 2 - the
 * measured orders are in docs/accuracy.md. */
#ifndef FD_SPLIT_KERNEL_H
#define FD_SPLIT_KERNEL_H

#include "system_kernel.h"

/* Set the bank's coefficients for a step h after a previous step hp (0: the
 * first step, nothing before it), if not already. */
void fd__split_prepare(fd_sk_bank *bk, double hp, double h);

/* The previous step's part at the three stage times, from its quadratic. */
static inline void fd__split_previous(fd_sk_bank *bk, const double *q)
{
    for (int c = 0; c < 3; ++c)
        bk->prev[c] = bk->moment[3 * c] * q[0] + bk->moment[3 * c + 1] * q[1] +
                      bk->moment[3 * c + 2] * q[2];
}

/* The bank force at stage s = 1..4 from the history dots, the step's rate
 * d1 and the stage's rate ds. */
static inline double fd__split_force(const fd_sk_bank *bk, int s, const double *dots, double d1,
                                     double ds)
{
    if (s == 1)
        return dots[0] + bk->prev[0];
    const int c = s == 4 ? 2 : 1; /* c h = h or h/2 */
    return dots[c] + bk->prev[c] + bk->lambda[c] * (bk->one_minus_a * d1 + ds);
}

/* After the step: U takes the previous step, which the state's quadratic
 * `q` (q[3] its length) then replaces by the step just taken - rate d1 at
 * its start, slope g1 there, d_end at its end. */
void fd__split_finish(fd_simd simd, const fd_sk_bank *bk, double *u, double *q, double h,
                      double d1, double g1, double d_end);

#endif /* FD_SPLIT_KERNEL_H */
