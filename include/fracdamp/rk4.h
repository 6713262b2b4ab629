/* SPDX-License-Identifier: MIT */
/**
 * @file rk4.h
 * @brief Classic fixed-step fourth-order Runge-Kutta stepper.
 *
 * For any first-order system z' = F(t, z) given as a callback (like GSL's
 * rk4), and for the Duffing model with a Maxwell-bank operator, whose state
 * z = [x, x', u_1 .. u_n] obeys the seed paper's eqs. (25)-(28):
 *
 *     x'   = x'
 *     x''  = s f(t) - c (sum_j w_j u_j + k_e (x - x_0) + k_v x')
 *            - omega0^2 x - eps x^3
 *     u_j' = x' - r_j u_j
 *
 * (k_e, k_v: the operator's tails, 0 unless set). Explicit RK4 is stable
 * for r_j h <= ~2.78; banks with faster states need an exponential
 * integrator. Work arrays are allocated once, at creation: a step never
 * allocates.
 */
#ifndef FRACDAMP_RK4_H
#define FRACDAMP_RK4_H

#include <stddef.h>

#include "alloc.h"
#include "duffing.h"
#include "export.h"
#include "forcing.h"
#include "status.h"
#include "system.h"

FD_BEGIN_DECLS

/**
 * Right-hand side of z' = F(t, z): write F into dzdt[0..dim-1] (z and dzdt
 * never alias). Return 0 to go on; any other value stops the step, which
 * then returns FD_ECANCELLED and leaves z unchanged.
 */
typedef int (*fd_ode_fn)(double t, const double *z, double *dzdt, void *user);

/** Opaque RK4 stepper. */
typedef struct fd_rk4 fd_rk4;

/**
 * Stepper for a user system of `dim` equations. `rhs` and `user` must stay
 * valid while the stepper lives.
 * @return FD_OK; FD_ENULL; FD_ESIZE (dim == 0 or too large); FD_ENOMEM.
 */
FD_API fd_status fd_rk4_create(fd_rk4 **out, size_t dim, fd_ode_fn rhs, void *user,
                               const fd_allocator *alloc);

/**
 * Stepper for a Duffing model whose operator is a Maxwell bank. The model's
 * parameters and bank are copied; `forcing` is borrowed (it must outlive the
 * stepper) and may be NULL for free vibration. The state has
 * fd_duffing_state_size() entries; fd_duffing_initial_state() fills it.
 * @return FD_OK; FD_ENULL (out or model); FD_EBACKEND (GL operator: use
 *         fd_newmark); FD_ENOMEM.
 */
FD_API fd_status fd_rk4_create_duffing(fd_rk4 **out, const fd_duffing *model,
                                       fd_forcing *forcing, const fd_allocator *alloc);

/**
 * Stepper for a structure (since 1.1) whose springpots are all on Maxwell
 * banks (or that has none): the state is z = [x, v, bank states]
 * (fd_system_state_size, fd_system_initial_state). The system is copied;
 * `forcing` is borrowed (NULL: no load). Explicit RK4 is stable while
 * r_max h <= ~2.78 for the fastest bank state (fd_driver checks it); the
 * states of a split bank take exact steps and set no limit, but h must be
 * >= its lag (fd_frac_create_maxwell_split; FD_EDOMAIN from the step).
 * @return FD_OK; FD_ENULL (out or system); FD_EBACKEND (a GL springpot:
 *         use fd_newmark); FD_ESIZE; FD_ENOMEM.
 */
FD_API fd_status fd_rk4_create_system(fd_rk4 **out, const fd_system *system, fd_forcing *forcing,
                                      const fd_allocator *alloc);

/** Free the stepper and set `*stepper` to NULL. NULL and `*stepper == NULL` are no-ops. */
FD_API void fd_rk4_free(fd_rk4 **stepper);

/** @return FD_OK and the system size; FD_ENULL. */
FD_API fd_status fd_rk4_dim(const fd_rk4 *stepper, size_t *dim);

/**
 * The longest step RK4 is stable for (since 1.1): 2.785 / r_max for the
 * fastest state r_max of the model's classic Maxwell banks (the end of RK4's
 * stability region on the negative real axis). A split bank's states take
 * exact steps and set no limit. INFINITY for a user system (fd_rk4_create:
 * nothing is known of its right-hand side) or a model without classic banks.
 * fd_rk4_step refuses longer steps with FD_EUNSTABLE.
 * @param stepper the stepper
 * @param[out] h_max the limit on h
 * @return FD_OK; FD_ENULL.
 */
FD_API fd_status fd_rk4_max_step(const fd_rk4 *stepper, double *h_max);

/**
 * Advance z (dim entries) in place from t to t + h by one RK4 step.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (t or h); FD_EDOMAIN (h <= 0, or
 *         below a split bank's lag; z unchanged); FD_EUNSTABLE (since 1.1:
 *         h > fd_rk4_max_step, where the step would amplify the fastest
 *         bank state; z unchanged; programs linked against 1.0 get the
 *         step); FD_ECANCELLED (the user rhs, or a system's user element,
 *         returned non-zero; z unchanged).
 */
FD_API fd_status fd_rk4_step(fd_rk4 *stepper, double t, double h, double *z);

FD_END_DECLS

#endif /* FRACDAMP_RK4_H */
