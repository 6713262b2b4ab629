/* SPDX-License-Identifier: MIT */
/**
 * @file frac.h
 * @brief The Caputo fractional derivative operator D^a, 0 < a < 1.
 *
 *     (D^a x)(t) = 1/Gamma(1-a) * integral_0^t x'(tau) (t - tau)^(-a) dtau
 *
 * One handle type, two backends:
 *
 * - **Maxwell bank** (change of variable z = y^2 (t - tau)): D^a x is the
 *   integral over y > 0 of mu_a y^(2a-1) u_y(t), where each "Maxwell state"
 *   obeys u_y' = x' - y^2 u_y, u_y(0) = 0, and mu_a = 2 sin(a pi) / pi.
 *   A quadrature in y with nodes y_j and weights dy_j turns D^a into a finite
 *   sum of ordinary first-order states:
 *       D^a x ~= sum_j w_j u_j,   w_j = mu_a dy_j y_j^(2a-1),
 *       u_j'  = x' - r_j u_j,     r_j = y_j^2.
 *   Memory and cost per step are O(n) whatever the history length.
 *
 * - **Grunwald-Letnikov (GL)**: on a uniform grid t_i = i dt,
 *       D^a x(t_i) ~= dt^(-a) sum_{k=0..i} g_k (x_{i-k} - x_0),
 *       g_0 = 1, g_k = g_{k-1} (k - a - 1) / k.
 *   Subtracting x_0 makes it the Caputo derivative (for x_0 = 0 it is the
 *   Riemann-Liouville series of the seed paper, eq. 6). First order in dt;
 *   cost per step grows with the history, O(N^2) for N samples.
 *
 * Two ways to use either backend on sampled data:
 * - **streaming**: fd_frac_stream_begin(dt, x_0), then fd_frac_stream_push()
 *   with each next sample, which returns D^a at that sample's time;
 * - **bulk**: fd_frac_apply() on a whole uniformly sampled signal.
 * The Maxwell backend treats the samples as a piecewise-linear signal and
 * advances every state by its exact exponential update over each step, so
 * stiff nodes (r_j dt >> 1) are safe.
 *
 * Handles are independent: functions taking a `const fd_frac *` may run
 * concurrently on one handle; the others need exclusive access.
 * Every function leaves its outputs and the handle unchanged when it returns
 * an error.
 */
#ifndef FRACDAMP_FRAC_H
#define FRACDAMP_FRAC_H

#include <stddef.h>

#include "alloc.h"
#include "export.h"
#include "status.h"

FD_BEGIN_DECLS

/** Opaque fractional-derivative operator. */
typedef struct fd_frac fd_frac;

/** The backend behind an fd_frac handle. Values only grow. */
typedef enum fd_frac_backend {
    FD_FRAC_MAXWELL = 1, /**< Maxwell bank of first-order states */
    FD_FRAC_GL = 2       /**< Grunwald-Letnikov series over the history */
} fd_frac_backend;

/** Named Maxwell-bank grids. Values only grow. */
typedef enum fd_frac_grid {
    /**
     * The seed paper's grid (its section 3): y in [0, 0.05] in 200 equal
     * steps and [0.05, 20] in 100, right-endpoint rule, n = 300 states.
     * Kept to reproduce the paper; it is coarse where the integrand lives and
     * cuts y at 20, so D^a is biased by several percent (see docs/).
     */
    FD_FRAC_GRID_PAPER = 1
} fd_frac_grid;

/** Largest number of Maxwell states a bank may have (larger requests give FD_ESIZE). */
#define FD_FRAC_MAX_STATES ((size_t)1 << 24)

/**
 * Maxwell bank from segments of y, the seed paper's rule (eq. 22): segment s
 * covers [y_lo[s], y_hi[s]] with count[s] equal steps dy = (y_hi - y_lo) /
 * count, nodes y = y_lo + j dy for j = 1..count (right endpoints), weight dy.
 * @param alpha   order, 0 < alpha < 1
 * @param nseg    number of segments, >= 1
 * @return FD_OK; FD_ENULL (a pointer is NULL); FD_ENOTFINITE (alpha or a
 *         bound is NaN/inf); FD_EDOMAIN (alpha outside (0, 1), y_lo < 0,
 *         y_hi <= y_lo); FD_ESIZE (nseg or a count is 0, or the total exceeds
 *         FD_FRAC_MAX_STATES); FD_ENOMEM.
 */
