/* SPDX-License-Identifier: MIT */
/**
 * @file system.h
 * @brief Structures: n degrees of freedom joined to each other and to the
 *        ground by springs, dashpots, fractional springpots and user
 *        elements, driven by one scalar load process (since 1.1).
 *
 *     M x'' + sum_e B_e^T f_e(d_e, d_e', t) = p w(t),    d_e = x_a - x_b,
 *
 * with M = diag(m_1 .. m_n), x_ground = 0, and for each element e between
 * DOF a and DOF b (or the ground) its force on the deformation d:
 *
 * | element   | force f(d, d')                          |
 * |-----------|-----------------------------------------|
 * | spring    | k d + e3 d^3 (e3 of either sign)        |
 * | dashpot   | c d'                                    |
 * | springpot | c D^a d (Caputo, its own fd_frac, a)    |
 * | user      | a callback f(d, d', t) and its slopes   |
 *
 * The force acts as -f on DOF a and +f on DOF b. The load is f_i = p_i w(t)
 * for one fd_forcing w; a rigid base moving with ground acceleration w is
 * p = -m (fd_system_add_base). Observed quantities x_a - x_b (inter-storey
 * drift, suspension travel) are reported beside the DOFs by the driver and
 * the ensembles.
 *
 * The integrators sum the element forces by kind (springpots, springs,
 * dashpots, user elements, each in the order added), so results do not
 * depend on the order elements were added in.
 *
 * The system is parameters only, like fd_duffing (which is its one-DOF
 * case: mass 1, a springpot c and a spring omega0^2, eps to the ground,
 * load scale s): the integrators copy what they need. Springpots on Maxwell
 * banks make the system an ODE system for fd_rk4 and fd_etd4; springpots on
 * Grunwald-Letnikov operators need fd_newmark. One system mixes no
 * backends.
 *
 * A displacement input r(t) through a spring (a tyre on a road profile, a
 * support) is a force k_t r(t) on its DOF: add the spring k_t to the ground
 * and a load p = k_t with w = r, e.g. a spectral load with the road-height
 * PSD fd_psd_iso8608(..., derivative = 0) (docs/structures.md).
 */
#ifndef FRACDAMP_SYSTEM_H
#define FRACDAMP_SYSTEM_H

#include <stddef.h>

#include "alloc.h"
#include "export.h"
#include "frac.h"
#include "status.h"

FD_BEGIN_DECLS

/** Opaque structural model. */
typedef struct fd_system fd_system;

/** The ground, as the second end of an element or observed quantity. */
#define FD_GROUND ((size_t)-1)

/** Most degrees of freedom a system may have. */
#define FD_SYSTEM_MAX_DOFS 100000

/**
 * A user element's force f(d, d', t) on the deformation d = x_a - x_b, and
 * its slopes df/dd and df/dd' (for Newton in implicit integrators; the
 * explicit ones ignore them; either pointer may be NULL when not wanted).
 * Return 0; non-zero stops the integration (FD_ECANCELLED).
 */
typedef int (*fd_element_fn)(double d, double ddot, double t, double *force, double *dforce_dd,
                             double *dforce_dddot, void *user);

/**
 * A system of `dofs` degrees of freedom: masses 1, initial state 0, no
 * elements, no load.
 * @return FD_OK; FD_ENULL; FD_ESIZE (dofs == 0 or > FD_SYSTEM_MAX_DOFS);
 *         FD_ENOMEM.
 */
FD_API fd_status fd_system_create(fd_system **out, size_t dofs, const fd_allocator *alloc);

/** Free the system and set `*system` to NULL. NULL and `*system == NULL` are no-ops. */
FD_API void fd_system_free(fd_system **system);

/**
 * Mass of DOF `dof`, > 0.
 * @return FD_OK; FD_ENULL; FD_ESIZE (no such DOF); FD_ENOTFINITE; FD_EDOMAIN.
 */
FD_API fd_status fd_system_set_mass(fd_system *system, size_t dof, double mass);

/**
 * Initial displacement and velocity of DOF `dof` (default 0, 0).
 * @return FD_OK; FD_ENULL; FD_ESIZE; FD_ENOTFINITE.
 */
FD_API fd_status fd_system_set_initial(fd_system *system, size_t dof, double x0, double v0);

/**
 * Spring k d + e3 d^3 between DOF a and DOF b (or FD_GROUND), k >= 0.
 * @return FD_OK; FD_ENULL; FD_ESIZE (no such DOF, a == b, or too many
 *         elements); FD_ENOTFINITE; FD_EDOMAIN (k < 0); FD_ENOMEM.
 */
