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
 *   memory O(N) for N samples. The history sum is direct for the first
 *   1024 samples and then a fast convolution (Hairer, Lubich & Schlichte),
 *   O(log^2 i) amortised at sample i, O(N log^2 N) in all; with
 *   FRACDAMP_KERNEL=reference it stays direct, O(i) and O(N^2)
 *   (docs/performance.md).
 *
 * Two ways to use either backend on sampled data:
 * - **streaming**: fd_frac_stream_begin(dt, x_0), then fd_frac_stream_push()
 *   with each next sample, which returns D^a at that sample's time;
 * - **bulk**: fd_frac_apply() on a whole uniformly sampled signal.
 * The Maxwell backend treats the samples as a piecewise-linear signal (a
 * split bank: the parabola through the last three samples) and advances
 * every state by its exact exponential update over each step, so stiff
 * nodes (r_j dt >> 1) are safe.
 *
 * Handles are independent: functions taking a `const fd_frac *` may run
 * concurrently on one handle; the others need exclusive access.
 * Every function leaves its outputs and the handle unchanged when it returns
 * an error, except fd_frac_apply() on a GL operator (see there).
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

/** The backend behind an fd_frac handle (fd_frac_get_backend()). Values only grow. */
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
 * @brief Maxwell bank from segments of y, the seed paper's rule (eq. 22).
 *
 * Segment s covers [y_lo[s], y_hi[s]] with count[s] equal steps
 * dy = (y_hi - y_lo) / count, nodes y = y_lo + j dy for j = 1..count (right
 * endpoints), weight dy. No tails are set (fd_frac_maxwell_set_tails()).
 * @param[out] out receives the new operator, owned by the caller (free it
 *        with fd_frac_free()); not NULL. Set only on FD_OK.
 * @param alpha order a, 0 < alpha < 1.
 * @param nseg number of segments, >= 1: the length of the three arrays.
 * @param[in] y_lo lower ends of the segments, >= 0; not NULL; read only
 *        during the call.
 * @param[in] y_hi upper ends, y_hi[s] > y_lo[s]; not NULL; read only during
 *        the call.
 * @param[in] count steps per segment, each >= 1, together at most
 *        FD_FRAC_MAX_STATES; not NULL; read only during the call.
 * @param alloc allocator hook, or NULL for malloc/realloc/free; the handle
 *        keeps a copy (alloc.h).
 * @return FD_OK; FD_ENULL (out, y_lo, y_hi or count); FD_ENOTFINITE (alpha
 *         or a bound is NaN/inf); FD_EDOMAIN (alpha outside (0, 1),
 *         y_lo < 0, y_hi <= y_lo, or a node whose rate y^2 or weight
 *         overflows or underflows to 0, e.g. y < ~1e-154); FD_ESIZE (nseg or
 *         a count is 0, or the total exceeds FD_FRAC_MAX_STATES); FD_ENOMEM.
 */
FD_API fd_status fd_frac_create_maxwell_segments(fd_frac **out, double alpha, size_t nseg,
                                                 const double *y_lo, const double *y_hi,
                                                 const size_t *count,
                                                 const fd_allocator *alloc);

/**
 * @brief Maxwell bank from arbitrary quadrature nodes and weights in y.
 *
 * Nodes y[j] > 0 and weights dy[j] > 0 in the variable y (the bank's
 * weight is then mu_a dy[j] y[j]^(2a-1)). No tails are set.
 * @param[out] out receives the new operator, owned by the caller; not NULL.
 *        Set only on FD_OK.
 * @param alpha order a, 0 < alpha < 1.
 * @param n number of nodes, 1 .. FD_FRAC_MAX_STATES.
 * @param[in] y n nodes, each finite and > 0; not NULL; copied.
 * @param[in] dy n weights, each finite and > 0; not NULL; copied.
 * @param alloc allocator hook, or NULL for the C library's; copied.
 * @return FD_OK; FD_ENULL (out, y or dy); FD_ENOTFINITE (alpha, a node or
 *         a weight); FD_EDOMAIN (alpha outside (0, 1), y or dy <= 0, or a
 *         node whose rate or weight is not representable, as for
 *         fd_frac_create_maxwell_segments()); FD_ESIZE (n == 0 or
 *         n > FD_FRAC_MAX_STATES); FD_ENOMEM.
 */