FD_API fd_status fd_frac_create_maxwell_segments(fd_frac **out, double alpha, size_t nseg,
                                                 const double *y_lo, const double *y_hi,
                                                 const size_t *count,
                                                 const fd_allocator *alloc);

/**
 * Maxwell bank from arbitrary quadrature nodes y[j] > 0 and weights
 * dy[j] > 0 in the variable y (the bank's weight is then
 * mu_a dy[j] y[j]^(2a-1)). The arrays are copied.
 * @return as fd_frac_create_maxwell_segments; FD_EDOMAIN for y or dy <= 0.
 */
FD_API fd_status fd_frac_create_maxwell_nodes(fd_frac **out, double alpha, size_t n,
                                              const double *y, const double *dy,
                                              const fd_allocator *alloc);

/**
 * Maxwell bank of `n` >= 2 nodes equally spaced in ln y on [y_min, y_max]
 * (trapezoid rule in ln y, where the integrand is smooth), with the analytic
 * tails of fd_frac_maxwell_set_tails() at y_min and y_max already set.
 * A stepper that integrates the states explicitly (RK4) needs
 * y_max^2 dt <= ~2.78; the exact updates of the stream and bulk calls do not.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (alpha outside (0, 1),
 *         y_min <= 0, y_max <= y_min); FD_ESIZE (n < 2 or too large); FD_ENOMEM.
 */
FD_API fd_status fd_frac_create_maxwell_log(fd_frac **out, double alpha, size_t n, double y_min,
                                            double y_max, const fd_allocator *alloc);

/** Most states a compact bank may have. */
#define FD_FRAC_COMPACT_MAX_STATES 64
/** Orders and tolerances a compact bank is built for. */
#define FD_FRAC_COMPACT_MIN_ALPHA 0.02
#define FD_FRAC_COMPACT_MAX_ALPHA 0.98
#define FD_FRAC_COMPACT_MIN_TOL 1e-10

/**
 * Compact Maxwell bank: the fewest exponentials (found by a deterministic
 * search) whose kernel sum_j w_j e^(-r_j t) matches t^(-a)/Gamma(1-a) to a
 * relative error <= tol at every t in [dt, horizon] (checked on 4000
 * log-spaced points; fd_frac_maxwell_kernel_error measures it). Trapezoid
 * rule in ln r with analytic weights, the slow states merged into a few by a
 * Gauss rule of their moments (positive weights: the damping stays
 * passive), the fast ones folded into the viscous tail. Measured for
 * horizon / dt = 1e5: 14-19 states at 1e-4, 19-28 at 1e-6, 26-34 at 1e-8
 * over a in [0.05, 0.95] (docs/accuracy.md). Its fastest states have
 * r dt ~ 6-22: step it with ETD-RK4 (fd_etd4; fd_driver does so).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (alpha outside
 *         [0.02, 0.98], dt <= 0, horizon <= dt, tol outside [1e-10, 1));
 *         FD_ESIZE (horizon / dt > 1e9, or tol needs more than
 *         FD_FRAC_COMPACT_MAX_STATES states); FD_ENOMEM.
 */
FD_API fd_status fd_frac_create_maxwell_compact(fd_frac **out, double alpha, double dt,
                                                double horizon, double tol,
                                                const fd_allocator *alloc);

/**
 * Split compact bank (since 1.1): the convergent form of the compact bank.
 * The same fitted exponentials as fd_frac_create_maxwell_compact(), but
 * they carry only the history older than one step - lags >= dt, where the
 * fit holds - while the last step's share of D^a is integrated exactly,
 * with the true kernel t^(-a)/Gamma(1-a) against a polynomial of x' over
 * that step (product integration); there is no viscous tail. The states are
 * advanced by exact exponential updates, so no state limits the step.
 * Accuracy: the stream and bulk calls follow the L1-2 scheme (x' from the
 * parabola through the last three samples, error O(dt^(3-a))); fd_rk4 and
 * fd_etd4 (which step a split bank the same way) reach order >= 2 in dt
 * for the response (docs/accuracy.md). Stream and bulk steps must be
 * >= dt, and so must the steppers' (FD_EDOMAIN otherwise).
 * A model on a split bank has 4 more states per springpot than the bank's
 * n: fd_duffing_state_size() and fd_system_state_size() count them.
 * @return as fd_frac_create_maxwell_compact().
 */
