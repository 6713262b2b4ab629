/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdint.h>

#include "../core/alloc_internal.h"
#include "../frac/frac_impl.h"
#include "../step/step_internal.h"
#include "fracdamp/driver.h"
#include "fracdamp/etd4.h"
#include "fracdamp/newmark.h"
#include "fracdamp/rk4.h"

/* Classic RK4 is stable for a decay rate r only while r dt <= 2.785 (the
 * real-axis end of its stability region); with a faster Maxwell state the
 * driver uses ETD-RK4, which integrates the decay exactly. */
#define RK4_STABILITY_LIMIT 2.785


static double fastest_rate(const fd_frac *op)
{
    double r = 0.0;
    for (size_t j = 0; j < op->b.mw.n; ++j)
        r = fmax(r, op->b.mw.rate[j]);
    return r;
}

struct fd_driver {
    fd_alloc_fns alloc;
    const fd_duffing *model;
    fd_method method;
    double dt, bound;
    size_t every;
    fd_output_fn output;
    void *user;
    unsigned newton_iter;
    double newton_tol;
    double t, x, v; /* where the last run ended */
};

fd_status fd_driver_create(fd_driver **out, const fd_duffing *model, double dt,
                           const fd_allocator *alloc)
{
    if (!out || !model)
        return FD_ENULL;
    if (!isfinite(dt))
        return FD_ENOTFINITE;
    if (!(dt > 0.0))
        return FD_EDOMAIN;
    const fd_frac *op;
    fd_frac_backend backend;
    fd_duffing_operator(model, &op);
    fd_frac_get_backend(op, &backend);
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_driver *d = fns.malloc_fn(sizeof *d, fns.user);
    if (!d)
        return FD_ENOMEM;
    *d = (fd_driver){
        .alloc = fns,
        .model = model,
        .method = backend == FD_FRAC_GL                                   ? FD_METHOD_NEWMARK
                  : fastest_rate(op) * dt <= RK4_STABILITY_LIMIT ? FD_METHOD_RK4
                                                                 : FD_METHOD_ETDRK4,
        .dt = dt,
        .bound = 1e10,
        .every = 1,
        .newton_tol = 1e-12,
    };
    fd_duffing_initial(model, &d->x, &d->v);
    *out = d;
    return FD_OK;
}

void fd_driver_free(fd_driver **driver)
{
    if (!driver || !*driver)
        return;
    const fd_alloc_fns fns = (*driver)->alloc;
    fns.free_fn(*driver, fns.user);
    *driver = NULL;
}

fd_status fd_driver_method(const fd_driver *driver, fd_method *method)
{
    if (!driver || !method)
        return FD_ENULL;
    *method = driver->method;
    return FD_OK;
}

fd_status fd_driver_set_method(fd_driver *driver, fd_method method)
{
    if (!driver)
        return FD_ENULL;
    const fd_frac *op;
    fd_frac_backend backend;
    fd_duffing_operator(driver->model, &op);
    fd_frac_get_backend(op, &backend);
    switch (method) {
    case FD_METHOD_NEWMARK:
        if (backend != FD_FRAC_GL)
            return FD_EBACKEND;
        break;
    case FD_METHOD_RK4:
        if (backend != FD_FRAC_MAXWELL)
            return FD_EBACKEND;
        if (fastest_rate(op) * driver->dt > RK4_STABILITY_LIMIT)
            return FD_EDOMAIN;
        break;
    case FD_METHOD_ETDRK4:
        if (backend != FD_FRAC_MAXWELL)
            return FD_EBACKEND;
        break;
    default:
        return FD_ESIZE;
    }
    driver->method = method;
    return FD_OK;
}

fd_status fd_driver_set_output(fd_driver *driver, size_t every, fd_output_fn fn, void *user)
{
    if (!driver)
        return FD_ENULL;
    if (every == 0)
        return FD_ESIZE;
    driver->every = every;
    driver->output = fn;
    driver->user = user;
    return FD_OK;
}

fd_status fd_driver_set_bound(fd_driver *driver, double bound)
{
    if (!driver)
        return FD_ENULL;
    fd_status st = fd__bound_status(bound);
    if (st != FD_OK)
        return st;
    driver->bound = bound;
    return FD_OK;
}