FD_API fd_status fd_frac_create_maxwell_nodes(fd_frac **out, double alpha, size_t n,
                                              const double *y, const double *dy,
                                              const fd_allocator *alloc);

/**
 * @brief Maxwell bank of nodes equally spaced in ln y, with both tails.
 *
 * `n` nodes on [y_min, y_max] (trapezoid rule in ln y, where the integrand
 * is smooth), with the analytic tails of fd_frac_maxwell_set_tails() at
 * y_min and y_max already set. A stepper that integrates the states
 * explicitly (RK4) needs y_max^2 dt <= ~2.78; the exact updates of the
 * stream and bulk calls do not.
 * @param[out] out receives the new operator, owned by the caller; not NULL.
 *        Set only on FD_OK.
 * @param alpha order a, 0 < alpha < 1.
 * @param n number of nodes, 2 .. FD_FRAC_MAX_STATES.
 * @param y_min lowest node (also the elastic tail's cut-off), > 0.
 * @param y_max highest node (also the viscous tail's cut-off), > y_min.
 * @param alloc allocator hook, or NULL for the C library's; copied.
 * @return FD_OK; FD_ENULL (out); FD_ENOTFINITE (alpha, y_min or y_max);
 *         FD_EDOMAIN (alpha outside (0, 1), y_min <= 0, y_max <= y_min, or
 *         a node that is not representable); FD_ESIZE (n < 2 or
 *         n > FD_FRAC_MAX_STATES); FD_ENOMEM.
 */
FD_API fd_status fd_frac_create_maxwell_log(fd_frac **out, double alpha, size_t n, double y_min,
                                            double y_max, const fd_allocator *alloc);

/**
 * Most trapezoid-rule states a compact bank keeps unmerged; the Gauss rule
 * of the slow states adds at most 7 more, so a compact bank has at most
 * FD_FRAC_COMPACT_MAX_STATES + 7 states.
 */
#define FD_FRAC_COMPACT_MAX_STATES 64
/** Smallest order a compact bank is built for. */
#define FD_FRAC_COMPACT_MIN_ALPHA 0.02
/** Largest order a compact bank is built for. */
#define FD_FRAC_COMPACT_MAX_ALPHA 0.98
/** Smallest relative kernel tolerance a compact bank is built for. */
#define FD_FRAC_COMPACT_MIN_TOL 1e-10

/**
 * @brief Compact Maxwell bank: the fewest exponentials that fit the Caputo
 *        kernel to a tolerance.
 *
 * The fewest exponentials (found by a deterministic search) whose kernel
 * sum_j w_j e^(-r_j t) matches t^(-a)/Gamma(1-a) to a relative error
 * <= tol at every t in [dt, horizon] (checked on 4000 log-spaced points;
 * fd_frac_maxwell_kernel_error measures it). Trapezoid rule in ln r with
 * analytic weights, the slow states merged into a few by a Gauss rule of
 * their moments (positive weights: the damping stays passive), the fast
 * ones folded into the viscous tail (k_v; no elastic tail). Measured for
 * horizon / dt = 1e5: 14-19 states at 1e-4, 19-28 at 1e-6, 26-34 at 1e-8
 * over a in [0.05, 0.95] (docs/accuracy.md). Its fastest states have
 * r dt ~ 6-22: step it with ETD-RK4 (fd_etd4; fd_driver does so).
 * @param[out] out receives the new operator, owned by the caller; not NULL.
 *        Set only on FD_OK.
 * @param alpha order a, FD_FRAC_COMPACT_MIN_ALPHA .. FD_FRAC_COMPACT_MAX_ALPHA
 *        (0.02 .. 0.98).
 * @param dt shortest lag the kernel must fit (the time step it will be used
 *        with), > 0, in the model's time unit.
 * @param horizon longest lag the kernel must fit (typically the run's
 *        t_end), > dt, at most 1e9 dt.
 * @param tol relative kernel error, FD_FRAC_COMPACT_MIN_TOL <= tol < 1.
 * @param alloc allocator hook, or NULL for the C library's; copied; also
 *        used for the search's scratch.
 * @return FD_OK; FD_ENULL (out); FD_ENOTFINITE (alpha, dt, horizon or tol);
 *         FD_EDOMAIN (alpha outside [0.02, 0.98], dt <= 0, horizon <= dt,
 *         tol outside [1e-10, 1)); FD_ESIZE (horizon / dt > 1e9, or no bank
 *         within FD_FRAC_COMPACT_MAX_STATES trapezoid states meets tol);
 *         FD_ENOMEM.
 */
