/* SPDX-License-Identifier: MIT */
/**
 * @file etd4.h
 * @brief Fourth-order exponential time differencing (ETD-RK4, Cox & Matthews
 *        2002) for a Duffing model or a structure on Maxwell banks of any
 *        stiffness.
 *
 * The Maxwell states obey u_j' = x' - r_j u_j: linear and, for fast states,
 * stiff. ETD-RK4 integrates the linear part -r_j u_j exactly (through the
 * phi-functions of r_j h) and the rest, x' and the equation of motion, with
 * the four stages of RK4. With r_j = 0 it is exactly classic RK4, so for
 * (x, x') it *is* classic RK4; the difference is only in how the states are
 * advanced. Its stability does not depend on r_j h, so banks whose fastest
 * state has r_max h >> 2.785 (beyond classic RK4) can be stepped at the
 * step size the oscillator itself needs.
 *
 * When to use which: fd_rk4 for the seed paper's grid and other banks with
 * r_max h <= 2.785 (the paper's method, slightly cheaper per step); fd_etd4
 * for any bank, in particular log-spaced or fitted banks with fast states.
 *
 * The coefficients e^(-r h), e^(-r h / 2) and the three ETD weights are
 * computed once per step size h (cached) from phi_1..phi_3, by Taylor series
 * for |r h| < 1 and by their recurrence beyond, so that no cancellation
 * occurs for small r h.
 */
#ifndef FRACDAMP_ETD4_H
#define FRACDAMP_ETD4_H

#include <stddef.h>

#include "alloc.h"
#include "duffing.h"
#include "export.h"
#include "forcing.h"
#include "status.h"
#include "system.h"

FD_BEGIN_DECLS

/** Opaque ETD-RK4 stepper. */
typedef struct fd_etd4 fd_etd4;

/**
 * @brief Stepper for a Duffing model whose operator is a Maxwell bank.
 *
 * The state is z = [x, x', u_1 .. u_n] as for fd_rk4
 * (fd_duffing_initial_state).
 * @param[out] out receives the new stepper, owned by the caller (free it
 *        with fd_etd4_free()); not NULL. Set only on FD_OK.
 * @param[in] model the model; not NULL; its parameters and bank are copied.
 * @param forcing the load, borrowed: it must outlive the stepper; NULL for
 *        no load.
 * @param alloc allocator hook, or NULL for the C library's; copied.
 * @return FD_OK; FD_ENULL (out or model); FD_EBACKEND (GL operator);
 *         FD_ENOMEM.
 */
FD_API fd_status fd_etd4_create(fd_etd4 **out, const fd_duffing *model, fd_forcing *forcing,
                                const fd_allocator *alloc);

/**
 * @brief Stepper for a structure (since 1.1) whose springpots are all on
 *        Maxwell banks (or that has none).
 *
 * State z = [x, v, bank states] as for fd_rk4_create_system.
 * @param[out] out receives the new stepper, owned by the caller; not NULL.
 *        Set only on FD_OK.
 * @param[in] system the structure; not NULL; copied (a user element's `fn`
 *        and `user` are kept by pointer).
 * @param forcing the load w(t), borrowed: it must outlive the stepper; NULL
 *        for no load.
 * @param alloc allocator hook, or NULL for the C library's; copied.
 * @return FD_OK; FD_ENULL (out or system); FD_EBACKEND (a GL springpot);
 *         FD_ESIZE (too many states); FD_ENOMEM.
 */
FD_API fd_status fd_etd4_create_system(fd_etd4 **out, const fd_system *system,
                                       fd_forcing *forcing, const fd_allocator *alloc);

/**
 * @brief Free the stepper and set `*stepper` to NULL.
 * @param[in,out] stepper the stepper to free; NULL and `*stepper == NULL`
 *        are no-ops.
 */
FD_API void fd_etd4_free(fd_etd4 **stepper);

/**
 * @brief Advance z in place from t to t + h by one ETD-RK4 step.
 *
 * A split bank (fd_frac_create_maxwell_split) is stepped exactly as fd_rk4
 * steps it. The state is not checked (fd_driver checks it).
 * @param[in,out] stepper the stepper; not NULL.
 * @param t the time at the start of the step.
 * @param h the step, > 0; a new h recomputes the cached coefficients.
 * @param[in,out] z the state (fd_duffing_state_size() or
 *        fd_system_state_size() entries); not NULL.
 * @return FD_OK; FD_ENULL (stepper or z); FD_ENOTFINITE (t or h);
 *         FD_EDOMAIN (h <= 0, or below a split bank's lag; z unchanged);
 *         FD_ECANCELLED (a system's user element returned non-zero; z
 *         unchanged).
 */
FD_API fd_status fd_etd4_step(fd_etd4 *stepper, double t, double h, double *z);

FD_END_DECLS

#endif /* FRACDAMP_ETD4_H */
