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
 * ODE system for fd_rk4 and fd_etd4; a Grunwald-Letnikov operator is
 * integrated by fd_newmark (fd_driver chooses). A model may be shared
 * read-only by any number of steppers and threads.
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
 * @brief Model in the normalised form of eq. (2), load scale 1.
 * @param[out] out receives the new model, owned by the caller (free it with
 *        fd_duffing_free()); not NULL. Set only on FD_OK.
 * @param c fractional damping coefficient, >= 0.
 * @param omega0 linear natural frequency, >= 0, in rad per time unit.
 * @param eps cubic stiffness coefficient, any finite value (< 0:
 *        softening).
 * @param[in] op the operator D^a; not NULL; copied (fd_frac_clone(): its
 *        stream is not), so `op` may be freed afterwards.
 * @param alloc allocator hook, or NULL for the C library's; copied.
 * @return FD_OK; FD_ENULL (out or op); FD_ENOTFINITE (c, omega0 or eps);
 *         FD_EDOMAIN (c < 0 or omega0 < 0); FD_ENOMEM.
 */
FD_API fd_status fd_duffing_create(fd_duffing **out, double c, double omega0, double eps,
                                   const fd_frac *op, const fd_allocator *alloc);

/**
 * @brief Model from the physical form of eq. (1).
 *
 * m x'' + C D^a x + k x + eps_phys x^3 = f is stored as c = C/m,
 * omega0 = sqrt(k/m), eps = eps_phys/m and load scale 1/m.
 * @param[out] out receives the new model, owned by the caller; not NULL.
 *        Set only on FD_OK.
 * @param m mass, > 0.
 * @param C fractional damping coefficient, >= 0.
 * @param k stiffness, >= 0.
 * @param eps_phys cubic stiffness coefficient, any finite value.
 * @param[in] op the operator D^a; not NULL; copied.
 * @param alloc allocator hook, or NULL for the C library's; copied.
 * @return FD_OK; FD_ENULL (out or op); FD_ENOTFINITE (m, C, k or eps_phys);
 *         FD_EDOMAIN (m <= 0, C < 0, k < 0, or a quotient by m that
 *         overflows); FD_ENOMEM.
 */
FD_API fd_status fd_duffing_create_physical(fd_duffing **out, double m, double C, double k,
                                            double eps_phys, const fd_frac *op,
                                            const fd_allocator *alloc);

/**
 * @brief Free the model (and its operator) and set `*model` to NULL.
 * @param[in,out] model the model to free; NULL and `*model == NULL` are
 *        no-ops.
 */
FD_API void fd_duffing_free(fd_duffing **model);

/**
 * @brief Set the initial displacement and velocity (default 0, 0).
 *
 * fd_driver and the ensembles read it at each run, fd_newmark when it is
 * created; for fd_rk4 and fd_etd4 the caller fills the state
 * (fd_duffing_initial_state()).
 * @param[in,out] model the model; not NULL.
 * @param x0 initial displacement x(0).
 * @param v0 initial velocity x'(0).
 * @return FD_OK; FD_ENULL (model); FD_ENOTFINITE (x0 or v0).
 */
FD_API fd_status fd_duffing_set_initial(fd_duffing *model, double x0, double v0);

/**
 * @brief The initial displacement and velocity.
 * @param[in] model the model; not NULL.
 * @param[out] x0 receives x(0); not NULL.
 * @param[out] v0 receives x'(0); not NULL.
 * @return FD_OK and the initial state; FD_ENULL (any argument).
 */
FD_API fd_status fd_duffing_initial(const fd_duffing *model, double *x0, double *v0);

/**
 * @brief The normalised parameters and the load scale.
 * @param[in] model the model; not NULL.
 * @param[out] c receives c, or NULL if not wanted.
 * @param[out] omega0 receives omega0, or NULL.
 * @param[out] eps receives eps, or NULL.
 * @param[out] load_scale receives the load scale s (1, or 1/m for the
 *        physical form), or NULL.
 * @return FD_OK; FD_ENULL (model).
 */
FD_API fd_status fd_duffing_parameters(const fd_duffing *model, double *c, double *omega0,
                                       double *eps, double *load_scale);

/**
 * @brief The model's own operator, read-only.
 * @param[in] model the model; not NULL.
 * @param[out] op receives a pointer to the model's copy of the operator,
 *        owned by the model (do not free it), valid while the model lives;
 *        not NULL.
 * @return FD_OK; FD_ENULL (model or op).
 */
FD_API fd_status fd_duffing_operator(const fd_duffing *model, const fd_frac **op);

/**
 * @brief Size of the model's first-order state.
 *
 * The state is z = [x, x', u_1 .. u_n]: 2 + the
 * operator's fd_frac_states() (2 for a GL operator). A split bank (since
 * 1.1) adds its local block after u: the previous step's x' as
 * q0 + q1 s + q2 s^2 and that step's length (0 before the first step).
 * @param[in] model the model; not NULL.
 * @param[out] dim receives the state size; not NULL.
 * @return FD_OK; FD_ENULL (model or dim).
 */
FD_API fd_status fd_duffing_state_size(const fd_duffing *model, size_t *dim);

/**
 * @brief Fill a state vector with the initial state.
 *
 * x(0), x'(0), and zero Maxwell states (and a zero split-bank block).
 * @param[in] model the model; not NULL.
 * @param dim length of `z`; must equal fd_duffing_state_size().
 * @param[out] z receives the dim entries; not NULL.
 * @return FD_OK; FD_ENULL (model or z); FD_ESIZE (dim mismatch).
 */
FD_API fd_status fd_duffing_initial_state(const fd_duffing *model, size_t dim, double *z);

FD_END_DECLS

#endif /* FRACDAMP_DUFFING_H */
