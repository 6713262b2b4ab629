/* SPDX-License-Identifier: MIT */
/* Private: the fd_forcing handle and its kinds. */
#ifndef FD_FORCING_IMPL_H
#define FD_FORCING_IMPL_H

#include "../core/alloc_internal.h"
#include "fracdamp/forcing.h"

typedef enum fd_forcing_kind {
    FD_FORCING_CALLBACK,
    FD_FORCING_HARMONIC,
} fd_forcing_kind;

struct fd_forcing {
    fd_forcing_kind kind;
    fd_alloc_fns alloc;
    union {
        struct {
            fd_forcing_fn fn;
            void *user;
        } callback;
        struct {
            double amplitude, omega;
        } harmonic;
    } p;
};

/* f(t) for a valid handle and t; the hot path of the steppers. */
double fd__forcing_value(fd_forcing *forcing, double t);

#endif /* FD_FORCING_IMPL_H */
