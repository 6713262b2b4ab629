/* SPDX-License-Identifier: MIT */
/* Private: the Duffing model as the steppers read it. */
#ifndef FD_DUFFING_IMPL_H
#define FD_DUFFING_IMPL_H

#include "../core/alloc_internal.h"
#include "fracdamp/duffing.h"

struct fd_duffing {
    fd_alloc_fns alloc;
    double c, omega0, eps, load_scale;
    double x0, v0;
    fd_frac *op; /* owned copy */
};

/* Restoring force q(x) = omega0^2 x + eps x^3 and its slope q'(x). */
static inline double fd__duffing_spring(const fd_duffing *m, double x)
{
    return (m->omega0 * m->omega0 + m->eps * x * x) * x;
}

static inline double fd__duffing_stiffness(const fd_duffing *m, double x)
{
    return m->omega0 * m->omega0 + 3.0 * m->eps * x * x;
}

#endif /* FD_DUFFING_IMPL_H */
