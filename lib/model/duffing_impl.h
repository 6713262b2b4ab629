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

/* The Duffing model on a Maxwell bank as the explicit steppers (RK4,
 * ETD-RK4) hold it: the parameters and the bank copied at creation, so the
 * stepper outlives the model. rate and weight point into the stepper's own
 * block. */
typedef struct fd_bank_system {
    double c, omega0_sq, eps, load_scale, x0, k_elastic, k_viscous;
    size_t n;
    const double *rate, *weight;
} fd_bank_system;

/* Copy `model` (Maxwell-backed: checked by the caller) into `sys`, its bank
 * into rate[] and weight[] (n entries each). */
void fd__bank_system_init(fd_bank_system *sys, const fd_duffing *model, double *rate,
                          double *weight);

/* x'' = s f - c (sum_j w_j u_j + k_e (x - x0) + k_v v) - q(x), for the load
 * s f already scaled. One expression for both steppers: the same bits. */
static inline double fd__bank_accel(const fd_bank_system *sys, double load, double x, double v,
                                    const double *u)
{
    double bank = 0.0;
    for (size_t j = 0; j < sys->n; ++j)
        bank += sys->weight[j] * u[j];
    const double dax = bank + sys->k_elastic * (x - sys->x0) + sys->k_viscous * v;
    return load - sys->c * dax - (sys->omega0_sq + sys->eps * x * x) * x;
}

#endif /* FD_DUFFING_IMPL_H */
