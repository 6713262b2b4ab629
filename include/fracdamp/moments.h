/* SPDX-License-Identifier: MIT */
/**
 * @file moments.h
 * @brief Second moments without sampling (since 1.1): the exact stationary
 * variances of a linear model, and of a cubic one by statistical
 * linearisation.
 *
 * For a linear system under a stationary load of one-sided PSD S, every
 * response quantity q (a DOF's x or v, an observed drift) has
 *     var q = integral_0^inf S(w) |Q(w)|^2 dw,
 * Q the quantity's frequency response X = Z(w)^-1 p (v: i w X). Two ways:
 * - over the harmonics of a spectral load (fd_forcing_create_spectral*):
 *   var q = sum_k S(w_k) dw |Q(w_k)|^2 - exactly what its Monte Carlo
 *   samples estimate, and what one sample's mean over one load period is;
 * - over a continuous PSD S on (0, inf) by adaptive Gauss-Kronrod
 *   quadrature, with an error estimate - what the physical process gives.
 * The springpots' (i w)^a is the true one (FD_MOMENTS_EXACT) or their
 * bank's own response (FD_MOMENTS_BANK, fd_frac_maxwell_response), so that
 * the bank's share of a simulation's error can be seen apart.
 *
 * Cubic springs k d + e3 d^3 are replaced by their Gaussian statistical
 * linearisation k_eq = k + 3 e3 E[d^2] (Roberts & Spanos), and user
 * elements f(d, d') by k_eq = E[df/dd], c_eq = E[df/dd'] over the Gaussian
 * (d, d') (a 16 x 16 Gauss-Hermite rule on their callback's slopes),
 * iterated to a fixed point; the result is the equivalent linear system's
 * variances.
 *
 * Handles are independent; a const handle may be read concurrently.
 */
#ifndef FRACDAMP_MOMENTS_H
#define FRACDAMP_MOMENTS_H

#include <stddef.h>

#include "alloc.h"
#include "duffing.h"
#include "export.h"
#include "forcing.h"
#include "status.h"
#include "system.h"

FD_BEGIN_DECLS

/** Opaque moments calculator for one model. */
typedef struct fd_moments fd_moments;

/** Which (i w)^a the springpots use. Values only grow. */
typedef enum fd_moments_operator {
    FD_MOMENTS_EXACT = 1, /**< the true (i w)^a */
    FD_MOMENTS_BANK = 2   /**< each springpot's own operator (a bank's response) */
} fd_moments_operator;

/** The filter that shapes white noise into the load, for the Lyapunov
 * equations (fd_psd_kanai_tajimi, fd_psd_clough_penzien). Values only grow. */
typedef enum fd_moments_filter {
    FD_MOMENTS_WHITE = 1,         /**< the load is the white noise itself */
    FD_MOMENTS_KANAI_TAJIMI = 2,  /**< y'' + 2 zg wg y' + wg^2 y = w, load wg^2 y + 2 zg wg y' */
    FD_MOMENTS_CLOUGH_PENZIEN = 3 /**< Kanai-Tajimi through the high-pass z'' + 2 zf wf z' +
                                       wf^2 z = f_KT, load z'' */
} fd_moments_filter;

/**
 * One output row of fd_moments_transient(): the variances at t of x and v
 * of each DOF and of each observed quantity. Return 0 to go on.
 */
typedef int (*fd_moments_row_fn)(double t, const double *var_x, const double *var_v,
                                 const double *var_observed, void *user);

/**
 * Calculator for a system, borrowed: it must outlive the calculator and not
 * change while it computes. User elements are linearised (their callbacks
 * are called from the computing thread, with t = 0 for stationary moments).
 * @return FD_OK; FD_ENULL; FD_ENOMEM.
 */
FD_API fd_status fd_moments_create(fd_moments **out, const fd_system *system,
                                   const fd_allocator *alloc);

/**
 * Calculator for a Duffing model: its one-DOF system (x, v; no observed
 * quantities).
 * @return FD_OK; FD_ENULL; FD_ENOMEM.
 */
FD_API fd_status fd_moments_create_duffing(fd_moments **out, const fd_duffing *model,
                                           const fd_allocator *alloc);

/** Free the calculator and set `*moments` to NULL. NULL and `*moments == NULL` are no-ops. */
FD_API void fd_moments_free(fd_moments **moments);

/**
 * The operator the springpots use (default FD_MOMENTS_EXACT). With
 * FD_MOMENTS_BANK a GL springpot still uses the true (i w)^a.
 * @return FD_OK; FD_ENULL; FD_EDOMAIN (not a known value).
 */
FD_API fd_status fd_moments_set_operator(fd_moments *moments, fd_moments_operator op);

/**
 * Allow the statistical linearisation of cubic springs and user elements:
 * iterate until the relative change of every linearised element's E[d^2]
 * (and a user element's E[d'^2]) is <= tol (> 0), at most max_iter (>= 1)
 * times (default: not allowed, and a model with e3 != 0 or a user element
 * gives FD_EBACKEND). The iteration is relaxed on the variances (halved
 * steps while the change grows); a softening spring's k_eq is kept >= 0.
 * max_iter = 0 turns the linearisation off again.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (tol <= 0 or >= 1).
 */
FD_API fd_status fd_moments_set_linearization(fd_moments *moments, double tol,
                                              unsigned max_iter);

/**
 * Stationary variances under the harmonics of a spectral load (made by
 * fd_forcing_create_spectral or fd_forcing_create_spectral_psd; a modulated
 * one counts as the load it modulates): sum_k S(w_k) dw |Q(w_k)|^2.
 * @return FD_OK; FD_ENULL; FD_EBACKEND (not a spectral load, or cubic
 *         springs or user elements without linearisation allowed);
 *         FD_EDOMAIN (the system is singular at a harmonic, e.g. no
 *         stiffness: var x infinite); FD_ENOCONVERGE (linearisation: no
 *         fixed point within max_iter); FD_ECANCELLED, FD_ENOTFINITE (a
 *         user element's callback stopped or gave a non-finite slope);
 *         FD_ENOMEM.
 */
