/* SPDX-License-Identifier: MIT */
/**
 * @file driver.h
 * @brief Advance a Duffing model or a structure (fd_system) to t_end, with
 *        output and a divergence check.
 *
 * The driver picks the integrator from the model's operator: on a Maxwell
 * bank, classic RK4 if it is stable there (r_max dt <= 2.785 for the fastest
 * state rate r_max), else ETD-RK4 (fd_etd4), which is stable for any bank;
 * linear-acceleration Newmark on the GL series. fd_driver_set_method()
 * chooses explicitly. Every run starts from the model's initial state at t = 0 and
 * takes N = round(t_end / dt) steps of dt. Every `every`-th state, from
 * step 0 (t = 0) on, goes to the output callback. After each step the state
 * is checked: not finite, or |x| or |x'| above the bound (default 1e10),
 * stops the run with FD_EDIVERGED instead of carrying NaN onwards.
 *
 * A system (since 1.1) is integrated the same way: RK4 or ETD-RK4 by the
 * fastest state of all its banks, Newmark if its springpots are GL; every
 * DOF's x and x' are checked against the bound; fd_driver_set_system_output
 * receives all of them and the observed quantities, fd_driver_set_output
 * and fd_driver_state the first DOF. A Duffing model is its one-DOF system:
 * both give the same bits.
 */
#ifndef FRACDAMP_DRIVER_H
#define FRACDAMP_DRIVER_H

#include <stddef.h>

#include "alloc.h"
#include "duffing.h"
#include "export.h"
#include "forcing.h"
#include "status.h"
#include "system.h"

FD_BEGIN_DECLS

/** Receives one output state. Return 0 to go on; non-zero stops the run (FD_ECANCELLED). */
typedef int (*fd_output_fn)(double t, double x, double v, void *user);

/**
 * Receives one output state of a system: x[0..n-1], v[0..n-1] (the DOFs)
 * and observed[0..m-1] (x_a - x_b of each fd_system_add_observed), valid
 * during the call. Return 0 to go on; non-zero stops the run (FD_ECANCELLED).
 */
typedef int (*fd_system_output_fn)(double t, const double *x, const double *v,
                                   const double *observed, void *user);

/** Integration methods. Values only grow. */
typedef enum fd_method {
    FD_METHOD_RK4 = 1,     /**< classic RK4 on the Maxwell-bank system */
    FD_METHOD_NEWMARK = 2, /**< linear-acceleration Newmark on the GL series */
    FD_METHOD_ETDRK4 = 3   /**< exponential RK4 on the Maxwell-bank system (fd_etd4) */
} fd_method;

/** Opaque driver. */
typedef struct fd_driver fd_driver;

/**
 * Driver for `model` with step dt. The model is borrowed: it must outlive the
 * driver and not change while a run is in progress.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (dt); FD_EDOMAIN (dt <= 0, or below the
 *         lag of a split bank, fd_frac_maxwell_split_lag); FD_ENOMEM.
 */
FD_API fd_status fd_driver_create(fd_driver **out, const fd_duffing *model, double dt,
                                  const fd_allocator *alloc);

/**
 * Driver for a structure with step dt (since 1.1). The system is borrowed:
 * it must outlive the driver and not change while a run is in progress.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (dt); FD_EDOMAIN (dt <= 0);
 *         FD_EBACKEND (springpots on both Maxwell banks and GL); FD_ENOMEM.
 */
FD_API fd_status fd_driver_create_system(fd_driver **out, const fd_system *system, double dt,
                                         const fd_allocator *alloc);

/** Free the driver and set `*driver` to NULL. NULL and `*driver == NULL` are no-ops. */
FD_API void fd_driver_free(fd_driver **driver);

/** @return FD_OK and the method in use; FD_ENULL. */
FD_API fd_status fd_driver_method(const fd_driver *driver, fd_method *method);

/**
 * Choose the integration method.
 * @return FD_OK; FD_ENULL; FD_EBACKEND (Newmark for a Maxwell bank, or RK4 or
 *         ETD-RK4 for a GL operator); FD_EUNSTABLE (since 1.1: RK4 where
 *         r_max dt > 2.785, which it would not survive; programs linked
 *         against 1.0 get FD_EDOMAIN there); FD_ESIZE (an unknown method).
 */
FD_API fd_status fd_driver_set_method(fd_driver *driver, fd_method method);

/**
 * Send every `every`-th state (every >= 1) to `fn` (NULL: no output).
 * @return FD_OK; FD_ENULL (driver); FD_ESIZE (every == 0).
 */
FD_API fd_status fd_driver_set_output(fd_driver *driver, size_t every, fd_output_fn fn,
                                      void *user);

/**
 * Send every `every`-th state of all DOFs and observed quantities to `fn`
 * (since 1.1; NULL: none). `every` is shared with fd_driver_set_output.
 * @return FD_OK; FD_ENULL (driver); FD_ESIZE (every == 0).
 */
FD_API fd_status fd_driver_set_system_output(fd_driver *driver, size_t every,
                                             fd_system_output_fn fn, void *user);

/**
 * Divergence bound on |x| and |x'| (of every DOF).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (bound <= 0).
 */
FD_API fd_status fd_driver_set_bound(fd_driver *driver, double bound);

/**
 * Newton correction of the Newmark increment (see fd_newmark_set_newton).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN; FD_EBACKEND (the
 *         method is RK4, which needs none).
 */
FD_API fd_status fd_driver_set_newton(fd_driver *driver, unsigned max_iter, double tol);

/**
 * Run from t = 0 to t_end under `forcing` (borrowed; NULL = no load).
 * @return FD_OK; FD_ENULL (driver); FD_ENOTFINITE (t_end); FD_EDOMAIN
 *         (t_end < 0); FD_ESIZE (t_end / dt steps cannot be counted);
 *         FD_EDIVERGED; FD_ECANCELLED (an output callback or a system's user
 *         element stopped it); FD_ENOMEM.
 */
FD_API fd_status fd_driver_run(fd_driver *driver, fd_forcing *forcing, double t_end);

/**
 * Time, displacement and velocity where the last run ended (or stopped); the
 * initial state before any run. Any output but the driver may be NULL.
 * @return FD_OK; FD_ENULL (driver).
 */
FD_API fd_status fd_driver_state(const fd_driver *driver, double *t, double *x, double *v);

FD_END_DECLS

#endif /* FRACDAMP_DRIVER_H */