FD_API fd_status fd_frac_create_maxwell_compact(fd_frac **out, double alpha, double dt,
                                                double horizon, double tol,
                                                const fd_allocator *alloc);

/**
 * @brief Split compact bank (since 1.1): the convergent form of the compact
 *        bank.
 *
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
 * Its split lag (fd_frac_maxwell_split_lag()) is `dt`.
 * @param[out] out receives the new operator, owned by the caller; not NULL.
 *        Set only on FD_OK.
 * @param alpha order a, 0.02 .. 0.98.
 * @param dt the split lag: the shortest step the bank may be used with,
 *        > 0.
 * @param horizon longest lag the kernel must fit, > dt, at most 1e9 dt.
 * @param tol relative kernel error on [dt, horizon], 1e-10 <= tol < 1.
 * @param alloc allocator hook, or NULL for the C library's; copied.
 * @return as fd_frac_create_maxwell_compact().
 */
FD_API fd_status fd_frac_create_maxwell_split(fd_frac **out, double alpha, double dt,
                                              double horizon, double tol,
                                              const fd_allocator *alloc);

/**
 * @brief The split lag of a Maxwell bank (since 1.1).
 *
 * The step its exponentials begin after (fd_frac_create_maxwell_split), or
 * 0 for a classic bank.
 * @param[in] op the operator; not NULL.
 * @param[out] lag receives the split lag; not NULL.
 * @return FD_OK; FD_ENULL (op or lag); FD_EBACKEND (a GL operator).
 */
FD_API fd_status fd_frac_maxwell_split_lag(const fd_frac *op, double *lag);

/**
 * @brief Largest relative error of a bank's kernel against the Caputo
 *        kernel.
 *
 * The bank's kernel k_e + sum_j w_j e^(-r_j t) against t^(-a)/Gamma(1-a)
 * over 4000 log-spaced t in [t_min, t_max] (the viscous tail acts at t = 0
 * only and does not enter).
 * @param[in] op a Maxwell bank; not NULL.
 * @param t_min first lag, > 0.
 * @param t_max last lag, > t_min.
 * @param[out] max_rel_err receives the largest relative error; not NULL.
 * @return FD_OK; FD_ENULL (op or max_rel_err); FD_EBACKEND (a GL operator);
 *         FD_ENOTFINITE (t_min or t_max); FD_EDOMAIN (t_min <= 0,
 *         t_max <= t_min).
 */
FD_API fd_status fd_frac_maxwell_kernel_error(const fd_frac *op, double t_min, double t_max,
                                              double *max_rel_err);

/**
 * @brief Maxwell bank on a named grid.
 * @param[out] out receives the new operator, owned by the caller; not NULL.
 *        Set only on FD_OK.
 * @param alpha order a, 0 < alpha < 1.
 * @param grid the grid, an fd_frac_grid value.
 * @param alloc allocator hook, or NULL for the C library's; copied.
 * @return as fd_frac_create_maxwell_segments(); FD_EDOMAIN for an unknown
 *         grid.
 */
FD_API fd_status fd_frac_create_maxwell_grid(fd_frac **out, double alpha, fd_frac_grid grid,
                                             const fd_allocator *alloc);

