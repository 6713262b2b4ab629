/* SPDX-License-Identifier: MIT */
/**
 * @file newmark.h
 * @brief Linear-acceleration Newmark stepper for a Duffing model with a
 *        Grunwald-Letnikov operator (seed paper, section 2.1, eqs. 8-14).
 *
 * Incremental form: with the pseudo-force P_i of the history (eq. 10) and
 * the tangent stiffness k_i = omega0^2 + 3 eps x_i^2 (eq. 11),
 *     dx = dp / (k_i + c dt^(-a) + 6 / dt^2),                        (12)
 *     dp = s df - c dt^(-a) P_i + 6 x'_i / dt + 3 x''_i,             (13)
 *     dv = 3 dx / dt - 3 x'_i - x''_i dt / 2,                        (14)
 * and x''_{i+1} from the equation of motion at t_{i+1}. The GL history costs
 * one sum per step (O(i) at step i, O(N^2) in all); memory grows with the
 * history (geometric growth).
 *
 * By default the step is the paper's: one tangent solve, no iteration.
 * fd_newmark_set_newton() turns on a Newton correction of dx for the cubic
 * spring, which then solves the equation of motion at t_{i+1} exactly
 * within the linear-acceleration assumption.
 */
#ifndef FRACDAMP_NEWMARK_H
#define FRACDAMP_NEWMARK_H

#include "alloc.h"
#include "duffing.h"
#include "export.h"
#include "forcing.h"
#include "status.h"
#include "system.h"

FD_BEGIN_DECLS

/** Opaque Newmark stepper; it owns the displacement history. */
typedef struct fd_newmark fd_newmark;

/**
 * Stepper with step dt for a model whose operator is GL. The model's
 * parameters are copied; `forcing` is borrowed and may be NULL (no load).
 * It starts at t = 0 in the model's initial state.
 * @return FD_OK; FD_ENULL (out or model); FD_ENOTFINITE (dt); FD_EDOMAIN
 *         (dt <= 0); FD_EBACKEND (Maxwell operator: use fd_rk4); FD_ENOMEM.
 */
FD_API fd_status fd_newmark_create(fd_newmark **out, const fd_duffing *model,
                                   fd_forcing *forcing, double dt, const fd_allocator *alloc);

/**
 * Stepper with step dt for a structure (since 1.1) whose springpots are all
 * GL (or that has none). The increment solves K_eff dx = dp with the n x n
 * effective stiffness of the linear-acceleration scheme (factored once for a
 * linear system, at every step with cubic springs or user elements); one GL
 * history sum per springpot and step. The system is copied; `forcing` is
 * borrowed (NULL: no load). It starts at t = 0 in the initial state.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (dt); FD_EDOMAIN (dt <= 0);
 *         FD_EBACKEND (a Maxwell-bank springpot: use fd_rk4 or fd_etd4);
 *         FD_ECANCELLED (a user element stopped the initial evaluation);
 *         FD_ENOMEM.
 */
FD_API fd_status fd_newmark_create_system(fd_newmark **out, const fd_system *system,
                                          fd_forcing *forcing, double dt,
                                          const fd_allocator *alloc);

/** Free the stepper and set `*stepper` to NULL. NULL and `*stepper == NULL` are no-ops. */
FD_API void fd_newmark_free(fd_newmark **stepper);

/**
 * Newton correction of each displacement increment: at most `max_iter`
 * iterations (0 = off, the paper's one-shot tangent; the default), stopping
 * when the correction is below `tol` times the increment.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (tol <= 0 with max_iter > 0).
 */
FD_API fd_status fd_newmark_set_newton(fd_newmark *stepper, unsigned max_iter, double tol);

/**
 * Go back to t = 0 and the model's initial state, keeping the history's memory.
 * @return FD_OK; FD_ENULL; FD_ECANCELLED (a system's user element stopped
 *         the initial evaluation).
 */
FD_API fd_status fd_newmark_reset(fd_newmark *stepper);

/**
 * Advance by one step dt.
 * @return FD_OK; FD_ENULL; FD_ENOMEM (history growth failed: nothing changed,
 *         the call may be retried); FD_ESIZE (history cannot grow further);
 *         FD_ECANCELLED (a system's user element returned non-zero: the
 *         stepper must be reset); FD_EDIVERGED (the effective stiffness is
 *         singular: the motion cannot be continued).
 */
FD_API fd_status fd_newmark_step(fd_newmark *stepper);

/**
 * The current time, displacement, velocity and acceleration (of the first
 * DOF of a system). Any output but the stepper may be NULL.
 * @return FD_OK; FD_ENULL (stepper).
 */
FD_API fd_status fd_newmark_state(const fd_newmark *stepper, double *t, double *x, double *v,
                                  double *a);

/**
 * The current time and every DOF's displacement, velocity and acceleration
 * (since 1.1); `dofs` must be the system's DOF count (1 for a Duffing
 * model). Any output array may be NULL.
 * @return FD_OK; FD_ENULL (stepper); FD_ESIZE.
 */
FD_API fd_status fd_newmark_system_state(const fd_newmark *stepper, double *t, size_t dofs,
                                         double *x, double *v, double *a);

FD_END_DECLS

#endif /* FRACDAMP_NEWMARK_H */
