/* SPDX-License-Identifier: MIT */
/**
 * @file forcing.h
 * @brief The load f(t) on a model: one seam for every kind of excitation.
 *
 * An fd_forcing is an opaque handle evaluated at any time t. It is built
 * from a user callback, or from one of the built-in loads (harmonic now;
 * random loads plug into the same handle). Steppers and drivers take an
 * fd_forcing; they evaluate it at the times they need (RK4: t, t + h/2,
 * t + h; Newmark: the grid points).
 *
 * Evaluation may update internal caches of built-in loads, hence a non-const
 * handle: give each thread its own.
 */
#ifndef FRACDAMP_FORCING_H
#define FRACDAMP_FORCING_H

#include "alloc.h"
#include "export.h"
#include "status.h"

FD_BEGIN_DECLS

/** Opaque load f(t). */
typedef struct fd_forcing fd_forcing;

/**
 * A user load: returns f(t). `user` is the pointer given at creation. It
 * should return a finite value; a non-finite one makes the integration
 * report FD_EDIVERGED.
 */
typedef double (*fd_forcing_fn)(double t, void *user);

/**
 * Load from a callback. `fn` and `user` must stay valid while the handle lives.
 * @return FD_OK; FD_ENULL (out or fn); FD_ENOMEM.
 */
FD_API fd_status fd_forcing_create_callback(fd_forcing **out, fd_forcing_fn fn, void *user,
                                            const fd_allocator *alloc);

/**
 * Harmonic load f(t) = amplitude cos(omega t).
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE; FD_EDOMAIN (omega < 0); FD_ENOMEM.
 */
FD_API fd_status fd_forcing_create_harmonic(fd_forcing **out, double amplitude, double omega,
                                            const fd_allocator *alloc);

/** Free the load and set `*forcing` to NULL. NULL and `*forcing == NULL` are no-ops. */
FD_API void fd_forcing_free(fd_forcing **forcing);

/**
 * Evaluate f(t) into `*value`.
 * @return FD_OK; FD_ENULL; FD_ENOTFINITE (t).
 */
FD_API fd_status fd_forcing_eval(fd_forcing *forcing, double t, double *value);

FD_END_DECLS

#endif /* FRACDAMP_FORCING_H */