FD_API fd_status fd_system_add_spring(fd_system *system, size_t a, size_t b, double k, double e3);

/**
 * Dashpot c d', c >= 0.
 * @return as fd_system_add_spring (FD_EDOMAIN for c < 0).
 */
FD_API fd_status fd_system_add_dashpot(fd_system *system, size_t a, size_t b, double c);

/**
 * Springpot c D^a d, c >= 0, with the operator `op` (copied: its order a and
 * its backend, a Maxwell bank or GL).
 * @return as fd_system_add_spring (FD_EDOMAIN for c < 0).
 */
FD_API fd_status fd_system_add_springpot(fd_system *system, size_t a, size_t b, double c,
                                         const fd_frac *op);

/**
 * User element (see fd_element_fn); `user` must stay valid while any
 * integrator made from the system lives.
 * @return FD_OK; FD_ENULL (system or fn); FD_ESIZE; FD_ENOMEM.
 */
FD_API fd_status fd_system_add_element(fd_system *system, size_t a, size_t b, fd_element_fn fn,
                                       void *user);

/**
 * p_dof += p: the load on DOF `dof` is p_dof w(t).
 * @return FD_OK; FD_ENULL; FD_ESIZE; FD_ENOTFINITE.
 */
FD_API fd_status fd_system_add_load(fd_system *system, size_t dof, double p);

/**
 * Rigid-base excitation: p_i += -m_i for every DOF, with the masses set at
 * this call (set them first), so that w(t) is the ground acceleration and x
 * is relative to the base.
 * @return FD_OK; FD_ENULL.
 */
FD_API fd_status fd_system_add_base(fd_system *system);

/**
 * Observe x_a - x_b (b may be FD_GROUND); observed quantities are numbered
 * 0, 1, ... in the order added.
 * @return FD_OK; FD_ENULL; FD_ESIZE (no such DOF, a == b); FD_ENOMEM.
 */
FD_API fd_status fd_system_add_observed(fd_system *system, size_t a, size_t b);

/** @return FD_OK and the number of DOFs; FD_ENULL. */
FD_API fd_status fd_system_dofs(const fd_system *system, size_t *dofs);

/** @return FD_OK and the number of observed quantities; FD_ENULL. */
FD_API fd_status fd_system_observed(const fd_system *system, size_t *count);

/** @return FD_OK and the number of elements; FD_ENULL. */
FD_API fd_status fd_system_elements(const fd_system *system, size_t *count);

/**
 * Size of the first-order state z = [x_1..x_n, v_1..v_n, the springpots'
 * Maxwell states in element order]: 2 n + the banks' states (GL springpots
 * add none); a springpot on a split bank has its n states followed by 4 for
 * the previous step (fd_duffing_state_size()).
 * @return FD_OK; FD_ENULL.
 */
FD_API fd_status fd_system_state_size(const fd_system *system, size_t *dim);

/**
 * Fill z[0..dim-1] with the initial state (Maxwell states 0).
 * @return FD_OK; FD_ENULL; FD_ESIZE (dim is not fd_system_state_size()).
 */
FD_API fd_status fd_system_initial_state(const fd_system *system, size_t dim, double *z);

/**
 * The operators of the springpots: FD_FRAC_MAXWELL if all are Maxwell banks
 * (fd_rk4, fd_etd4 integrate the system), FD_FRAC_GL if all are GL
 * (fd_newmark). A system without springpots reports FD_FRAC_MAXWELL; the
 * Newmark stepper takes it too.
 * @return FD_OK; FD_ENULL; FD_EBACKEND (springpots of both kinds).
 */
FD_API fd_status fd_system_backend(const fd_system *system, fd_frac_backend *backend);

/**
 * Steady-state complex amplitudes X_i (re[i] + i im[i], one per DOF) of the
 * linearised system under the load p e^(i omega t): X = Z(omega)^-1 p with
 * Z = -omega^2 M + i omega C + K + sum_springpots c (i omega)^a B, where K
 * and C collect the springs' k (not e3) and the dashpots' c. With
 * `exact` != 0 the springpots use the true (i omega)^a; with 0, each its
 * own operator's response (a Maxwell bank's, fd_frac_maxwell_response;
 * GL has none: the true one). User elements are not linear: refused.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (omega < 0, or Z
 *         singular); FD_EBACKEND (a user element); FD_ESIZE (dofs is not
 *         the DOF count); FD_ENOMEM.
 */
FD_API fd_status fd_system_response(const fd_system *system, double omega, int exact,
                                    size_t dofs, double *re, double *im);

FD_END_DECLS

#endif /* FRACDAMP_SYSTEM_H */
