/* SPDX-License-Identifier: MIT */
/* Classic RK4, hand-written: k1 = F(t, z), k2 = F(t + h/2, z + h/2 k1),
 * k3 = F(t + h/2, z + h/2 k2), k4 = F(t + h, z + h k3),
 * z += h/6 (k1 + 2 k2 + 2 k3 + k4). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "../model/duffing_impl.h"
#include "fracdamp/rk4.h"
#include "step_internal.h"
#include "system_kernel.h"
#include "../core/error.h"
#include "../core/symver.h"

struct fd_rk4 {
    fd_alloc_fns alloc;
    size_t dim;
    fd_ode_fn rhs;
    void *user;
    /* A user system: one block of k1..k4 and the stage point. */
    double *k1, *k2, *k3, *k4, *stage;
    /* A model (a Duffing oscillator or an fd_system): compiled for RK4. */
    fd_syskernel *sys;
    /* The longest stable step: FD_RK4_STABILITY_LIMIT over the fastest
     * state of the model's classic banks; INFINITY where nothing is known
     * (a user system) or nothing limits it (no classic bank). */
    double max_step;
};

/* Allocate the stepper with its five work arrays. */
static fd_status rk4_new(fd_rk4 **out, size_t dim, const fd_allocator *alloc, const char *fn)
{
    if (dim > SIZE_MAX / sizeof(double) / 5)
        return fd__fail(FD_ESIZE, fn, "dim = %zu is too large (> %zu)", dim,
                        SIZE_MAX / sizeof(double) / 5);
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_rk4 *s = fns.malloc_fn(sizeof *s, fns.user);
    if (!s)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    double *block = fd__alloc_array(&fns, 5 * dim, sizeof(double));
    if (!block) {
        fns.free_fn(s, fns.user);
        return fd__fail(FD_ENOMEM, fn, "out of memory");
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
        return FD_FAIL_NULLS(out, rhs);
    if (dim == 0)
        return FD_FAIL(FD_ESIZE, "dim = 0 must be >= 1");
    fd_rk4 *s = NULL;
    fd_status st = rk4_new(&s, dim, alloc, __func__);
    if (st != FD_OK)
        return st;
    s->rhs = rhs;
    s->user = user;
    s->max_step = INFINITY;
    *out = s;
    return FD_OK;
}

/* A stepper around a compiled system. */
static fd_status rk4_for_system(fd_rk4 **out, const fd_system *system, fd_forcing *forcing,
                                const fd_alloc_fns *fns, const char *fn)
{
    fd_rk4 *s = fns->malloc_fn(sizeof *s, fns->user);
    if (!s)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    memset(s, 0, sizeof *s);
    s->alloc = *fns;
    fd_status st = fd__syskernel_create(&s->sys, system, FD_SK_RK4, forcing, fns);
    if (st != FD_OK) {
        fns->free_fn(s, fns->user);
        return fd__fail_as(st, fn);
    }
    s->dim = s->sys->dim;
    /* A split bank's states take exact exponential steps: no limit. */
    double fastest = 0.0;
    for (size_t b = 0; b < s->sys->banks; ++b)
        if (!s->sys->bank[b].split)
            for (size_t j = 0; j < s->sys->bank[b].n; ++j)
                fastest = fmax(fastest, s->sys->bank[b].rate[j]);
    s->max_step = fastest > 0.0 ? FD_RK4_STABILITY_LIMIT / fastest : INFINITY;
    *out = s;
    return FD_OK;
}

fd_status fd_rk4_create_duffing(fd_rk4 **out, const fd_duffing *model, fd_forcing *forcing,
                                const fd_allocator *alloc)
{
    if (!out || !model)
        return FD_FAIL_NULLS(out, model);
    fd_frac_backend backend = FD_FRAC_GL;
    fd_frac_get_backend(model->op, &backend);
    if (backend != FD_FRAC_MAXWELL)
        return FD_FAIL(FD_EBACKEND, "model's operator is not a Maxwell bank (backend is GL): "
                                    "use fd_newmark");
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_system *system = NULL;
    fd_status st = fd__system_from_duffing(model, &fns, &system);
    if (st != FD_OK)
        st = st == FD_ENOMEM ? FD_FAIL_NOMEM() : fd__fail_as(st, __func__);
    else
        st = rk4_for_system(out, system, forcing, &fns, __func__);
    fd_system_free(&system);
    return st;
}

fd_status fd_rk4_create_system(fd_rk4 **out, const fd_system *system, fd_forcing *forcing,
                               const fd_allocator *alloc)
{
    if (!out || !system)
        return FD_FAIL_NULLS(out, system);
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    return rk4_for_system(out, system, forcing, &fns, __func__);
}

void fd_rk4_free(fd_rk4 **stepper)
{
    if (!stepper || !*stepper)
        return;
    fd_rk4 *s = *stepper;
    const fd_alloc_fns fns = s->alloc;
    fd__syskernel_free(&s->sys);
    fd__free(&fns, s->k1);
    fns.free_fn(s, fns.user);
    *stepper = NULL;
}

fd_status fd_rk4_dim(const fd_rk4 *stepper, size_t *dim)
{
    if (!stepper || !dim)
        return FD_FAIL_NULLS(stepper, dim);
    *dim = stepper->dim;
    return FD_OK;
}

fd_status fd_rk4_max_step(const fd_rk4 *stepper, double *h_max)
{
    if (!stepper || !h_max)
        return FD_FAIL_NULLS(stepper, h_max);
    *h_max = stepper->max_step;
    return FD_OK;
}

static void rk4_combine(size_t dim, double h, const double *k1, const double *k2,
                        const double *k3, const double *k4, double *z)
{
    const double sixth = h / 6.0;
    for (size_t j = 0; j < dim; ++j)
        z[j] += sixth * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
}

/* A stage whose right-hand side returned `r` != 0 at time t. */
static fd_status rhs_stopped(int r, double t)
{
    return fd__fail(FD_ECANCELLED, "fd_rk4_step", "the right-hand side returned %d at t = %g",
                    r, t);
}

/* One step; `check_stability`: refuse h > max_step (FD_EUNSTABLE). */
static fd_status rk4_step(fd_rk4 *stepper, double t, double h, double *z, int check_stability)
{
    static const char fn[] = "fd_rk4_step";
    if (!stepper || !z)
        return fd__fail(FD_ENULL, fn, "%s is NULL", !stepper ? "stepper" : "z");
    if (!isfinite(t))
        return fd__fail(FD_ENOTFINITE, fn, "t is NaN or infinite (%g)", t);
    if (!isfinite(h))
        return fd__fail(FD_ENOTFINITE, fn, "h is NaN or infinite (%g)", h);
    if (!(h > 0.0))
        return fd__fail(FD_EDOMAIN, fn, "h = %g must be > 0", h);
    fd_rk4 *s = stepper;
    if (check_stability && h > s->max_step)
        return fd__fail(FD_EUNSTABLE, fn, "h = %g is beyond RK4's stability limit %g for the "
                        "fastest bank state (r_max h <= %g): take smaller steps or use fd_etd4",
                        h, s->max_step, FD_RK4_STABILITY_LIMIT);
    if (s->sys)
        return fd__fail_as(fd__syskernel_step(s->sys, t, h, z), fn);
    const size_t dim = s->dim;
    const double half = 0.5 * h;
    int r;
    if ((r = s->rhs(t, z, s->k1, s->user)) != 0)
        return rhs_stopped(r, t);
    for (size_t j = 0; j < dim; ++j)
        s->stage[j] = z[j] + half * s->k1[j];
    if ((r = s->rhs(t + half, s->stage, s->k2, s->user)) != 0)
        return rhs_stopped(r, t + half);
    for (size_t j = 0; j < dim; ++j)
        s->stage[j] = z[j] + half * s->k2[j];
    if ((r = s->rhs(t + half, s->stage, s->k3, s->user)) != 0)
        return rhs_stopped(r, t + half);
    for (size_t j = 0; j < dim; ++j)
        s->stage[j] = z[j] + h * s->k3[j];
    if ((r = s->rhs(t + h, s->stage, s->k4, s->user)) != 0)
        return rhs_stopped(r, t + h);
    /* z is written only once every stage has succeeded. */
    rk4_combine(dim, h, s->k1, s->k2, s->k3, s->k4, z);
    return FD_OK;
}

/* fd_rk4_step: FD_EUNSTABLE beyond the stability limit; programs linked
 * against 1.0 keep its unchecked steps (core/symver.h). */
FD_API fd_status fd__rk4_step_v1_0(fd_rk4 *stepper, double t, double h, double *z);
FD_API fd_status fd__rk4_step_v1_1(fd_rk4 *stepper, double t, double h, double *z);

fd_status fd__rk4_step_v1_0(fd_rk4 *stepper, double t, double h, double *z)
{
    return rk4_step(stepper, t, h, z, 0);
}

fd_status fd__rk4_step_v1_1(fd_rk4 *stepper, double t, double h, double *z)
{
    return rk4_step(stepper, t, h, z, 1);
}

#if FD_HAVE_SYMVER
FD_SYMVER_OLD(fd__rk4_step_v1_0, fd_rk4_step, FRACDAMP_1.0);
FD_SYMVER_DEFAULT(fd__rk4_step_v1_1, fd_rk4_step, FRACDAMP_1.1);
#else
fd_status fd_rk4_step(fd_rk4 *stepper, double t, double h, double *z)
{
    return rk4_step(stepper, t, h, z, 1);
}
#endif
