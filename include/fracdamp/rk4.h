/* SPDX-License-Identifier: MIT */
/**
 * @file rk4.h
 * @brief Classic fixed-step fourth-order Runge-Kutta stepper.
 *
 * For any first-order system z' = F(t, z) given as a callback (like GSL's
 * rk4), for a structure on Maxwell banks (fd_rk4_create_system), and for
 * the Duffing model with a Maxwell-bank operator, whose state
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
 * @brief Right-hand side of a user system z' = F(t, z) (fd_rk4_create()).
 * @param t the stage time.
 * @param[in] z the stage state, dim entries; valid during the call.
 * @param[out] dzdt receives F(t, z), dim entries; never aliases z.
 * @param user the pointer given to fd_rk4_create().
 * @return 0 to go on; any other value stops the step, which then returns
 *         FD_ECANCELLED and leaves z unchanged.
 */
typedef int (*fd_ode_fn)(double t, const double *z, double *dzdt, void *user);

/** Opaque RK4 stepper. */
typedef struct fd_rk4 fd_rk4;

/**
 * @brief Stepper for a user system of `dim` equations.
 * @param[out] out receives the new stepper, owned by the caller (free it
 *        with fd_rk4_free()); not NULL. Set only on FD_OK.
 * @param dim number of equations, >= 1.
 * @param rhs the right-hand side; not NULL; must stay valid while the
 *        stepper lives.
 * @param user passed to `rhs`; may be NULL; borrowed for the same lifetime.
 * @param alloc allocator hook, or NULL for the C library's; copied.
 * @return FD_OK; FD_ENULL (out or rhs); FD_ESIZE (dim == 0 or too large
 *         for the work arrays); FD_ENOMEM.
 */
FD_API fd_status fd_rk4_create(fd_rk4 **out, size_t dim, fd_ode_fn rhs, void *user,
                               const fd_allocator *alloc);

/**
 * @brief Stepper for a Duffing model whose operator is a Maxwell bank.
 *
 * The state has fd_duffing_state_size() entries; fd_duffing_initial_state()
 * fills it.
 * @param[out] out receives the new stepper, owned by the caller; not NULL.
 *        Set only on FD_OK.
 * @param[in] model the model; not NULL; its parameters and bank are copied
 *        (later changes to the model are not seen).
 * @param forcing the load, borrowed: it must outlive the stepper, and is
 *        evaluated (its caches updated) by each step; NULL for free
 *        vibration.
 * @param alloc allocator hook, or NULL for the C library's; copied.
 * @return FD_OK; FD_ENULL (out or model); FD_EBACKEND (GL operator: use
 *         fd_newmark); FD_ENOMEM.
 */
FD_API fd_status fd_rk4_create_duffing(fd_rk4 **out, const fd_duffing *model,
                                       fd_forcing *forcing, const fd_allocator *alloc);

/**
 * @brief Stepper for a structure (since 1.1) whose springpots are all on
 *        Maxwell banks (or that has none).
 *
 * The state is z = [x, v, bank states] (fd_system_state_size,
 * fd_system_initial_state). Explicit RK4 is stable while r_max h <= ~2.78
 * for the fastest bank state (fd_driver checks it); the states of a split
 * bank take exact steps and set no limit, but h must be >= its lag
 * (fd_frac_create_maxwell_split; FD_EDOMAIN from the step).
 * @param[out] out receives the new stepper, owned by the caller; not NULL.
 *        Set only on FD_OK.
 * @param[in] system the structure; not NULL; copied (a user element's `fn`
 *        and `user` are kept by pointer).
 * @param forcing the load w(t), borrowed: it must outlive the stepper; NULL
 *        for no load.
 * @param alloc allocator hook, or NULL for the C library's; copied.
 * @return FD_OK; FD_ENULL (out or system); FD_EBACKEND (a GL springpot:
 *         use fd_newmark); FD_ESIZE (too many states); FD_ENOMEM.
 */
FD_API fd_status fd_rk4_create_system(fd_rk4 **out, const fd_system *system, fd_forcing *forcing,
                                      const fd_allocator *alloc);

/**
 * @brief Free the stepper and set `*stepper` to NULL.
 * @param[in,out] stepper the stepper to free; NULL and `*stepper == NULL`
 *        are no-ops.
 */
FD_API void fd_rk4_free(fd_rk4 **stepper);

/**
 * @brief The number of equations the stepper advances.
 * @param[in] stepper the stepper; not NULL.
 * @param[out] dim receives the size of z; not NULL.
 * @return FD_OK and the system size in `*dim`; FD_ENULL (stepper or dim).
 */
FD_API fd_status fd_rk4_dim(const fd_rk4 *stepper, size_t *dim);

/**
 * @brief The longest step RK4 is stable for (since 1.1).
 *
 * 2.785 / r_max for the fastest state r_max of the model's classic Maxwell
 * banks (the end of RK4's stability region on the negative real axis). A
 * split bank's states take exact steps and set no limit. INFINITY for a
 * user system (fd_rk4_create(): nothing is known of its right-hand side) or
 * a model without classic banks. fd_rk4_step() refuses longer steps with
 * FD_EUNSTABLE.
 * @param[in] stepper the stepper; not NULL.
 * @param[out] h_max receives the limit on h; not NULL.
 * @return FD_OK; FD_ENULL (stepper or h_max).
 */
FD_API fd_status fd_rk4_max_step(const fd_rk4 *stepper, double *h_max);

/**
 * @brief Advance z in place from t to t + h by one RK4 step.
 *
 * The state is not checked: a non-finite value is carried on (fd_driver
 * checks it).
 * @param[in,out] stepper the stepper; not NULL.
 * @param t the time at the start of the step (the load is read at t,
 *        t + h/2 and t + h).
 * @param h the step, > 0 and <= fd_rk4_max_step().
 * @param[in,out] z the state, fd_rk4_dim() entries; not NULL.
 * @return FD_OK; FD_ENULL (stepper or z); FD_ENOTFINITE (t or h);
 *         FD_EDOMAIN (h <= 0, or below a split bank's lag; z unchanged);
 *         FD_EUNSTABLE (since 1.1: h > fd_rk4_max_step(), where the step
 *         would amplify the fastest bank state; z unchanged; programs linked
 *         against 1.0 get the step); FD_ECANCELLED (the user rhs, or a
 *         system's user element, returned non-zero; z unchanged).
 */
FD_API fd_status fd_rk4_step(fd_rk4 *stepper, double t, double h, double *z);

FD_END_DECLS

#endif /* FRACDAMP_RK4_H */