/**
 * @brief Grunwald-Letnikov operator.
 *
 * Its history grows as samples are pushed (geometric growth, amortised O(1)
 * allocation per sample).
 * @param[out] out receives the new operator, owned by the caller; not NULL.
 *        Set only on FD_OK.
 * @param alpha order a, 0 < alpha < 1.
 * @param alloc allocator hook, or NULL for the C library's; copied; the
 *        history grows through it.
 * @return FD_OK; FD_ENULL (out); FD_ENOTFINITE (alpha); FD_EDOMAIN (alpha
 *         outside (0, 1)); FD_ENOMEM.
 */
FD_API fd_status fd_frac_create_gl(fd_frac **out, double alpha, const fd_allocator *alloc);

/**
 * @brief Deep copy of an operator, without its stream.
 *
 * Same backend, order, nodes, tails, split lag and allocator hook, with no
 * stream: the copy needs fd_frac_stream_begin() before pushing.
 * @param[in] src the operator to copy; not NULL.
 * @param[out] out receives the copy, owned by the caller; not NULL. Set
 *        only on FD_OK.
 * @return FD_OK; FD_ENULL (src or out); FD_ENOMEM.
 */
FD_API fd_status fd_frac_clone(const fd_frac *src, fd_frac **out);

/**
 * @brief Free the operator and set `*op` to NULL.
 * @param[in,out] op the operator to free; NULL and `*op == NULL` are no-ops.
 */
FD_API void fd_frac_free(fd_frac **op);

/**
 * @brief The order a of the operator.
 * @param[in] op the operator; not NULL.
 * @param[out] alpha receives the order; not NULL.
 * @return FD_OK and the order in `*alpha`; FD_ENULL (op or alpha).
 */
FD_API fd_status fd_frac_alpha(const fd_frac *op, double *alpha);

/**
 * @brief The backend of the operator.
 * @param[in] op the operator; not NULL.
 * @param[out] backend receives FD_FRAC_MAXWELL or FD_FRAC_GL; not NULL.
 * @return FD_OK and the backend in `*backend`; FD_ENULL (op or backend).
 */
FD_API fd_status fd_frac_get_backend(const fd_frac *op, fd_frac_backend *backend);

/**
 * @brief Number of states of the operator.
 *
 * n for a Maxwell bank, 0 for GL (whose memory is its history, not a
 * state vector). A model on a split bank adds 4 more per springpot
 * (fd_duffing_state_size()).
 * @param[in] op the operator; not NULL.
 * @param[out] n receives the number of states; not NULL.
 * @return FD_OK; FD_ENULL (op or n).
 */
FD_API fd_status fd_frac_states(const fd_frac *op, size_t *n);

/* ---- Maxwell-bank queries and kernels (FD_EBACKEND on a GL handle) ---- */

/**
 * @brief Copy a bank's quadrature nodes y_j and weights dy_j.
 * @param[in] op a Maxwell bank; not NULL.
 * @param n the length of the outputs; must equal fd_frac_states().
 * @param[out] y receives the n nodes, or NULL if not wanted.
 * @param[out] dy receives the n weights, or NULL if not wanted (not both
 *        NULL).
 * @return FD_OK; FD_ENULL (op, or both outputs); FD_EBACKEND (a GL
 *         operator); FD_ESIZE (n mismatch).
 */
FD_API fd_status fd_frac_maxwell_nodes(const fd_frac *op, size_t n, double *y, double *dy);

/**
 * @brief Copy a bank's decay rates and combined weights.
 *
 * The rates r_j = y_j^2 and weights w_j = mu_a dy_j y_j^(2a-1), so that
 * D^a x ~= sum_j w_j u_j and u_j' = x' - r_j u_j.
 * @param[in] op a Maxwell bank; not NULL.
 * @param n the length of the outputs; must equal fd_frac_states().
 * @param[out] rate receives the n rates, or NULL if not wanted.
 * @param[out] weight receives the n weights, or NULL if not wanted (not
 *        both NULL).
 * @return FD_OK; FD_ENULL (op, or both outputs); FD_EBACKEND (a GL
 *         operator); FD_ESIZE (n mismatch).
 */
FD_API fd_status fd_frac_maxwell_coefficients(const fd_frac *op, size_t n, double *rate,
                                              double *weight);

