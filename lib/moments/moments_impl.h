/* SPDX-License-Identifier: MIT */
/* Private: the fd_moments handle, shared by the frequency-domain
 * (moments.c) and the Lyapunov (lyapunov.c) halves. */
#ifndef FD_MOMENTS_IMPL_H
#define FD_MOMENTS_IMPL_H

#include <complex.h>

#include "../model/system_impl.h"
#include "fracdamp/moments.h"

struct fd_moments {
    fd_alloc_fns alloc;
    const fd_system *sys; /* borrowed, or `own` */
    fd_system *own;
    fd_moments_operator op;
    double lin_tol;
    unsigned lin_max; /* 0: linearisation not allowed */
    size_t n, m, q;   /* DOFs, observed, quantities 2 n + m + springs */
    size_t cubic;     /* springs with e3 != 0 */
    size_t *cubic_el; /* their element indices */
    /* Work and results, one block. */
    double complex *Z, *X;
    double *spring_k, *e2, *sums, *result;
    int computed;
    unsigned iterations;
    double residual, rel_err;
    /* The white noise's filter for the Lyapunov equations. */
    fd_moments_filter filter;
    double filter_prm[4]; /* wg, zg, wf, zf */
};

/* The variances (the layout of result[]: x, v, observed, cubic springs'
 * deformations) of the bank model with the current spring_k under white
 * noise of two-sided density S0 through the filter, from the stationary
 * Lyapunov equation A P + P A^T + Q = 0 (lyapunov.c). FD_EBACKEND for a GL
 * springpot, FD_EDOMAIN if A is not stable. */
fd_status fd__lyapunov_stationary(fd_moments *mo, double S0, double *out);

#endif /* FD_MOMENTS_IMPL_H */
