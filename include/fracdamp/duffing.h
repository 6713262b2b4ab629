/* SPDX-License-Identifier: MIT */
/**
 * @file duffing.h
 * @brief The fractionally damped Duffing oscillator (seed paper, eqs. 1-2, 5):
 *
 *     x'' + c D^a x + omega0^2 x + eps x^3 = s f(t)
 *
 * with a Caputo derivative D^a given by an fd_frac operator, c >= 0,
 * omega0 >= 0, eps of either sign (eps < 0: softening spring), and a load
 * scale s (1 for the normalised form; 1/m for the physical form
 * m x'' + C D^a x + k x + eps_phys x^3 = f). Initial state x(0), x'(0)
 * (quiescent by default).
 *
 * The model is parameters only: it knows nothing of how it is integrated.
 * Its operator's backend picks the integrator: a Maxwell bank makes it an
 * ODE system for fd_rk4; a Grunwald-Letnikov operator is integrated by
 * fd_newmark. A model may be shared read-only by any number of steppers and
 * threads.
 */
#ifndef FRACDAMP_DUFFING_H
#define FRACDAMP_DUFFING_H

#include <stddef.h>

#include "alloc.h"
#include "export.h"
#include "frac.h"
#include "status.h"

FD_BEGIN_DECLS

/** Opaque Duffing model. */
typedef struct fd_duffing fd_duffing;

/**
 * Model in the normalised form of eq. (2). The operator is copied (the model
 * owns its copy, `op` may be freed afterwards).
 * @return FD_OK; FD_ENULL (out or op); FD_ENOTFINITE; FD_EDOMAIN (c < 0 or
 *         omega0 < 0); FD_ENOMEM.
 */
FD_API fd_status fd_duffing_create(fd_duffing **out, double c, double omega0, double eps,
                                   const fd_frac *op, const fd_allocator *alloc);

/**
 * Model from the physical form of eq. (1): mass m > 0, fractional damping
 * coefficient C >= 0, stiffness k >= 0, cubic coefficient eps_phys. It is
 * stored as c = C/m, omega0 = sqrt(k/m), eps = eps_phys/m and load scale 1/m.
 * @return as fd_duffing_create; FD_EDOMAIN also for m <= 0 or k < 0.
 */
FD_API fd_status fd_duffing_create_physical(fd_duffing **out, double m, double C, double k,
                                            double eps_phys, const fd_frac *op,
                                            const fd_allocator *alloc);

/** Free the model and set `*model` to NULL. NULL and `*model == NULL` are no-ops. */
FD_API void fd_duffing_free(fd_duffing **model);

/**
 * Set the initial displacement and velocity (default 0, 0).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE.
 */
FD_API fd_status fd_duffing_set_initial(fd_duffing *model, double x0, double v0);

/** @return FD_OK and the initial state; FD_ENULL. */
FD_API fd_status fd_duffing_initial(const fd_duffing *model, double *x0, double *v0);

/**
 * The normalised parameters c, omega0, eps and the load scale s. Any output
 * may be NULL if not wanted.
 * @return FD_OK; FD_ENULL (model).
 */
FD_API fd_status fd_duffing_parameters(const fd_duffing *model, double *c, double *omega0,
                                       double *eps, double *load_scale);

/**
 * The model's own operator, read-only; valid while the model lives.
 * @return FD_OK; FD_ENULL.
 */
FD_API fd_status fd_duffing_operator(const fd_duffing *model, const fd_frac **op);

/**
 * Size of the model's first-order state z = [x, x', u_1 .. u_n]: 2 + the
 * operator's fd_frac_states() (2 for a GL operator). A split bank (since
 * 1.1) adds its local block after u: the previous step's x' as
 * q0 + q1 s + q2 s^2 and that step's length (0 before the first step).
 * @return FD_OK; FD_ENULL.
 */
FD_API fd_status fd_duffing_state_size(const fd_duffing *model, size_t *dim);

/**
 * Fill z[0..dim-1] with the initial state: x(0), x'(0), and zero Maxwell
 * states. `dim` must equal fd_duffing_state_size().
 * @return FD_OK; FD_ENULL; FD_ESIZE.
 */
FD_API fd_status fd_duffing_initial_state(const fd_duffing *model, size_t dim, double *z);

FD_END_DECLS

#endif /* FRACDAMP_DUFFING_H */