fd_status fd_driver_set_newton(fd_driver *driver, unsigned max_iter, double tol)
{
    if (!driver)
        return FD_ENULL;
    fd_status st = fd__newton_status(max_iter, tol);
    if (st != FD_OK)
        return st;
    if (driver->method != FD_METHOD_NEWMARK)
        return FD_EBACKEND;
    driver->newton_iter = max_iter;
    driver->newton_tol = tol;
    return FD_OK;
}

/* One state after a step: record it, check it, maybe output it. */
static fd_status driver_visit(fd_driver *d, size_t step, double x, double v)
{
    d->t = (double)step * d->dt;
    d->x = x;
    d->v = v;
    if (!isfinite(x) || !isfinite(v) || fabs(x) > d->bound || fabs(v) > d->bound)
        return FD_EDIVERGED;
    if (d->output && step % d->every == 0 && d->output(d->t, x, v, d->user) != 0)
        return FD_ECANCELLED;
    return FD_OK;
}

/* RK4 or ETD-RK4 on the Maxwell-bank state z = [x, v, u_1 .. u_n]. */
static fd_status run_bank(fd_driver *d, fd_forcing *forcing, size_t steps)
{
    const fd_allocator hook = {d->alloc};
    fd_rk4 *rk = NULL;
    fd_etd4 *etd = NULL;
    size_t dim = 0;
    fd_duffing_state_size(d->model, &dim);
    fd_status st = FD_ENOMEM;
    double *z = fd__alloc_array(&d->alloc, dim, sizeof(double));
    if (z)
        st = d->method == FD_METHOD_RK4 ? fd_rk4_create_duffing(&rk, d->model, forcing, &hook)
                                         : fd_etd4_create(&etd, d->model, forcing, &hook);
    if (st == FD_OK) {
        fd_duffing_initial_state(d->model, dim, z);
        st = driver_visit(d, 0, z[0], z[1]);
        for (size_t i = 1; i <= steps && st == FD_OK; ++i) {
            const double t = (double)(i - 1) * d->dt;
            st = rk ? fd_rk4_step(rk, t, d->dt, z) : fd_etd4_step(etd, t, d->dt, z);
            if (st == FD_OK)
                st = driver_visit(d, i, z[0], z[1]);
        }
    }
    fd_rk4_free(&rk);
    fd_etd4_free(&etd);
    fd__free(&d->alloc, z);
    return st;
}

static fd_status run_newmark(fd_driver *d, fd_forcing *forcing, size_t steps)
{
    const fd_allocator hook = {d->alloc};
    fd_newmark *nm = NULL;
    fd_status st = fd_newmark_create(&nm, d->model, forcing, d->dt, &hook);
    if (st == FD_OK && d->newton_iter > 0)
        st = fd_newmark_set_newton(nm, d->newton_iter, d->newton_tol);
    double x, v;
    if (st == FD_OK) {
        fd_newmark_state(nm, NULL, &x, &v, NULL);
        st = driver_visit(d, 0, x, v);
    }
    for (size_t i = 1; i <= steps && st == FD_OK; ++i) {
        st = fd_newmark_step(nm);
        if (st == FD_OK) {
            fd_newmark_state(nm, NULL, &x, &v, NULL);
            st = driver_visit(d, i, x, v);
        }
    }
    fd_newmark_free(&nm);
    return st;
}

fd_status fd_driver_run(fd_driver *driver, fd_forcing *forcing, double t_end)
{
    if (!driver)
        return FD_ENULL;
    if (!isfinite(t_end))
        return FD_ENOTFINITE;
    if (t_end < 0.0)
        return FD_EDOMAIN;
    const double steps = round(t_end / driver->dt);
    if (!(steps <= FD_MAX_STEPS) || steps > (double)SIZE_MAX)
        return FD_ESIZE;
    return driver->method == FD_METHOD_NEWMARK ? run_newmark(driver, forcing, (size_t)steps)
                                               : run_bank(driver, forcing, (size_t)steps);
}

fd_status fd_driver_state(const fd_driver *driver, double *t, double *x, double *v)
{
    if (!driver)
        return FD_ENULL;
    if (t)
        *t = driver->t;
    if (x)
        *x = driver->x;
    if (v)
        *v = driver->v;
    return FD_OK;
}
