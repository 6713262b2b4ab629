/* SPDX-License-Identifier: MIT */
/* Classic RK4, hand-written: k1 = F(t, z), k2 = F(t + h/2, z + h/2 k1),
 * k3 = F(t + h/2, z + h/2 k2), k4 = F(t + h, z + h k3),
 * z += h/6 (k1 + 2 k2 + 2 k3 + k4). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "../forcing/forcing_impl.h"
#include "../frac/frac_impl.h"
#include "../model/duffing_impl.h"
#include "bank_kernel.h"
#include "fracdamp/rk4.h"

struct fd_rk4 {
    fd_alloc_fns alloc;
    size_t dim;
    fd_ode_fn rhs;
    void *user;
    /* One block: k1..k4, the stage point, and for Duffing the bank arrays. */
    double *k1, *k2, *k3, *k4, *stage;
    fd_bank_system duffing;
    fd_bank_rk4 kernel;  /* the fused step (bank_kernel.h) */
    fd_forcing *forcing; /* borrowed; NULL = no load */
};

/* z' for the Duffing + Maxwell system under the given load s f. */
static void duffing_deriv(const fd_bank_system *d, double load, const double *z, double *dz)
{
    const double v = z[1];
    dz[0] = v;
    dz[1] = fd__bank_accel(d, load, z[0], v, z + 2);
    const double *u = z + 2;
    double *du = dz + 2;
    for (size_t j = 0; j < d->n; ++j)
        du[j] = v - d->rate[j] * u[j];
}

/* Allocate the stepper with `extra` more doubles after the five work arrays. */
static fd_status rk4_new(fd_rk4 **out, size_t dim, size_t extra, const fd_allocator *alloc)
{
    if (dim > (SIZE_MAX / sizeof(double) - extra) / 5)
        return FD_ESIZE;
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_rk4 *s = fns.malloc_fn(sizeof *s, fns.user);
    if (!s)
        return FD_ENOMEM;
    double *block = fd__alloc_array(&fns, 5 * dim + extra, sizeof(double));
    if (!block) {
        fns.free_fn(s, fns.user);
        return FD_ENOMEM;
    }
    memset(s, 0, sizeof *s);
    s->alloc = fns;
    s->dim = dim;
    s->k1 = block;
    s->k2 = block + dim;
    s->k3 = block + 2 * dim;
    s->k4 = block + 3 * dim;
    s->stage = block + 4 * dim;
    *out = s;
    return FD_OK;
}

fd_status fd_rk4_create(fd_rk4 **out, size_t dim, fd_ode_fn rhs, void *user,
                        const fd_allocator *alloc)
{
    if (!out || !rhs)
        return FD_ENULL;
    if (dim == 0)
        return FD_ESIZE;
    fd_rk4 *s;
    fd_status st = rk4_new(&s, dim, 0, alloc);
    if (st != FD_OK)
        return st;
    s->rhs = rhs;
    s->user = user;
    *out = s;
    return FD_OK;
}

fd_status fd_rk4_create_duffing(fd_rk4 **out, const fd_duffing *model, fd_forcing *forcing,
                                const fd_allocator *alloc)
{
    if (!out || !model)
        return FD_ENULL;
    const fd_frac *op = model->op;
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return FD_EBACKEND;
    const size_t n = op->b.mw.n;
    fd_rk4 *s;
    if (n > SIZE_MAX / sizeof(double) / 16)
        return FD_ESIZE;
    fd_status st = rk4_new(&s, 2 + n, 2 * n + FD_BANK_RK4_COEFS(n), alloc);
    if (st != FD_OK)
        return st;
    double *rate = s->k1 + 5 * s->dim;
    fd__bank_system_init(&s->duffing, model, rate, rate + n);
    fd__bank_rk4_init(&s->kernel, n, rate + 2 * n);
    s->forcing = forcing;
    s->rhs = NULL; /* marks the built-in Duffing system */
    s->user = &s->duffing;
    *out = s;
    return FD_OK;
}