FD_API fd_status fd_frac_create_maxwell_split(fd_frac **out, double alpha, double dt,
                                              double horizon, double tol,
                                              const fd_allocator *alloc);

/**
 * The split lag of a Maxwell bank (since 1.1): the step its exponentials
 * begin after (fd_frac_create_maxwell_split), or 0 for a classic bank.
 * @return FD_OK; FD_ENULL; FD_EBACKEND.
 */
FD_API fd_status fd_frac_maxwell_split_lag(const fd_frac *op, double *lag);

/**
 * Max relative error of the bank's kernel k_e + sum_j w_j e^(-r_j t) against
 * t^(-a)/Gamma(1-a) over 4000 log-spaced t in [t_min, t_max].
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (t_min <= 0,
 *         t_max <= t_min); FD_EBACKEND.
 */
FD_API fd_status fd_frac_maxwell_kernel_error(const fd_frac *op, double t_min, double t_max,
                                              double *max_rel_err);

/**
 * Maxwell bank on a named grid.
 * @return as fd_frac_create_maxwell_segments; FD_EDOMAIN for an unknown grid.
 */
FD_API fd_status fd_frac_create_maxwell_grid(fd_frac **out, double alpha, fd_frac_grid grid,
                                             const fd_allocator *alloc);

/**
 * Grunwald-Letnikov operator. Its history grows as samples are pushed
 * (geometric growth, amortised O(1) per sample).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (alpha outside (0, 1)); FD_ENOMEM.
 */
FD_API fd_status fd_frac_create_gl(fd_frac **out, double alpha, const fd_allocator *alloc);

/**
 * Deep copy of `src` (same backend, nodes, allocator hook), with its stream
 * state reset: the copy needs fd_frac_stream_begin() before pushing.
 * @return FD_OK; FD_ENULL; FD_ENOMEM.
 */
FD_API fd_status fd_frac_clone(const fd_frac *src, fd_frac **out);

/** Free the operator and set `*op` to NULL. NULL and `*op == NULL` are no-ops. */
FD_API void fd_frac_free(fd_frac **op);

/** @return FD_OK and the order in `*alpha`; FD_ENULL. */
FD_API fd_status fd_frac_alpha(const fd_frac *op, double *alpha);

/** @return FD_OK and the backend in `*backend`; FD_ENULL. */
FD_API fd_status fd_frac_get_backend(const fd_frac *op, fd_frac_backend *backend);

/**
 * Number of ordinary states the operator adds to a model: n for a Maxwell
 * bank, 0 for GL (whose memory is its history, not a state vector).
 * @return FD_OK; FD_ENULL.
 */
FD_API fd_status fd_frac_states(const fd_frac *op, size_t *n);

/* ---- Maxwell-bank queries and kernels (FD_EBACKEND on a GL handle) ---- */

/**
 * Copy the quadrature nodes y_j and weights dy_j; `n` must equal
 * fd_frac_states(). Either output may be NULL if not wanted, not both.
 * @return FD_OK; FD_ENULL; FD_ESIZE (n mismatch); FD_EBACKEND.
 */
FD_API fd_status fd_frac_maxwell_nodes(const fd_frac *op, size_t n, double *y, double *dy);

/**
 * Copy the decay rates r_j = y_j^2 and combined weights
 * w_j = mu_a dy_j y_j^(2a-1), so that D^a x ~= sum_j w_j u_j and
 * u_j' = x' - r_j u_j. Either output may be NULL, not both.
 * @return FD_OK; FD_ENULL; FD_ESIZE (n mismatch); FD_EBACKEND.
 */
FD_API fd_status fd_frac_maxwell_coefficients(const fd_frac *op, size_t n, double *rate,
                                              double *weight);

/**
 * Add the analytic tails of the y-integral outside the nodes, so that
 *     D^a x ~= sum_j w_j u_j + k_e (x - x_0) + k_v x'
 * with k_e = mu_a y_low^(2a) / (2a) (states with y < y_low barely decay:
 * u_y ~= x - x_0 while y^2 t << 1) and k_v = mu_a y_high^(2a-2) / (2 - 2a)
 * (states with y > y_high are quasi-static: u_y ~= x'/y^2). 0 for a cut-off
 * means no tail on that side; (0, 0) removes both. The tails are used by the
 * stream, bulk and response calls and by models built on the operator.
 * A split bank takes the elastic tail only (its short lags are exact).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (negative, or
 *         0 < y_high <= y_low, or y_high > 0 on a split bank); FD_EBACKEND.
 */
