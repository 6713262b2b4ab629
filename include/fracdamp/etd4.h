/* SPDX-License-Identifier: MIT */
/**
 * @file etd4.h
 * @brief Fourth-order exponential time differencing (ETD-RK4, Cox & Matthews
 *        2002) for a Duffing model on a Maxwell bank of any stiffness.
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
 * Stepper for a Duffing model whose operator is a Maxwell bank; the model's
 * parameters and bank are copied, `forcing` is borrowed (NULL: no load). The
 * state is z = [x, x', u_1 .. u_n] as for fd_rk4 (fd_duffing_initial_state).
 * @return FD_OK; FD_ENULL (out or model); FD_EBACKEND (GL operator);
 *         FD_ENOMEM.
 */
FD_API fd_status fd_etd4_create(fd_etd4 **out, const fd_duffing *model, fd_forcing *forcing,
                                const fd_allocator *alloc);

/**
 * Stepper for a structure (since 1.1) whose springpots are all on Maxwell
 * banks: state z = [x, v, bank states] as for fd_rk4_create_system. The
 * system is copied; `forcing` is borrowed (NULL: no load).
 * @return FD_OK; FD_ENULL (out or system); FD_EBACKEND (a GL springpot);
 *         FD_ESIZE; FD_ENOMEM.
 */
FD_API fd_status fd_etd4_create_system(fd_etd4 **out, const fd_system *system,
                                       fd_forcing *forcing, const fd_allocator *alloc);

/** Free the stepper and set `*stepper` to NULL. NULL and `*stepper == NULL` are no-ops. */
FD_API void fd_etd4_free(fd_etd4 **stepper);

/**
 * Advance z in place from t to t + h. A split bank
 * (fd_frac_create_maxwell_split) is stepped exactly as fd_rk4 steps it.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (t or h); FD_EDOMAIN (h <= 0, or
 *         below a split bank's lag; z unchanged); FD_ECANCELLED (a system's user element returned non-zero; z
 *         unchanged).
 */
FD_API fd_status fd_etd4_step(fd_etd4 *stepper, double t, double h, double *z);

FD_END_DECLS

#endif /* FRACDAMP_ETD4_H */