/**
 * @brief Set the analytic tails of the y-integral outside the nodes.
 *
 * The tails make
 *     D^a x ~= sum_j w_j u_j + k_e (x - x_0) + k_v x'
 * with k_e = mu_a y_low^(2a) / (2a) (states with y < y_low barely decay:
 * u_y ~= x - x_0 while y^2 t << 1) and k_v = mu_a y_high^(2a-2) / (2 - 2a)
 * (states with y > y_high are quasi-static: u_y ~= x'/y^2). 0 for a cut-off
 * means no tail on that side; (0, 0) removes both. The tails are used by the
 * stream, bulk and response calls and by models built on the operator.
 * A split bank takes the elastic tail only (its short lags are exact).
 * Each call sets both tails, replacing the earlier ones (a compact bank's
 * viscous tail included).
 * @param[in,out] op a Maxwell bank; not NULL.
 * @param y_low cut-off of the elastic tail, >= 0 (0: none).
 * @param y_high cut-off of the viscous tail, 0 (none) or > y_low; must be 0
 *        on a split bank.
 * @return FD_OK; FD_ENULL (op); FD_EBACKEND (a GL operator); FD_ENOTFINITE
 *         (a cut-off); FD_EDOMAIN (negative, or 0 < y_high <= y_low, or
 *         y_high > 0 on a split bank).
 */
FD_API fd_status fd_frac_maxwell_set_tails(fd_frac *op, double y_low, double y_high);

/**
 * @brief The tail coefficients of a bank.
 * @param[in] op a Maxwell bank; not NULL.
 * @param[out] k_elastic receives k_e (0 if none); not NULL.
 * @param[out] k_viscous receives k_v (0 if none); not NULL.
 * @return FD_OK and the tail coefficients k_e, k_v; FD_ENULL (any
 *         argument); FD_EBACKEND (a GL operator).
 */
FD_API fd_status fd_frac_maxwell_tails(const fd_frac *op, double *k_elastic, double *k_viscous);

/**
 * @brief State derivatives of a bank, for users who integrate it themselves.
 *
 * du[j] = xdot - r_j u[j] for a state vector `u` of fd_frac_states()
 * entries. `u` and `du` may be the same array.
 * @param[in] op a Maxwell bank; not NULL.
 * @param[in] u the n states; not NULL.
 * @param xdot the rate x' of the signal the bank differentiates.
 * @param[out] du receives the n derivatives; not NULL; may be `u`.
 * @return FD_OK; FD_ENULL (op, u or du); FD_EBACKEND (a GL operator);
 *         FD_ENOTFINITE (xdot).
 */
FD_API fd_status fd_frac_maxwell_derivs(const fd_frac *op, const double *u, double xdot,
                                        double *du);

/**
 * @brief The bank's part of D^a from a state vector.
 *
 * `*dax` = sum_j w_j u[j] (add the tails of fd_frac_maxwell_tails()
 * yourself).
 * @param[in] op a Maxwell bank; not NULL.
 * @param[in] u the n = fd_frac_states() states; not NULL.
 * @param[out] dax receives the sum; not NULL.
 * @return FD_OK; FD_ENULL (op, u or dax); FD_EBACKEND (a GL operator).
 */
FD_API fd_status fd_frac_maxwell_eval(const fd_frac *op, const double *u, double *dax);

/**
 * @brief Steady-state frequency response of a bank.
 *
 * G(omega) = sum_j w_j i omega / (r_j + i omega) + k_e + i omega k_v,
 * which approximates (i omega)^a = omega^a e^(i a pi / 2) for omega > 0.
 * For a split bank (since 1.1) it is
 * the response of its continuous model: the exact kernel below the split
 * lag, the exponentials beyond it. Real and imaginary parts go to
 * `*re` and `*im`. Useful to judge a grid before using it.
 * @param[in] op a Maxwell bank; not NULL.
 * @param omega angular frequency, >= 0, in rad per time unit.
 * @param[out] re receives Re G(omega); not NULL.
 * @param[out] im receives Im G(omega); not NULL.
 * @return FD_OK; FD_ENULL (op, re or im); FD_EBACKEND (a GL operator);
 *         FD_ENOTFINITE (omega); FD_EDOMAIN (omega < 0).
 */
