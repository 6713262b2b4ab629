/* SPDX-License-Identifier: MIT */
/* Private: the Duffing model's parameters (its one-DOF system: system.c). */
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

#endif /* FD_DUFFING_IMPL_H */