FD_API fd_status fd_moments_stationary_spectral(fd_moments *moments, const fd_forcing *load);

/**
 * Stationary variances under a continuous one-sided PSD `psd` on (0, inf)
 * (finite, >= 0), by global adaptive 7-15 point Gauss-Kronrod quadrature
 * on w = w_s u / (1 - u), to a relative tolerance rel_tol in [1e-13, 0.1)
 * on every variance; fd_moments_error_estimate() reads the estimate.
 * The integrals must be finite: S bounded near 0 with every DOF held
 * by a stiffness (else var x is infinite), and S(w) / w^2 integrable at
 * infinity (white noise is: |i w X|^2 ~ 1 / w^2).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (psd returned NaN/inf);
 *         FD_EDOMAIN (rel_tol, or psd < 0, or a singular system);
 *         FD_EBACKEND (as above); FD_ENOCONVERGE (the quadrature did not
 *         reach rel_tol with 4000 intervals, or the linearisation did not
 *         converge); FD_ENOMEM.
 */
FD_API fd_status fd_moments_stationary_psd(fd_moments *moments, fd_psd_fn psd, void *user,
                                           double rel_tol);

/**
 * The filter of the white noise for the Lyapunov equations (default
 * FD_MOMENTS_WHITE); wf, zf are read for Clough-Penzien only.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (an unknown filter,
 *         a frequency <= 0, a damping ratio <= 0).
 */
FD_API fd_status fd_moments_set_filter(fd_moments *moments, fd_moments_filter filter, double wg,
                                       double zg, double wf, double zf);

/**
 * Stationary variances of the bank model - the ordinary differential
 * equations of x, v and every springpot's Maxwell states, z' = A z + b w -
 * under white noise w of two-sided density S0 (E[w(t) w(s)] = 2 pi S0
 * delta(t - s)) through the filter: P from A P + P A^T + 2 pi S0 b b^T = 0
 * (LAPACK: the real Schur form of A, then the triangular Sylvester solve).
 * Springpots must be Maxwell banks; a split bank enters with its states and
 * a viscous term for the kernel below its lag that the states miss (its
 * exact last step is not an ODE). Cubic springs as in
 * fd_moments_stationary_spectral.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (S0 <= 0, or the
 *         model is not asymptotically stable: no stationary state);
 *         FD_EBACKEND (a GL springpot; cubic springs without
 *         linearisation); FD_ENOCONVERGE; FD_ENOMEM.
 */
FD_API fd_status fd_moments_stationary_lyapunov(fd_moments *moments, double S0);

/**
 * The covariance of the bank model from rest, P(0) = 0,
 *     P' = A P + P A^T + g(t)^2 2 pi S0 b b^T,
 * stepped exactly from one output to the next (h = `step`), the matrix
 * exponential and the load's integral from one Van Loan exponential, with
 * g taken at each step's midpoint (error O(h^2) in g); `g` NULL means
 * g = 1. Calls `fn` at t = 0, h, 2 h, ..., steps h. Cubic springs need
 * fd_moments_set_linearization(): their k_eq = k + 3 e3 E[d^2](t) follows
 * the covariance, each step taken with k_eq at its start and again at the
 * mean of start and prediction (second order in h). Afterwards
 * fd_moments_variances() reads the last row.
 * @return FD_OK; FD_ENULL (moments or fn); FD_ENOTFINITE; FD_EDOMAIN
 *         (S0 <= 0, step <= 0, or a model that is not asymptotically
 *         stable); FD_ESIZE (steps == 0); FD_EBACKEND (a GL springpot;
 *         cubic springs without linearisation); FD_ECANCELLED (fn
 *         returned non-zero); FD_ENOMEM.
 */
FD_API fd_status fd_moments_transient(fd_moments *moments, double S0, fd_envelope_fn g,
                                      void *g_user, double step, size_t steps,
                                      fd_moments_row_fn fn, void *user);

/**
 * The variances of the last successful computation: var x and var v of
 * each DOF (`dofs` must equal the system's DOF count), either may be NULL.
 * @return FD_OK; FD_ENULL; FD_ESIZE; FD_ESTATE (nothing computed yet).
 */
FD_API fd_status fd_moments_variances(const fd_moments *moments, size_t dofs, double *var_x,
                                      double *var_v);

/**
 * Variances of the observed quantities (fd_system_add_observed; `count`
 * must equal their number, 0 with var NULL for none).
 * @return FD_OK; FD_ENULL; FD_ESIZE; FD_ESTATE.
 */
FD_API fd_status fd_moments_observed_variances(const fd_moments *moments, size_t count,
                                               double *var);

/**
 * The last computation's linearisation: iterations taken (0 for a linear
 * model) and the final relative change of E[d^2]; either may be NULL.
 * @return FD_OK; FD_ENULL (moments); FD_ESTATE.
 */
FD_API fd_status fd_moments_linearization_info(const fd_moments *moments, unsigned *iterations,
                                               double *residual);

/**
 * The quadrature's estimate of the largest relative error of the variances
 * of the last fd_moments_stationary_psd() (0 after a harmonic sum).
 * @return FD_OK; FD_ENULL; FD_ESTATE.
 */
FD_API fd_status fd_moments_error_estimate(const fd_moments *moments, double *rel_err);

FD_END_DECLS

#endif /* FRACDAMP_MOMENTS_H */