FD_API fd_status fd_frac_maxwell_response(const fd_frac *op, double omega, double *re,
                                          double *im);

/* ---- Grunwald-Letnikov queries (FD_EBACKEND on a Maxwell handle) ---- */

/**
 * @brief The first GL coefficients, by the recursion of eq. (7).
 * @param[in] op a GL operator; not NULL.
 * @param n how many: g_0 .. g_{n-1}, n >= 1.
 * @param[out] g receives the n coefficients; not NULL.
 * @return FD_OK; FD_ENULL (op or g); FD_EBACKEND (a Maxwell bank); FD_ESIZE
 *         (n == 0).
 */
FD_API fd_status fd_frac_gl_coefficients(const fd_frac *op, size_t n, double *g);

/* ---- Streaming over uniformly sampled data ---- */

/**
 * @brief Start (or restart) a stream at t = 0.
 *
 * Discards any earlier stream. D^a at t = 0 is 0.
 * @param[in,out] op the operator; not NULL.
 * @param dt the sampling step, > 0 (and >= the split lag of a split bank).
 * @param x0 the first sample x(0).
 * @return FD_OK; FD_ENULL (op); FD_ENOTFINITE (dt or x0); FD_EDOMAIN
 *         (dt <= 0, or dt below a split bank's lag).
 */
FD_API fd_status fd_frac_stream_begin(fd_frac *op, double dt, double x0);

/**
 * @brief Push the next sample and get D^a at its time.
 *
 * Maxwell: O(n) per call. GL: the history sum of the file comment (O(i)
 * below 1024 samples, O(log^2 i) amortised beyond); the history may grow,
 * and on FD_ENOMEM the stream is unchanged and the call may be retried.
 * @param[in,out] op the operator, with a stream begun; not NULL.
 * @param x the next sample x(t_{i+1}).
 * @param[out] dax receives D^a x at t_{i+1}; not NULL.
 * @return FD_OK; FD_ENULL (op or dax); FD_ENOTFINITE (x); FD_ESTATE (no
 *         stream begun); FD_ENOMEM (GL history growth); FD_ESIZE (a GL
 *         history that cannot grow further).
 */
FD_API fd_status fd_frac_stream_push(fd_frac *op, double x, double *dax);

/**
 * @brief Number of samples in the current stream (1 right after begin).
 * @param[in] op the operator; not NULL.
 * @param[out] n receives the count; not NULL.
 * @return FD_OK; FD_ENULL (op or n); FD_ESTATE (no stream begun).
 */
FD_API fd_status fd_frac_stream_length(const fd_frac *op, size_t *n);

/* ---- Bulk ---- */

/**
 * @brief D^a of a whole uniformly sampled signal.
 *
 * The signal is sampled at t_i = i dt, i = 0..n-1; D^a goes to dax[0..n-1]
 * (dax[0] = 0). Same arithmetic as streaming the samples, bit for bit; the
 * handle's own stream is not touched. GL costs O(n log^2 n) (O(n^2) with
 * FRACDAMP_KERNEL=reference); scratch comes from the handle's allocator.
 * @param[in] op the operator; not NULL.
 * @param dt the sampling step, > 0 (and >= the split lag of a split bank).
 * @param n number of samples, >= 1.
 * @param[in] x the n samples; not NULL.
 * @param[out] dax receives the n values of D^a x; not NULL; must not
 *        overlap `x`. On a GL operator a failure after the first 1024
 *        samples (FD_ENOMEM, FD_ESIZE) may leave dax partly written.
 * @return FD_OK; FD_ENULL (op, x or dax); FD_ENOTFINITE (dt or a sample);
 *         FD_EDOMAIN (dt <= 0, or dt below a split bank's lag); FD_ESIZE
 *         (n == 0, or too large for the scratch); FD_ENOMEM.
 */
FD_API fd_status fd_frac_apply(const fd_frac *op, double dt, size_t n, const double *x,
                               double *dax);

FD_END_DECLS

#endif /* FRACDAMP_FRAC_H */