void fd_rk4_free(fd_rk4 **stepper)
{
    if (!stepper || !*stepper)
        return;
    fd_rk4 *s = *stepper;
    const fd_alloc_fns fns = s->alloc;
    fd__free(&fns, s->k1);
    fns.free_fn(s, fns.user);
    *stepper = NULL;
}

fd_status fd_rk4_dim(const fd_rk4 *stepper, size_t *dim)
{
    if (!stepper || !dim)
        return FD_ENULL;
    *dim = stepper->dim;
    return FD_OK;
}

static void rk4_combine(size_t dim, double h, const double *k1, const double *k2,
                        const double *k3, const double *k4, double *z)
{
    const double sixth = h / 6.0;
    for (size_t j = 0; j < dim; ++j)
        z[j] += sixth * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
}

/* The Duffing system: its three loads (t, t + h/2, t + h) are fetched once
 * per step through the forcing's per-step path (grid cache for spectral
 * noise, the held value for white noise). */
static void rk4_duffing_step(fd_rk4 *s, double t, double h, double *z)
{
    const fd_bank_system *d = &s->duffing;
    const size_t dim = s->dim;
    const double half = 0.5 * h;
    double load[3] = {0.0, 0.0, 0.0};
    if (s->forcing) {
        fd__forcing_step_loads(s->forcing, t, h, load);
        for (int k = 0; k < 3; ++k)
            load[k] *= d->load_scale;
    }
    if (s->kernel.simd != FD_SIMD_REFERENCE) {
        fd__bank_rk4_step(&s->kernel, d, load, h, z);
        return;
    }
    /* The textbook form, kept as the reference the fused step is tested
     * against (FRACDAMP_KERNEL=reference). */
    duffing_deriv(d, load[0], z, s->k1);
    for (size_t j = 0; j < dim; ++j)
        s->stage[j] = z[j] + half * s->k1[j];
    duffing_deriv(d, load[1], s->stage, s->k2);
    for (size_t j = 0; j < dim; ++j)
        s->stage[j] = z[j] + half * s->k2[j];
    duffing_deriv(d, load[1], s->stage, s->k3);
    for (size_t j = 0; j < dim; ++j)
        s->stage[j] = z[j] + h * s->k3[j];
    duffing_deriv(d, load[2], s->stage, s->k4);
    rk4_combine(dim, h, s->k1, s->k2, s->k3, s->k4, z);
}

fd_status fd_rk4_step(fd_rk4 *s, double t, double h, double *z)
{
    if (!s || !z)
        return FD_ENULL;
    if (!isfinite(t) || !isfinite(h))
        return FD_ENOTFINITE;
    if (!(h > 0.0))
        return FD_EDOMAIN;
    const size_t dim = s->dim;
    const double half = 0.5 * h;
    if (!s->rhs) {
        rk4_duffing_step(s, t, h, z);
        return FD_OK;
    }
    if (s->rhs(t, z, s->k1, s->user))
        return FD_ECANCELLED;
    for (size_t j = 0; j < dim; ++j)
        s->stage[j] = z[j] + half * s->k1[j];
    if (s->rhs(t + half, s->stage, s->k2, s->user))
        return FD_ECANCELLED;
    for (size_t j = 0; j < dim; ++j)
        s->stage[j] = z[j] + half * s->k2[j];
    if (s->rhs(t + half, s->stage, s->k3, s->user))
        return FD_ECANCELLED;
    for (size_t j = 0; j < dim; ++j)
        s->stage[j] = z[j] + h * s->k3[j];
    if (s->rhs(t + h, s->stage, s->k4, s->user))
        return FD_ECANCELLED;
    /* z is written only once every stage has succeeded. */
    rk4_combine(dim, h, s->k1, s->k2, s->k3, s->k4, z);
    return FD_OK;
}