FD_API fd_status fd_frac_maxwell_set_tails(fd_frac *op, double y_low, double y_high);

/** @return FD_OK and the tail coefficients k_e, k_v (0 if none); FD_ENULL; FD_EBACKEND. */
FD_API fd_status fd_frac_maxwell_tails(const fd_frac *op, double *k_elastic, double *k_viscous);

/**
 * State derivatives du[j] = xdot - r_j u[j] for a state vector `u` of
 * fd_frac_states() entries (for users who integrate the bank themselves).
 * `u` and `du` may be the same array.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (xdot); FD_EBACKEND.
 */
FD_API fd_status fd_frac_maxwell_derivs(const fd_frac *op, const double *u, double xdot,
                                        double *du);

/**
 * The bank's part of D^a from a state vector: `*dax` = sum_j w_j u[j]
 * (add the tails of fd_frac_maxwell_tails() yourself).
 * @return FD_OK; FD_ENULL; FD_EBACKEND.
 */
FD_API fd_status fd_frac_maxwell_eval(const fd_frac *op, const double *u, double *dax);

/**
 * Steady-state frequency response of the bank, G(omega) = sum_j w_j
 * i omega / (r_j + i omega) + k_e + i omega k_v, which approximates (i omega)^a =
 * omega^a e^(i a pi / 2) for omega > 0. For a split bank (since 1.1) it is
 * the response of its continuous model: the exact kernel below the split
 * lag, the exponentials beyond it. Real and imaginary parts go to
 * `*re` and `*im`. Useful to judge a grid before using it.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (omega < 0); FD_EBACKEND.
 */
FD_API fd_status fd_frac_maxwell_response(const fd_frac *op, double omega, double *re,
                                          double *im);

/* ---- Grunwald-Letnikov queries (FD_EBACKEND on a Maxwell handle) ---- */

/**
 * The first `n` GL coefficients g_0 .. g_{n-1} by the recursion of eq. (7).
 * @return FD_OK; FD_ENULL; FD_ESIZE (n == 0); FD_EBACKEND.
 */
FD_API fd_status fd_frac_gl_coefficients(const fd_frac *op, size_t n, double *g);

/* ---- Streaming over uniformly sampled data ---- */

/**
 * Start (or restart) a stream at t = 0 with sample `x0` and step `dt`.
 * Discards any earlier stream. D^a at t = 0 is 0.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (dt or x0); FD_EDOMAIN (dt <= 0).
 */
FD_API fd_status fd_frac_stream_begin(fd_frac *op, double dt, double x0);

/**
 * Push the next sample x(t_{i+1}) and get D^a x at t_{i+1} in `*dax`.
 * Maxwell: O(n) per call. GL: O(i) per call; the history may grow, and on
 * FD_ENOMEM the stream is unchanged and the call may be retried.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (x); FD_ESTATE (no stream begun);
 *         FD_ENOMEM (GL history growth).
 */
FD_API fd_status fd_frac_stream_push(fd_frac *op, double x, double *dax);

/**
 * Number of samples in the current stream (1 right after begin).
 * @return FD_OK; FD_ENULL; FD_ESTATE (no stream begun).
 */
FD_API fd_status fd_frac_stream_length(const fd_frac *op, size_t *n);

/* ---- Bulk ---- */

/**
 * D^a of a whole signal sampled at t_i = i dt, i = 0..n-1, into dax[0..n-1]
 * (dax[0] = 0). Same arithmetic as streaming the samples, bit for bit; the
 * handle's own stream is not touched. GL costs O(n^2).
 * `x` and `dax` must not overlap.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (dt or a sample); FD_EDOMAIN
 *         (dt <= 0); FD_ESIZE (n == 0); FD_ENOMEM.
 */
FD_API fd_status fd_frac_apply(const fd_frac *op, double dt, size_t n, const double *x,
                               double *dax);

FD_END_DECLS

#endif /* FRACDAMP_FRAC_H */
